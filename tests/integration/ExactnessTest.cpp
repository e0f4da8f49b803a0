// Exact identity of the coupling (docs/architecture.md): the static-explicit R-minimum scheme makes
// each increment one linear solve, so the partitioned run (three processes, one participant in
// Python), the in-process runs (same classes: local participants without a channel, and over
// in-memory, ZeroMQ inproc:// and ipc:// channels) and the monolithic reference (one dense global
// matrix, no condensation) must agree to round-off.
// Tolerance 1e-10 relative on every nodal displacement after 50 increments: round-off of ~50
// solves of condition ~1e2 is ~1e-13, so 1e-10 leaves margin yet catches any modelling slip
// (a wrong G entry or a dropped tie term changes the answer at 1e-3 or more).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "coupler/InProcessRun.hpp"
#include "protocol/SceneLoader.hpp"
#include "protocol/SpringChainBlock.hpp"
#include "tests/fixtures/MonolithicSpringChains.hpp"
#include "tests/fixtures/TemporaryFolder.hpp"
#include "tests/fixtures/TestTree.hpp"

using namespace flexdie;
namespace fs = std::filesystem;

namespace {

std::string springChainScene() {
  return flexdie::test::sourcePath("cases/spring_chains.textproto");
}

Eigen::VectorXd readDisplacements(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << "missing " << path;
  std::string line;
  std::getline(in, line);
  std::vector<double> u;
  while (std::getline(in, line)) u.push_back(std::stod(line.substr(line.rfind(',') + 1)));
  return Eigen::Map<Eigen::VectorXd>(u.data(), static_cast<Eigen::Index>(u.size()));
}

std::vector<double> historyColumn(const std::string& path, const std::string& column) {
  std::ifstream in(path);
  std::string header, line;
  std::getline(in, header);
  int index = 0;
  for (std::stringstream h(header); std::getline(h, line, ',') && line != column;) ++index;
  std::vector<double> values;
  while (std::getline(in, line)) {
    std::stringstream row(line);
    std::string cell;
    for (int i = 0; i <= index; ++i) std::getline(row, cell, ',');
    values.push_back(std::stod(cell));
  }
  return values;
}

double relativeDifference(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return (a - b).norm() / b.norm();
}

// The scene's spring chains, one per participant.
std::vector<SpringChainParameters> chainsOf(const SceneParameters& scene) {
  std::vector<SpringChainParameters> chains;
  for (const auto& p : scene.participants)
    chains.push_back(readSpringChainBlock(scene.source_file, p.role));
  return chains;
}

struct Reference {
  SceneParameters scene = loadScene(springChainScene());
  MonolithicSpringChains monolithic{scene, chainsOf(scene)};
  Reference() { monolithic.run(); }
};

const Reference& reference() {
  static const Reference r;
  return r;
}

void expectInProcessMatches(InProcessTransport transport, const std::string& folder) {
  const auto& ref = reference();
  std::vector<std::unique_ptr<SpringChain>> chains;
  std::vector<std::pair<std::string, CoupledParticipant*>> participants;
  for (const auto& c : chainsOf(ref.scene)) {
    chains.push_back(std::make_unique<SpringChain>(c));
    participants.emplace_back(c.role, chains.back().get());
  }
  const fs::path out = test::temporaryFolder(folder);
  EXPECT_EQ(runInProcess(ref.scene, participants, transport, out), 50);
  for (std::size_t i = 0; i < chains.size(); ++i) {
    const double difference =
        relativeDifference(chains[i]->displacements(), ref.monolithic.chains()[i]->displacements());
    std::cout << folder << " " << chains[i]->parameters().role << ": relative difference "
              << difference << "\n";
    EXPECT_LT(difference, 1e-10) << chains[i]->parameters().role;
  }
}

}  // namespace

TEST(Exactness, TheStandInStepsAreMostlyLimited) {
  // r_min < 1 in most increments, or the test would not exercise the scaling of the increment.
  int limited = 0;
  for (double r : reference().monolithic.rMin()) limited += r < 1.0;
  EXPECT_GE(limited, 40);
}

TEST(Exactness, LocalParticipantsEqualMonolithic) {
  expectInProcessMatches(InProcessTransport::Direct, "flexdie_exact_direct");
}

TEST(Exactness, InProcessMemoryEqualsMonolithic) {
  expectInProcessMatches(InProcessTransport::Memory, "flexdie_exact_memory");
}

TEST(Exactness, InProcessZmqInprocEqualsMonolithic) {
  expectInProcessMatches(InProcessTransport::ZmqInproc, "flexdie_exact_inproc");
}

TEST(Exactness, InProcessZmqIpcEqualsMonolithic) {
  expectInProcessMatches(InProcessTransport::ZmqIpc, "flexdie_exact_ipc");
}

TEST(Exactness, ThreeProcessesWithAPythonParticipantEqualMonolithic) {
  const auto& ref = reference();
  const fs::path out = test::temporaryFolder("flexdie_exact_processes");
  const std::string command = flexdie::test::buildTree() + "/bin/flexdie-coupler --scene " +
                              springChainScene() + " --launch --output " + out.string();
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  for (const auto& chain : ref.monolithic.chains()) {
    const Eigen::VectorXd u = readDisplacements(out / (chain->parameters().role + "_final.csv"));
    const double difference = relativeDifference(u, chain->displacements());
    std::cout << "three processes " << chain->parameters().role << ": relative difference "
              << difference << "\n";
    EXPECT_LT(difference, 1e-10) << chain->parameters().role;
  }
  const auto r_min = historyColumn(out / "history.csv", "r_min");
  ASSERT_EQ(r_min.size(), 50u);
  for (std::size_t k = 0; k < r_min.size(); ++k)
    EXPECT_NEAR(r_min[k], ref.monolithic.rMin()[k], 1e-10 * r_min[k]) << "increment " << k + 1;
}
