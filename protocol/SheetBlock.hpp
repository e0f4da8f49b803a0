// Reads a sheet body: the `[flexdie.sheet.sheet] { ... }` block (schema proto/sheet.proto) of the
// scene's participant with the given role, into SheetParameters with the defaults of
// base/SheetParameters.hpp and every range checked; an error names file:line:column and the
// field's path from the role, e.g. "sheet.material.poisson_ratio = 0.7 lies outside (-1, 0.5)".
// The faces become interface surfaces "<role>.bottom" / "<role>.top" only when a contact pair of
// the scene names them.
#pragma once

#include <string>

#include "base/SheetParameters.hpp"

namespace flexdie {

namespace scene_reader {
struct ParsedScene;
}

SheetParameters readSheetBlock(const std::string& scene_file, const std::string& role);
SheetParameters parseSheetBlock(const std::string& text, const std::string& source_name,
                                const std::string& role);
// The same from a scene already parsed with the bodies this program links
// (scene_reader::parseSceneText).
SheetParameters readSheetBlock(const scene_reader::ParsedScene& scene, const std::string& role);

}  // namespace flexdie
