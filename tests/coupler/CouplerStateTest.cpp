// Coupler::saveState / the restart of CouplerOptions::restart (docs/protocol.md, "Checkpoint and
// restart"), in one process on the coarse scene A (sheet and die as local participants, contact
// and the interface force correction in the coupler's state), cut at end.increments = 14 with a
// checkpoint at increment 10. Checked: a fresh coupler restored from the checkpoint's
// coupler.state writes the same bytes again, and restored with the participants' states it runs
// increments 11 to 14 to the same history rows (every non-timing column) as the uninterrupted run.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "base/StateFile.hpp"
#include "coupler/CheckpointStore.hpp"
#include "coupler/Coupler.hpp"
#include "coupler/InProcessRun.hpp"
#include "coupler/LocalParticipant.hpp"
#include "die_efgm/DieModel.hpp"
#include "protocol/DieBlock.hpp"
#include "protocol/SceneLoader.hpp"
#include "protocol/SheetBlock.hpp"
#include "sheet_fem/SheetModel.hpp"
#include "tests/fixtures/TemporaryFolder.hpp"
#include "tests/fixtures/TestTree.hpp"

namespace flexdie {
namespace {

namespace fs = std::filesystem;

const std::string& sceneFile() {
  static const std::string file =
      test::sourceTree() + "/tests/integration/scenes/restart_scene_a.textproto";
  return file;
}

SceneParameters shortScene() {
  SceneParameters scene = loadScene(sceneFile());
  scene.end.increments = 14;  // restart_scene_a checkpoints every 10 increments
  return scene;
}

// history.csv's rows without the timing columns (seconds.*, bytes.*).
std::vector<std::vector<std::string>> physicalRows(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::vector<std::string>> rows;
  std::vector<bool> keep;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells, kept;
    std::stringstream cells_in(line);
    for (std::string cell; std::getline(cells_in, cell, ',');) cells.push_back(cell);
    if (keep.empty())
      for (const auto& name : cells)
        keep.push_back(name.rfind("seconds.", 0) != 0 && name.rfind("bytes.", 0) != 0);
    for (std::size_t i = 0; i < cells.size(); ++i)
      if (i >= keep.size() || keep[i]) kept.push_back(cells[i]);
    rows.push_back(kept);
  }
  return rows;
}

class CouplerState : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    full_ = test::temporaryFolder("coupler_state_full").string();
    const SceneParameters scene = shortScene();
    SheetModel sheet(readSheetBlock(sceneFile(), "sheet"), scene);
    DieModel die(readDieBlock(sceneFile(), "die"), scene);
    runInProcess(scene, {{"sheet", &sheet}, {"die", &die}}, InProcessTransport::Direct, full_);
  }

  // A coupler of `output` restored from the full run's checkpoint of increment 10.
  static std::unique_ptr<Coupler> restored(const std::string& output) {
    CouplerOptions options;
    options.run_id = "test";
    options.output_folder = output;
    options.scene_text = readStateFile(sceneFile());
    options.restart = CheckpointStore(full_, options.scene_text).at(10);
    options.restart_run_folder = full_;
    return std::make_unique<Coupler>(shortScene(), options);
  }

  static inline std::string full_;
};

TEST_F(CouplerState, RestoredCouplerWritesTheSameBytes) {
  const std::string file = full_ + "/checkpoint/10/coupler.state";
  ASSERT_TRUE(fs::exists(file));
  const auto coupler = restored(test::temporaryFolder("coupler_state_bytes").string());
  StateWriter again("coupler");
  coupler->saveState(again);
  EXPECT_EQ(again.bytes().size(), readStateFile(file).size());
  EXPECT_EQ(contentDigest(again.bytes()), contentDigest(readStateFile(file)));
}

TEST_F(CouplerState, RestoredRunContinuesBitwise) {
  const std::string output = test::temporaryFolder("coupler_state_run").string();
  const SceneParameters scene = shortScene();
  SheetModel sheet(readSheetBlock(sceneFile(), "sheet"), scene);
  DieModel die(readDieBlock(sceneFile(), "die"), scene);
  for (auto [role, participant] :
       {std::pair<std::string, CoupledParticipant*>{"sheet", &sheet}, {"die", &die}}) {
    const std::string state_file = full_ + "/checkpoint/10/" + role + ".state";
    StateReader state(readStateFile(state_file), role, state_file);
    participant->restoreState(state);
    state.finish();
  }
  const auto coupler = restored(output);
  std::vector<std::unique_ptr<ParticipantLink>> links;
  links.push_back(std::make_unique<LocalParticipant>("sheet", sheet, output, "test"));
  links.push_back(std::make_unique<LocalParticipant>("die", die, output, "test"));
  coupler->setParticipants(std::move(links));
  EXPECT_EQ(coupler->run(), 14);
  const auto expected = physicalRows(full_ + "/history.csv");
  ASSERT_EQ(expected.size(), 15u);  // the header and 14 rows
  EXPECT_EQ(physicalRows(output + "/history.csv"), expected);
  // The end checkpoint of the restored run: each participant's file is the uninterrupted run's,
  // byte for byte (compared by digest, not printed). The coupler's is not: its last summary holds
  // the increment's timings (seconds.*).
  for (const char* name : {"sheet", "die"})
    EXPECT_EQ(contentDigest(readStateFile(output + "/checkpoint/14/" + name + ".state")),
              contentDigest(readStateFile(full_ + "/checkpoint/14/" + name + ".state")))
        << name;
}

}  // namespace
}  // namespace flexdie
