// Partitioned three-process run = in-process run, for a coupled forming scene with contact
// (coarse scene A, tests/integration/scenes/coarse_scene_a.textproto, to h = 8): the same sheet
// and die classes in threads joined by in-memory channels, against flexdie-coupler --launch with
// flexdie-sheet and flexdie-die as processes over ZeroMQ. The arithmetic is the same, so every
// committed increment (r_min, stroke, h, piston force, pole thickness) must agree to round-off of
// the wire format (doubles are sent bit-exact; history.csv keeps 12 digits): asserted 1e-8.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "coupler/InProcessRun.hpp"
#include "die_efgm/DieModel.hpp"
#include "protocol/SceneLoader.hpp"
#include "sheet_fem/SheetModel.hpp"

namespace flexdie {
namespace {

const std::string kScene =
    std::string(FLEXDIE_SOURCE_DIR) + "/tests/integration/scenes/coarse_scene_a.textproto";

std::vector<std::vector<double>> history(const std::filesystem::path& path,
                                         const std::vector<std::string>& columns) {
  std::ifstream in(path);
  std::string header, line, cell;
  std::getline(in, header);
  std::vector<std::string> names;
  for (std::stringstream h(header); std::getline(h, cell, ',');) names.push_back(cell);
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    for (std::stringstream row(line); std::getline(row, cell, ',');) cells.push_back(cell);
    std::vector<double> values;
    for (const auto& c : columns) {
      const auto it = std::find(names.begin(), names.end(), c);
      EXPECT_NE(it, names.end()) << c;
      values.push_back(std::stod(cells.at(std::size_t(it - names.begin()))));
    }
    rows.push_back(values);
  }
  return rows;
}

TEST(CoupledRunIdentity, ThreeProcessesEqualTheInProcessRunOnCoarseSceneA) {
  const auto base = std::filesystem::temp_directory_path() /
                    ("flexdie_identity_" + std::to_string(::getpid()));
  const SceneParameters scene = loadScene(kScene);
  SheetModel sheet(scene);
  DieModel die(scene);
  const long increments = runInProcess(scene, {{"sheet", &sheet}, {"die", &die}},
                                       InProcessTransport::Memory, (base / "inprocess").string());
  const std::string command = std::string(FLEXDIE_BINARY_DIR) + "/bin/flexdie-coupler --scene " +
                              kScene + " --launch --output " + (base / "processes").string() +
                              " > " + (base / "processes.log").string() + " 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0) << "see " << (base / "processes.log");
  const std::vector<std::string> columns = {"r_min", "stroke", "h", "piston_force",
                                            "pole_thickness"};
  const auto a = history(base / "inprocess" / "history.csv", columns);
  const auto b = history(base / "processes" / "history.csv", columns);
  ASSERT_EQ(long(a.size()), increments);
  ASSERT_EQ(a.size(), b.size());
  double worst = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t c = 0; c < columns.size(); ++c) {
      const double scale = std::max(std::abs(a[i][c]), 1e-300);
      worst = std::max(worst, std::abs(a[i][c] - b[i][c]) / scale);
      EXPECT_LE(std::abs(a[i][c] - b[i][c]), 1e-8 * scale)
          << columns[c] << " at increment " << i + 1;
    }
  std::printf("  %ld increments, largest relative difference %.1e\n", increments, worst);
  EXPECT_NEAR(b.back()[2], 8.0, 1e-9 * 8);
}

}  // namespace
}  // namespace flexdie
