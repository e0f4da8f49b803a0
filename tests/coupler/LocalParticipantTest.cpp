// coupler/LocalParticipant: a participant object of this process behind the coupler's
// ParticipantLink. Checked: two of them compute at the same time (each post returns at once), a
// failure stops the run naming the participant and its increment, as an Abort over a channel
// does, and an abort with an output tag writes the last committed state.
#include "coupler/LocalParticipant.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <condition_variable>
#include <filesystem>
#include <mutex>

#include "base/Error.hpp"
#include "protocol/SceneLoader.hpp"
#include "protocol/SpringChainBlock.hpp"
#include "tests/fixtures/SpringChain.hpp"
#include "tests/fixtures/TemporaryFolder.hpp"
#include "tests/fixtures/TestTree.hpp"

namespace flexdie {
namespace {

namespace fs = std::filesystem;

const SpringChainParameters& left() {
  static const SpringChainParameters chain =
      readSpringChainBlock(flexdie::test::sourceTree() + "/cases/spring_chains.textproto", "left");
  return chain;
}

IncrementLoad load(long increment) {
  return {increment, 0.05, 0, 0, 1.0};
}

// Both chains must be inside condense() at once: each waits there (up to 10 s) for the other.
struct Meeting {
  std::mutex mutex;
  std::condition_variable arrived;
  int inside = 0;
};

class MeetingChain : public SpringChain {
 public:
  MeetingChain(Meeting& meeting) : SpringChain(left()), meeting_(meeting) {}
  CondensedSystem condense(const IncrementLoad& l) override {
    std::unique_lock lock(meeting_.mutex);
    ++meeting_.inside;
    meeting_.arrived.notify_all();
    met = meeting_.arrived.wait_for(lock, std::chrono::seconds(10),
                                    [&] { return meeting_.inside == 2; });
    lock.unlock();
    return SpringChain::condense(l);
  }
  bool met = false;

 private:
  Meeting& meeting_;
};

TEST(LocalParticipant, TwoParticipantsComputeAtTheSameTime) {
  Meeting meeting;
  MeetingChain a(meeting), b(meeting);
  LocalParticipant la("a", a, fs::temp_directory_path(), "test"),
      lb("b", b, fs::temp_directory_path(), "test");
  la.postBegin(load(1));
  lb.postBegin(load(1));
  EXPECT_EQ(la.collectCondensed().g.size(), 2);
  EXPECT_EQ(lb.collectCondensed().g.size(), 2);
  EXPECT_TRUE(a.met && b.met) << "the second post waited for the first participant's work";
}

class ChainThatBreaksIn2 : public SpringChain {
 public:
  ChainThatBreaksIn2() : SpringChain(left()) {}
  Recovery recover(const Eigen::VectorXd& dx) override {
    if (++recoveries_ == 2) throw NumericalBreakdown("scripted breakdown in recover");
    return SpringChain::recover(dx);
  }

 private:
  int recoveries_ = 0;
};

// One increment through the link: condense, recover, commit with the next increment's load.
CommittedAnswer commitOne(ParticipantLink& link, long k, const CondensedSystem& system) {
  link.postInterfaceIncrement(k, {Eigen::VectorXd::Zero(system.g.size()), {}});
  link.collectRecovery();
  CommitOrder order;
  order.r_min = 0.5;
  order.next = load(k + 1);
  link.postCommit(k, order);
  return link.collectCommitted();
}

TEST(LocalParticipant, AFailureStopsTheRunNamingTheParticipantAndItsIncrement) {
  ChainThatBreaksIn2 chain;
  const fs::path folder = test::temporaryFolder("flexdie_local_participant_failure");
  LocalParticipant link("left", chain, folder, "test");
  link.postBegin(load(1));
  const CommittedAnswer first = commitOne(link, 1, link.collectCondensed());
  EXPECT_TRUE(first.summary.count("time.recover_s"));
  EXPECT_TRUE(first.summary.count("time.transport_s"));
  ASSERT_TRUE(first.next);
  link.postInterfaceIncrement(2, {Eigen::VectorXd::Zero(2), {}});
  try {
    link.collectRecovery();
    FAIL() << "the breakdown was not reported";
  } catch (const UserError& e) {
    EXPECT_STREQ(e.what(),
                 "participant 'left' stopped the run: left at increment 2: scripted breakdown in "
                 "recover");
  }
  fs::remove(folder / "left_stop.csv");
  link.abort(2, "stop", "stop");  // a stopped participant writes nothing more
  EXPECT_FALSE(fs::exists(folder / "left_stop.csv"));
}

TEST(LocalParticipant, AnAbortWithAnOutputTagWritesTheLastCommittedState) {
  SpringChain chain(left());
  const fs::path folder = test::temporaryFolder("flexdie_local_participant_stop");
  LocalParticipant link("left", chain, folder, "test");
  link.postBegin(load(1));
  commitOne(link, 1, link.collectCondensed());
  link.abort(1, "r_min below min_step_fraction", "stop");
  EXPECT_TRUE(fs::exists(folder / "left_stop.csv"));
}

}  // namespace
}  // namespace flexdie
