// Voce isotropic hardening law (E. Voce, J. Inst. Metals 74, 1948): a flow stress that
// saturates, sigma_y = sigma0 + Q (1 - exp(-b epsp)), the usual fit of aluminium alloys at
// large strain where a power law (Swift) keeps on hardening.
// A pure function object of the equivalent plastic strain epsp; no state.
#pragma once

#include "base/SheetParameters.hpp"
#include "sheet_fem/HardeningLaw.hpp"

namespace flexdie {

class VoceHardening final : public HardeningLaw {
 public:
  explicit VoceHardening(const VoceHardeningParameters& parameters);

  // sigma_y(epsp) = sigma0 + Q (1 - exp(-b epsp)) [MPa].
  double yieldStress(double epsp) const override;
  // H'(epsp) = Q b exp(-b epsp) [MPa].
  double slope(double epsp) const override;

  const VoceHardeningParameters& parameters() const { return p_; }

 private:
  VoceHardeningParameters p_;
};

}  // namespace flexdie
