// The coupler's equilibrium iteration as a protocol (Coupler::iterateEquilibrium), in one
// process on the stand-in spring chains (cases/spring_chains.textproto with
// numerics.equilibrium_iterations: 2), each test twice: over in-memory channels (RemoteParticipant
// and ParticipantClient) and with local participants (LocalParticipant, no channel); with
// participants whose corrections follow a script:
// their right-hand side is zero (so the run's path is that of the paper's scheme, whatever the
// coupler decides) and their residual norm is scripted per increment. Checked: a falling
// residual is kept, a rising one undone (revertCorrection on every participant, Settle.revert),
// a correction that cannot be applied (NumericalBreakdown) undone and marked diverged, and the
// back-off after undone iterations skips 1, 2, 4, ... increments.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>

#include "base/Error.hpp"
#include "coupler/InProcessRun.hpp"
#include "protocol/SceneLoader.hpp"
#include "protocol/SpringChainBlock.hpp"
#include "tests/fixtures/MonolithicSpringChains.hpp"
#include "tests/fixtures/SpringChain.hpp"
#include "tests/fixtures/TemporaryFolder.hpp"
#include "tests/fixtures/TestTree.hpp"

namespace flexdie {
namespace {

namespace fs = std::filesystem;

enum class Script { Converges, Grows, Breaks, CannotCondenseAhead };

// A spring chain whose corrections are scripted: Converges (residual 0.1, then / 100 per
// correction), Grows (0.1, then x 2), Breaks (applyCorrection throws) or CannotCondenseAhead
// (converges, but condense() throws at a corrected state, as a die crushed by the correction
// would: protocol version 3 condenses the next increment there before the coupler decides)
// from `from` on.
class ScriptedChain : public SpringChain {
 public:
  ScriptedChain(const SpringChainParameters& p, long from, Script after)
      : SpringChain(p), from_(from), after_(after) {}

  // The maps count per committed increment: since protocol version 3 the next increment is
  // condensed before this one's iteration is settled.
  CondensedSystem condense(const IncrementLoad& load) override {
    if (corrected_ && after_ == Script::CannotCondenseAhead && increment_ >= from_) {
      ++failed_condensations_[increment_];
      throw NumericalBreakdown("scripted: no tangent at the corrected state");
    }
    trial_increment_ = load.increment;
    return SpringChain::condense(load);
  }
  Summary commit(double r_min) override {
    increment_ = trial_increment_;
    residual_ = 0.1;
    corrected_ = false;
    return SpringChain::commit(r_min);
  }
  CorrectionSystem condenseCorrection() override {
    CorrectionSystem c = SpringChain::condenseCorrection();  // g = 0
    c.residual_norm = residual_;
    ++condensed_[increment_];
    return c;
  }
  void applyCorrection(const Eigen::VectorXd& dx) override {
    EXPECT_EQ(dx.norm(), 0.0) << "a zero right-hand side must give a zero correction";
    ++applied_[increment_];
    const Script s = increment_ >= from_ ? after_ : Script::Converges;
    if (s == Script::Breaks) throw NumericalBreakdown("scripted breakdown");
    residual_ *= s == Script::Grows ? 2.0 : 0.01;
    corrected_ = true;
  }
  void revertCorrection() override {
    ++reverted_[increment_];
    residual_ = 0.1;
    corrected_ = false;
  }

  std::map<long, int> condensed_, applied_, reverted_, failed_condensations_;

