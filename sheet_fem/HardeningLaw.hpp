// The sheet's isotropic hardening law: the flow stress sigma_y and its slope H' = d sigma_y /
// d epsp as pure functions of the equivalent plastic strain epsp (the yield function of
// J2PlaneStressPlasticity, f = sigma_bar - sigma_y(epsp), and its eq. (10) tangent use no more).
// One class per law (SwiftHardening, VoceHardening); makeHardeningLaw picks the scene's.
#pragma once

#include <memory>

#include "base/SheetParameters.hpp"

namespace flexdie {

class HardeningLaw {
 public:
  virtual ~HardeningLaw() = default;
  // sigma_y(epsp) [MPa].
  virtual double yieldStress(double epsp) const = 0;
  // H'(epsp) = d sigma_y / d epsp [MPa].
  virtual double slope(double epsp) const = 0;
  // sigma_s = sigma_y(0).
  double initialYieldStress() const { return yieldStress(0.0); }
};

// The law the scene names (ElastoplasticMaterial::hardening); UserError on parameters outside
// the law's range. Shared and immutable: copies of a material point law share it.
std::shared_ptr<const HardeningLaw> makeHardeningLaw(const HardeningParameters& parameters);

}  // namespace flexdie
