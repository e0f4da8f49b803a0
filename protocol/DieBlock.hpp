// Reads a flexible-die body: the `[flexdie.die.die] { ... }` block (schema proto/die.proto) of the
// scene's participant with the given role, into DieParameters with the defaults of
// base/DieParameters.hpp and every range checked; an error names file:line:column and the
// field's path from the role, e.g. "die.tangent_reuse = 11 lies outside [0, 10]".
#pragma once

#include <string>

#include "base/DieParameters.hpp"

namespace flexdie {

namespace scene_reader {
struct ParsedScene;
}

DieParameters readDieBlock(const std::string& scene_file, const std::string& role);
DieParameters parseDieBlock(const std::string& text, const std::string& source_name,
                            const std::string& role);
// The same from a scene already parsed with the bodies this program links
// (scene_reader::parseSceneText).
DieParameters readDieBlock(const scene_reader::ParsedScene& scene, const std::string& role);

}  // namespace flexdie
