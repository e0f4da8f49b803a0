#include "coupler/OutOfBalanceMonitor.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace flexdie;

// Each kind of warning once per role, naming role, value and increment; nothing at or below the
// bound (0.05 exactly is still accepted).
TEST(OutOfBalanceMonitor, NamesADriftingOrSilentParticipantOnce) {
  OutOfBalanceMonitor monitor;
  EXPECT_TRUE(monitor.observe(1, "die", {{"residual_norm", 0.05}}).empty());
  const auto first = monitor.observe(7, "die", {{"residual_norm", 0.071}});
  ASSERT_EQ(first.size(), 1u);
  EXPECT_NE(first[0].find("'die' reports residual_norm = 0.071 at increment 7"), std::string::npos)
      << first[0];
  EXPECT_TRUE(monitor.observe(8, "die", {{"residual_norm", 0.2}}).empty());
  const auto silent = monitor.observe(8, "sheet", {{"h", 1.0}});
  ASSERT_EQ(silent.size(), 1u);
  EXPECT_NE(silent[0].find("'sheet' reports no residual_norm (increment 8)"), std::string::npos);
  EXPECT_TRUE(monitor.observe(9, "sheet", {}).empty());
  EXPECT_EQ(monitor.warnings().size(), 2u);
}

TEST(OutOfBalanceMonitor, ANonFiniteResidualIsAboveTheBound) {
  OutOfBalanceMonitor monitor;
  EXPECT_EQ(monitor.observe(3, "die", {{"residual_norm", std::nan("")}}).size(), 1u);
}

// A checkpoint keeps the monitor: restored, it names no role a second time and lists the
// warnings issued before (run.json of a restarted run); its state written again is the same.
TEST(OutOfBalanceMonitor, RestoredMonitorNamesNoRoleTwice) {
  OutOfBalanceMonitor monitor;
  monitor.observe(7, "die", {{"residual_norm", 0.071}});
  monitor.observe(8, "sheet", {{"h", 1.0}});
  StateWriter saved("coupler");
  monitor.saveState(saved);
  StateReader reader(saved.bytes(), "coupler", "test");
  OutOfBalanceMonitor restored;
  restored.restoreState(reader);
  reader.finish();
  EXPECT_EQ(restored.warnings(), monitor.warnings());
  EXPECT_TRUE(restored.observe(9, "die", {{"residual_norm", 0.3}}).empty());
  EXPECT_TRUE(restored.observe(9, "sheet", {}).empty());
  EXPECT_EQ(restored.observe(9, "third", {}).size(), 1u);
  StateWriter again("coupler");
  monitor.saveState(again);
  EXPECT_EQ(again.bytes(), saved.bytes());
}
