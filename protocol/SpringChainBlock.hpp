// Reads a stand-in spring chain's body: the `[flexdie.stand_in.spring_chain] { ... }` block
// (schema proto/spring_chain.proto) of the scene's participant with the given role, into
// SpringChainParameters (role included) with the defaults of base/SpringChainParameters.hpp and
// every range checked; an error names file:line:column and the field's path from the role, e.g.
// "left.stiffness = -5 lies outside (0, inf)".
#pragma once

#include <string>

#include "base/SpringChainParameters.hpp"

namespace flexdie {

SpringChainParameters readSpringChainBlock(const std::string& scene_file, const std::string& role);
SpringChainParameters parseSpringChainBlock(const std::string& text, const std::string& source_name,
                                            const std::string& role);

}  // namespace flexdie
