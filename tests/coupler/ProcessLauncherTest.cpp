// coupler/ProcessLauncher: the participants' environment. Each child is /bin/sh testing its own
// environment and exiting 0 or 1, so waitAll() reports a failure exactly when the variable the
// launcher promises is missing or overridden.
#include <gtest/gtest.h>

#include <cstdlib>

#include "coupler/ProcessLauncher.hpp"

namespace flexdie {
namespace {

std::vector<std::string> runShell(const std::string& script) {
  ProcessLauncher launcher;
  launcher.launch("shell", {"/bin/sh", "-c", script});
  return launcher.waitAll(10.0);
}

// Unset, the participants get OMP_THREAD_LIMIT=1 (CHOLMOD's OpenMP teams,
// docs/performance.md, "Design choices").
TEST(ProcessLauncher, ParticipantsRunWithOneOpenMpThreadByDefault) {
  const char* saved = std::getenv("OMP_THREAD_LIMIT");
  const std::string before = saved ? saved : "";
  unsetenv("OMP_THREAD_LIMIT");
  EXPECT_TRUE(runShell("test \"$OMP_THREAD_LIMIT\" = 1").empty());
  // The rest of the environment is passed on.
  setenv("FLEXDIE_LAUNCHER_PROBE", "kept", 1);
  EXPECT_TRUE(runShell("test \"$FLEXDIE_LAUNCHER_PROBE\" = kept").empty());
  unsetenv("FLEXDIE_LAUNCHER_PROBE");
  // A user's own limit is kept.
  setenv("OMP_THREAD_LIMIT", "3", 1);
  EXPECT_TRUE(runShell("test \"$OMP_THREAD_LIMIT\" = 3").empty());
  // And a child whose test fails is reported: the checks above can fail.
  EXPECT_EQ(runShell("test \"$OMP_THREAD_LIMIT\" = 1").size(), 1u);
  if (saved)
    setenv("OMP_THREAD_LIMIT", before.c_str(), 1);
  else
    unsetenv("OMP_THREAD_LIMIT");
}

}  // namespace
}  // namespace flexdie