 private:
  long from_;
  Script after_;
  long trial_increment_ = 0, increment_ = 0;
  double residual_ = 0.1;
  bool corrected_ = false;  // a correction applied since the commit
};

struct ScriptedRun {
  std::vector<std::unique_ptr<ScriptedChain>> chains;
  std::vector<std::map<std::string, std::string>> rows;  // history.csv
};

// Runs the spring chains with two iterations; the first chain follows `after` from increment
// `from` on, the others always converge.
ScriptedRun runScripted(long from, Script after, const std::string& folder,
                        InProcessTransport transport) {
  SceneParameters scene = loadScene(flexdie::test::sourceTree() + "/cases/spring_chains.textproto");
  scene.numerics.equilibrium_iterations = 2;
  ScriptedRun r;
  std::vector<std::pair<std::string, CoupledParticipant*>> participants;
  for (const auto& p : scene.participants) {
    const SpringChainParameters c = readSpringChainBlock(scene.source_file, p.role);
    r.chains.push_back(
        std::make_unique<ScriptedChain>(c, r.chains.empty() ? from : 1000000, after));
    participants.emplace_back(c.role, r.chains.back().get());
  }
  const fs::path out = test::temporaryFolder(folder);
  EXPECT_EQ(runInProcess(scene, participants, transport, out), 50);
  std::ifstream in(out / "history.csv");
  std::string line, cell;
  std::getline(in, line);
  std::vector<std::string> names;
  for (std::stringstream h(line); std::getline(h, cell, ',');) names.push_back(cell);
  while (std::getline(in, line)) {
    std::map<std::string, std::string> row;
    std::stringstream s(line);
    for (const auto& name : names) {
      if (!std::getline(s, cell, ',')) cell.clear();
      row[name] = cell;
    }
    r.rows.push_back(row);
  }
  return r;
}

class EquilibriumIteration : public ::testing::TestWithParam<InProcessTransport> {
 protected:
  ScriptedRun run(long from, Script after, const std::string& folder) const {
    return runScripted(from, after, folder + suffix(), GetParam());
  }
  std::string suffix() const { return GetParam() == InProcessTransport::Direct ? "_direct" : ""; }
};

TEST_P(EquilibriumIteration, AFallingResidualIsKept) {
  const ScriptedRun r = run(1000000, Script::Converges, "flexdie_equilibrium_kept");
  ASSERT_EQ(r.rows.size(), 50u);
  int iterated = 0;
  for (const auto& row : r.rows) {
    if (row.at("residual_norm.committed").empty()) continue;  // a landing increment
    ++iterated;
    EXPECT_EQ(row.at("equilibrium.corrections"), "2") << row.at("increment");
    EXPECT_EQ(row.at("equilibrium.reverted"), "0") << row.at("increment");
  }
  EXPECT_GE(iterated, 45);
  for (const auto& chain : r.chains) EXPECT_TRUE(chain->reverted_.empty());
}

// Increment 10 fails (1 in a row: skip 1), 12 fails (2: skip 2), 15 (skip 4), 20 (skip 8),
// 29 (skip 16), 46 (skip 32): no other increment from 10 on iterates. Each iterated one from 10
// on is undone (diverged as given), and every participant returns to its committed state.
const std::vector<long> kUndoneFrom10 = {10, 12, 15, 20, 29, 46};

void expectUndoneAndBackedOff(const ScriptedRun& r, const char* diverged) {
  std::vector<long> iterated;
  for (const auto& row : r.rows) {
    const long k = std::stol(row.at("increment"));
    if (k < 10 || row.at("residual_norm.committed").empty()) continue;
    iterated.push_back(k);
    EXPECT_EQ(row.at("equilibrium.reverted"), "1") << k;
    EXPECT_EQ(row.at("equilibrium.diverged"), diverged) << k;
  }
  EXPECT_EQ(iterated, kUndoneFrom10);
  for (const auto& chain : r.chains)
    for (long k : kUndoneFrom10) EXPECT_EQ(chain->reverted_.count(k), 1u) << k;
}

TEST_P(EquilibriumIteration, ARisingResidualIsUndoneAndBackedOff) {
  expectUndoneAndBackedOff(run(10, Script::Grows, "flexdie_equilibrium_undone"), "0");
}

TEST_P(EquilibriumIteration, ACorrectionThatCannotBeAppliedIsUndoneAsDiverged) {
  const ScriptedRun r = run(10, Script::Breaks, "flexdie_equilibrium_diverged");
  const auto& row = r.rows.at(9);  // increment 10
  EXPECT_EQ(row.at("equilibrium.reverted"), "1");
  EXPECT_EQ(row.at("equilibrium.diverged"), "1");
  // One correction was tried, none more after the breakdown.
  EXPECT_EQ(r.chains[0]->applied_.at(10), 1);
  EXPECT_EQ(r.chains[0]->condensed_.at(10), 2);
}

// Protocol version 3: a participant that cannot condense the next increment at its corrected
// state reports the iteration as diverged; the coupler undoes it and the participant condenses
// from the committed trial's state, so the run goes on to its end (50 increments) with the same
// back-off as for a growing residual.
TEST_P(EquilibriumIteration, ANextIncrementThatCannotBeCondensedAheadUndoesTheIteration) {
  const ScriptedRun r = run(10, Script::CannotCondenseAhead, "flexdie_equilibrium_condense_ahead");
  expectUndoneAndBackedOff(r, "1");
  for (long k : kUndoneFrom10) EXPECT_EQ(r.chains[0]->failed_condensations_.at(k), 1) << k;
}

// A participant that cannot condense the next increment after a plain Commit answers the
// Committed without it and stops the run: increment k's history row is written, and the error
// names the participant and increment k + 1.
class ChainThatStopsAt : public SpringChain {
 public:
  ChainThatStopsAt(const SpringChainParameters& p, long at) : SpringChain(p), at_(at) {}
  CondensedSystem condense(const IncrementLoad& load) override {
    if (load.increment == at_) throw NumericalBreakdown("scripted breakdown in condense");
    return SpringChain::condense(load);
  }

 private:
  long at_;
};

TEST_P(EquilibriumIteration, ANextIncrementThatCannotBeCondensedStopsAfterTheHistoryRow) {
  SceneParameters scene = loadScene(flexdie::test::sourceTree() + "/cases/spring_chains.textproto");
  scene.numerics.equilibrium_iterations = 0;
  std::vector<std::unique_ptr<SpringChain>> chains;
  std::vector<std::pair<std::string, CoupledParticipant*>> participants;
  for (const auto& p : scene.participants) {
    const SpringChainParameters c = readSpringChainBlock(scene.source_file, p.role);
    if (chains.empty())
      chains.push_back(std::make_unique<ChainThatStopsAt>(c, 7));
    else
      chains.push_back(std::make_unique<SpringChain>(c));
    participants.emplace_back(c.role, chains.back().get());
  }
  const fs::path out = test::temporaryFolder("flexdie_condense_ahead_stops" + suffix());
  try {
    runInProcess(scene, participants, GetParam(), out);
    FAIL() << "the run went on past a participant that could not condense";
  } catch (const UserError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("at increment 7"), std::string::npos) << what;
    EXPECT_NE(what.find("scripted breakdown in condense"), std::string::npos) << what;
    EXPECT_NE(what.find("'" + participants[0].first + "'"), std::string::npos) << what;
  }
  std::ifstream in(out / "history.csv");
  std::string line, last;
  while (std::getline(in, line)) last = line;
  EXPECT_EQ(last.substr(0, last.find(',')), "6") << "increment 6's row is in history.csv";
}

INSTANTIATE_TEST_SUITE_P(Transports, EquilibriumIteration,
                         ::testing::Values(InProcessTransport::Memory, InProcessTransport::Direct),
                         [](const auto& info) {
                           return info.param == InProcessTransport::Direct ? "LocalParticipants"
                                                                           : "MemoryChannels";
                         });

}  // namespace
}  // namespace flexdie
