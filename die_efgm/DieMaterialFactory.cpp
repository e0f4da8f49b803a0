#include "die_efgm/DieMaterialFactory.hpp"

#include "base/Error.hpp"
#include "die_efgm/HypoelasticJaumann.hpp"
#include "die_efgm/MooneyRivlin.hpp"

namespace flexdie {

std::unique_ptr<const DieMaterialLaw> makeDieMaterialLaw(const DieParameters& die) {
  if (die.hypoelastic.has_value() == die.mooney_rivlin.has_value())
    throw UserError("die needs exactly one material: hypoelastic or mooney_rivlin");
  if (die.hypoelastic) return std::make_unique<HypoelasticJaumann>(*die.hypoelastic);
  return std::make_unique<MooneyRivlin>(*die.mooney_rivlin);
}

}  // namespace flexdie
