// The die's material law from the scene (DieParameters, filled by protocol/DieBlock): exactly
// one of `hypoelastic` (HypoelasticJaumann) and `mooney_rivlin` (MooneyRivlin). The one place
// that knows which laws exist: a new law adds its file, its schema field and a line here.
#pragma once

#include <memory>

#include "base/DieParameters.hpp"
#include "die_efgm/DieMaterialLaw.hpp"

namespace flexdie {

std::unique_ptr<const DieMaterialLaw> makeDieMaterialLaw(const DieParameters& die);

}  // namespace flexdie
