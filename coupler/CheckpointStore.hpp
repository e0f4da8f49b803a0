// A run's checkpoints on disk (docs/protocol.md, "Checkpoint and restart"):
// <output>/checkpoint/<k>/ holds one state file per participant and the coupler's
// (<name>.state), then the manifest, written last and atomically: a checkpoint without a
// manifest is torn and never used. The manifest names the scene file's digest, the software and
// protocol versions, k, and each file's size and digest. The last two complete checkpoints are
// kept.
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
};

class CheckpointStore {
 public:
  // `scene_digest`: contentDigest of the scene file's bytes.
  CheckpointStore(std::string output_folder, std::string scene_digest);

  std::string folderOf(long increment) const;
  std::string fileOf(long increment, const std::string& name) const;
  // The manifest of increment's files, written atomically; then older checkpoints but the last
  // two removed.
  void complete(long increment, const std::map<std::string, StateFileInfo>& files) const;
  // The newest checkpoint whose manifest is whole, of this scene and version, and whose files
  // are whole; why each newer one was skipped into `skipped`. UserError listing them when none.
  CheckpointManifest latest(std::vector<std::string>& skipped) const;

 private:
  // "" when `folder`'s manifest and files are good, else why not; the manifest into `out`.
  std::string check(const std::string& folder, CheckpointManifest& out) const;
  std::vector<long> increments() const;  // of the checkpoint folders, newest first

  std::string root_;  // <output>/checkpoint
  std::string scene_digest_;
};

}  // namespace flexdie
