#include "die_efgm/DieMaterialFactory.hpp"

#include <variant>

#include "die_efgm/HypoelasticJaumann.hpp"
#include "die_efgm/MooneyRivlin.hpp"

namespace flexdie {

std::unique_ptr<const DieMaterialLaw> makeDieMaterialLaw(const DieMaterialParameters& parameters) {
  struct Make {
    std::unique_ptr<const DieMaterialLaw> operator()(const HypoelasticMaterial& m) const {
      return std::make_unique<HypoelasticJaumann>(m);
    }
    std::unique_ptr<const DieMaterialLaw> operator()(const MooneyRivlinMaterial& m) const {
      return std::make_unique<MooneyRivlin>(m);
    }
  };
  return std::visit(Make{}, parameters);
}

}  // namespace flexdie
