// A run's checkpoints on disk (docs/protocol.md, "Checkpoint and restart"):
// <output>/checkpoint/<k>/ holds one state file per participant and the coupler's
// (<name>.state), the scene file's text (scene.textproto, what a branch is compared with), then
// the manifest, written last and atomically: a checkpoint without a manifest is torn and never
// used. The manifest names the scene file's digest, the software and protocol versions, k, and
// each file's size and digest. The last two complete checkpoints are kept.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "base/StateFile.hpp"

namespace flexdie {

struct CheckpointManifest {
  long increment = 0;
  std::string folder;                          // <output>/checkpoint/<k>
  std::map<std::string, StateFileInfo> files;  // by name: "coupler" and each role

  std::string fileOf(const std::string& name) const { return folder + "/" + name + ".state"; }
  std::string sceneFile() const { return folder + "/scene.textproto"; }
};

// Which checkpoints latest() takes: of this scene file only (a restart), or of any scene whose
// text the checkpoint keeps (a branch, which compares the scenes itself: protocol/SceneBranch).
enum class CheckpointScene { Same, Any };

class CheckpointStore {
 public:
  // `scene_text`: the scene file's bytes (its digest goes into each manifest, the text into each
  // checkpoint folder).
  CheckpointStore(std::string output_folder, std::string scene_text);

  std::string folderOf(long increment) const;
  std::string fileOf(long increment, const std::string& name) const;
  // The manifest of increment's files, written atomically; then older checkpoints but the last
  // two removed.
  void complete(long increment, const std::map<std::string, StateFileInfo>& files) const;
  // The newest checkpoint whose manifest is whole, of this scene and version, and whose files
  // are whole; why each newer one was skipped into `skipped`. UserError listing them when none.
  CheckpointManifest latest(std::vector<std::string>& skipped,
                            CheckpointScene scene = CheckpointScene::Same) const;
  // A restart in place from `increment`: the checkpoint folders of later increments (of the run
  // it goes on from, or torn) are removed, so that the run's own later ones take their place.
  void discardAfter(long increment) const;
  // The checkpoint of `increment`; UserError saying why when it is not usable.
  CheckpointManifest at(long increment, CheckpointScene scene = CheckpointScene::Same) const;

 private:
  // "" when `folder`'s manifest and files are good, else why not; the manifest into `out`.
  std::string check(const std::string& folder, CheckpointScene scene,
                    CheckpointManifest& out) const;
  std::vector<long> increments() const;  // of the checkpoint folders, newest first

  std::string root_;  // <output>/checkpoint
  std::string scene_text_;
  std::string scene_digest_;
};

}  // namespace flexdie
