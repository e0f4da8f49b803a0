// The die's material law from the scene's choice (DieParameters::material, filled by
// protocol/DieBlock): HypoelasticJaumann or MooneyRivlin. The one place that knows which laws
// exist: a new law adds its file, its schema field, its alternative in DieMaterialParameters,
// its block in protocol/DieBlock and an overload here.
#pragma once

#include <memory>

#include "base/DieParameters.hpp"
#include "die_efgm/DieMaterialLaw.hpp"

namespace flexdie {

std::unique_ptr<const DieMaterialLaw> makeDieMaterialLaw(const DieMaterialParameters& parameters);

}  // namespace flexdie
