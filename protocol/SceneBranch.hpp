// A branching restart's scene check (docs/protocol.md, "Checkpoint and restart"): the scene a
// branch runs is compared field by field (protobuf reflection over the parsed text, the bodies
// of flexdie's sheet, die and spring chain included) with the scene its checkpoint was taken
// of, kept in the checkpoint folder. Only numerical settings may differ:
//   name, description; loading.trial_increment; end.*; report.bulge_heights; output.*;
//   numerics.*; a sheet's strain_increment_limit, rotation_increment_limit_deg,
//   yield_step_floor; a die's strain_increment_limit, strain_increment_cell_mean,
//   tangent_reuse; a spring chain's elongation_increment_limit.
// Any other difference (geometry, material, node counts, contacts, tools, participants and
// their commands, the load's control) is a UserError naming the field's path. Whether a
// changed report or end value lies beyond the checkpoint is the coupler's check (it knows the
// checkpoint's h and stroke).
#pragma once

#include <map>
#include <string>

namespace flexdie {

// The changed fields, path -> "old -> new" (e.g. "numerics.equilibrium_iterations" ->
// "2 -> 4", "sheet.strain_increment_limit" -> "(default) -> 0.002"); empty when the two
// scenes are the same field by field. `checkpoint_scene_text` is the checkpoint's scene file,
// named `checkpoint_scene_name` in errors; `scene_file` the branch's scene. A participant whose
// body the coupler does not link (a third-party body) cannot be compared: a UserError unless
// both files are byte-identical.
std::map<std::string, std::string> sceneBranchChanges(const std::string& checkpoint_scene_text,
                                                      const std::string& checkpoint_scene_name,
                                                      const std::string& scene_file);

}  // namespace flexdie
