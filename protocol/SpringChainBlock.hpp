// Reads a stand-in spring chain's body: the `[flexdie.stand_in.spring_chain] { ... }` block
// (schema proto/spring_chain.proto) of the scene's participant with the given role, into
// SpringChainParameters (role included) with the defaults of base/SpringChainParameters.hpp and
// every range checked; an error names file:line:column and the field's path from the role, e.g.
// "left.stiffness = -5 lies outside (0, inf)".
#pragma once

#include <string>

#include "base/SpringChainParameters.hpp"

namespace flexdie {

namespace scene_reader {
struct ParsedScene;
}

SpringChainParameters readSpringChainBlock(const std::string& scene_file, const std::string& role);
SpringChainParameters parseSpringChainBlock(const std::string& text, const std::string& source_name,
                                            const std::string& role);
// The same from a scene already parsed with the bodies this program links
// (scene_reader::parseSceneText).
SpringChainParameters readSpringChainBlock(const scene_reader::ParsedScene& scene,
                                           const std::string& role);

}  // namespace flexdie
