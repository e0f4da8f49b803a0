#include "coupler/CheckpointStore.hpp"

#include <algorithm>
#include <filesystem>
#include <sstream>

#include "base/Error.hpp"
#include "base/Version.hpp"
#include "protocol/Version.hpp"

namespace flexdie {
namespace {
constexpr const char* kManifestHeader = "flexdie checkpoint 1";
}

CheckpointStore::CheckpointStore(std::string output_folder, std::string scene_text)
    : root_(std::move(output_folder) + "/checkpoint"),
      scene_text_(std::move(scene_text)),
      scene_digest_(contentDigest(scene_text_)) {}

std::string CheckpointStore::folderOf(long increment) const {
  return root_ + "/" + std::to_string(increment);
}

std::string CheckpointStore::fileOf(long increment, const std::string& name) const {
  return folderOf(increment) + "/" + name + ".state";
}

void CheckpointStore::complete(long increment,
                               const std::map<std::string, StateFileInfo>& files) const {
  writeStateFile(folderOf(increment) + "/scene.textproto", scene_text_);
  std::ostringstream m;
  m << kManifestHeader << "\nscene_digest " << scene_digest_ << "\nsoftware " << kSoftwareVersion
    << "\nprotocol " << kProtocolVersion << "\nincrement " << increment << '\n';
  for (const auto& [name, info] : files)
    m << "file " << name << ' ' << info.bytes << ' ' << info.digest << '\n';
  writeStateFile(folderOf(increment) + "/manifest", m.str());
  const std::vector<long> all = increments();
  for (std::size_t i = 2; i < all.size(); ++i) std::filesystem::remove_all(folderOf(all[i]));
}

std::vector<long> CheckpointStore::increments() const {
  std::vector<long> found;
  std::error_code error;
  for (const auto& entry : std::filesystem::directory_iterator(root_, error)) {
    const std::string name = entry.path().filename().string();
    if (!name.empty() && std::all_of(name.begin(), name.end(), ::isdigit))
      found.push_back(std::stol(name));
  }
  std::sort(found.rbegin(), found.rend());
  return found;
}

std::string CheckpointStore::check(const std::string& folder, CheckpointScene scene,
                                   CheckpointManifest& out) const {
  const std::string manifest = folder + "/manifest";
  if (!std::filesystem::exists(manifest)) return manifest + " is missing (a torn checkpoint)";
  std::istringstream in(readStateFile(manifest));
  std::string line, key;
  std::getline(in, line);
  if (line != kManifestHeader) return manifest + " is not a flexdie checkpoint manifest";
  std::map<std::string, std::string> fields;
  while (in >> key) {
    if (key == "file") {
      std::string name;
      StateFileInfo info;
      in >> name >> info.bytes >> info.digest;
      out.files[name] = info;
    } else {
      in >> fields[key];
    }
  }
  if (scene == CheckpointScene::Same && fields["scene_digest"] != scene_digest_)
    return manifest + " is of another scene file (digest " + fields["scene_digest"] +
           ", this scene's " + scene_digest_ +
           "; to go on with changed numerical settings, branch into a new folder: --restart " +
           std::filesystem::path(root_).parent_path().string() + " --output NEW_FOLDER)";
  if (fields["software"] != kSoftwareVersion ||
      fields["protocol"] != std::to_string(kProtocolVersion))
    return manifest + " is of flexdie " + fields["software"] + " (protocol " + fields["protocol"] +
           "), this is " + kSoftwareVersion + " (protocol " + std::to_string(kProtocolVersion) +
           ")";
  out.increment = std::stol(fields["increment"].empty() ? "0" : fields["increment"]);
  out.folder = folder;
  if (!out.files.count("coupler")) return manifest + " lists no coupler state";
  for (const auto& [name, info] : out.files) {
    const std::string file = out.fileOf(name);
    std::error_code error;
    const auto size = std::filesystem::file_size(file, error);
    if (error || std::int64_t(size) != info.bytes)
      return file + " is missing or truncated (" + std::to_string(error ? 0 : size) + " of " +
             std::to_string(info.bytes) + " bytes)";
    if (contentDigest(readStateFile(file)) != info.digest)
      return file + " does not match its digest";
  }
  if (scene == CheckpointScene::Any &&
      (!std::filesystem::exists(out.sceneFile()) ||
       contentDigest(readStateFile(out.sceneFile())) != fields["scene_digest"]))
    return out.sceneFile() + " (the scene a branch is compared with) is missing or not the " +
           "manifest's scene";
  return {};
}

void CheckpointStore::discardAfter(long increment) const {
  for (long k : increments())
    if (k > increment) std::filesystem::remove_all(folderOf(k));
}

CheckpointManifest CheckpointStore::at(long increment, CheckpointScene scene) const {
  CheckpointManifest m;
  if (const std::string why = check(folderOf(increment), scene, m); !why.empty())
    throw UserError("cannot restart from " + folderOf(increment) + ": " + why);
  return m;
}

CheckpointManifest CheckpointStore::latest(std::vector<std::string>& skipped,
                                           CheckpointScene scene) const {
  for (long k : increments()) {
    CheckpointManifest m;
    const std::string why = check(folderOf(k), scene, m);
    if (why.empty()) return m;
    skipped.push_back(why);
  }
  std::string reasons;
  for (const auto& s : skipped) reasons += "\n  skipped: " + s;
  throw UserError("cannot restart: no usable checkpoint in " + root_ + reasons +
                  "\n(run the scene anew without --restart)");
}

}  // namespace flexdie
