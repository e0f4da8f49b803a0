// Reads the coupler's part of a scene file (protobuf text format, schema proto/scene.proto) into
// SceneParameters: the participants' roles and commands, rigid tools, contact pairs, ties, the
// load, the end, reports, outputs and numerics; the one place where their defaults are applied
// and their ranges checked. The participants' bodies are skipped here (each participant reads
// its own, e.g. protocol/SheetBlock.hpp). Every error names the file, line and column, and the
// field's path, e.g.
//   cases/x.textproto:12:5: numerics.normal_penalty_factor = 0 lies outside [0.001, 1e+08]
#pragma once

#include <string>

#include "base/SceneParameters.hpp"

namespace flexdie {

SceneParameters loadScene(const std::string& path);
SceneParameters parseScene(const std::string& text, const std::string& source_name);

// The scene echoed back in text format (for run.json).
std::string sceneText(const std::string& path);

}  // namespace flexdie
