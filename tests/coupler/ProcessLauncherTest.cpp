// coupler/ProcessLauncher: the participants' environment. Each child is /bin/sh testing its own
// environment and exiting 0 or 1, so waitAll() reports a failure exactly when the variable the
// launcher promises is missing or overridden.
#include <gtest/gtest.h>

#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <thread>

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

namespace flexdie {
namespace {

// Participants left by an earlier run into the folder (its participants.pid) that still run and
// connect to the endpoint are stopped and named; one of another endpoint, and a pid that no
// longer runs, are left alone.
TEST(ProcessLauncher, StopsTheParticipantsAnEarlierRunLeft) {
  const std::string folder =
      ::testing::TempDir() + "/flexdie_leftovers_" + std::to_string(getpid());
  std::filesystem::create_directories(folder);
  const std::string mine = "ipc://" + folder + "/coupler.ipc";
  ProcessLauncher earlier;  // stand-ins: a shell that sleeps, with a participant's arguments
  earlier.launch("sheet", {"/bin/sh", "-c", "sleep 30", "sh", "--connect", mine});
  earlier.launch("other", {"/bin/sh", "-c", "sleep 30", "sh", "--connect", "ipc:///elsewhere"});
  {
    std::ofstream pids(folder + "/participants.pid");
    for (const auto& [role, pid] : earlier.pids()) pids << role << ' ' << pid << '\n';
    pids << "die 999999999\n";  // gone
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(50));  // both have exec'd their shell
  const std::vector<std::string> stopped =
      ProcessLauncher::stopLeftovers(folder + "/participants.pid", mine, 5.0);
  ASSERT_EQ(stopped.size(), 1u);
  EXPECT_EQ(stopped[0], "sheet (pid " + std::to_string(earlier.pids().at("sheet")) + ")");
  EXPECT_NE(earlier.failureOf("sheet"), "");  // it no longer runs
  EXPECT_EQ(earlier.failureOf("other"), "");  // still running
  earlier.terminateAll(1.0);
  std::filesystem::remove_all(folder);
}

}  // namespace
}  // namespace flexdie
