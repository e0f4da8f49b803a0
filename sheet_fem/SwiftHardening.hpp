// Swift isotropic hardening law, paper eq. (9): sigma_y = K (eps0 + epsp)^n.
// A pure function object of the equivalent plastic strain epsp; no state.
#pragma once

#include "base/SheetParameters.hpp"

namespace flexdie {

class SwiftHardening {
 public:
  explicit SwiftHardening(const SwiftHardeningParameters& parameters);

  // sigma_y(epsp) = K (eps0 + epsp)^n [MPa].
  double yieldStress(double epsp) const;
  // H'(epsp) = d sigma_y / d epsp = n K (eps0 + epsp)^(n - 1) [MPa].
  double slope(double epsp) const;
  // Inverse of yieldStress: epsp = (sigma / K)^(1/n) - eps0 (n > 0; sigma >= sigma_y(0)).
  double plasticStrainAt(double sigma) const;
  // sigma_s = sigma_y(0) = K eps0^n.
  double initialYieldStress() const { return yieldStress(0.0); }

  const SwiftHardeningParameters& parameters() const { return p_; }

 private:
  SwiftHardeningParameters p_;
};

}  // namespace flexdie
