// Swift isotropic hardening law, paper eq. (9): sigma_y = K (eps0 + epsp)^n.
// A pure function object of the equivalent plastic strain epsp; no state.
#pragma once

#include "base/SheetParameters.hpp"
#include "sheet_fem/HardeningLaw.hpp"

namespace flexdie {

class SwiftHardening final : public HardeningLaw {
 public:
  explicit SwiftHardening(const SwiftHardeningParameters& parameters);

  // sigma_y(epsp) = K (eps0 + epsp)^n [MPa].
  double yieldStress(double epsp) const override;
  // H'(epsp) = d sigma_y / d epsp = n K (eps0 + epsp)^(n - 1) [MPa].
  double slope(double epsp) const override;
  // Inverse of yieldStress: epsp = (sigma / K)^(1/n) - eps0 (n > 0; sigma >= sigma_y(0)).
  double plasticStrainAt(double sigma) const;

  const SwiftHardeningParameters& parameters() const { return p_; }

 private:
  SwiftHardeningParameters p_;
};

}  // namespace flexdie
