#include "sheet_fem/HardeningLaw.hpp"

#include <variant>

#include "sheet_fem/SwiftHardening.hpp"
#include "sheet_fem/VoceHardening.hpp"

namespace flexdie {

std::shared_ptr<const HardeningLaw> makeHardeningLaw(const HardeningParameters& parameters) {
  struct Make {
    std::shared_ptr<const HardeningLaw> operator()(const SwiftHardeningParameters& p) const {
      return std::make_shared<SwiftHardening>(p);
    }
    std::shared_ptr<const HardeningLaw> operator()(const VoceHardeningParameters& p) const {
      return std::make_shared<VoceHardening>(p);
    }
  };
  return std::visit(Make{}, parameters);
}

}  // namespace flexdie
