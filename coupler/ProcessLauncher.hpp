// Starts participant executables on this machine (flexdie-coupler --launch), watches them and
// reaps them. A child that exits or is killed while the run needs it is reported by failureOf()
// ("exited with status 1", "was killed by signal 9"), which the coupler's channels consult while
// they wait, so a dead participant stops the run at once instead of hanging it.
#pragma once

#include <sys/types.h>

#include <map>
#include <string>
#include <vector>

namespace flexdie {

class ProcessLauncher {
 public:
  ProcessLauncher() = default;
  ~ProcessLauncher();  // terminates whatever still runs
  ProcessLauncher(const ProcessLauncher&) = delete;
  ProcessLauncher& operator=(const ProcessLauncher&) = delete;

  void launch(const std::string& role, const std::vector<std::string>& argv);
  // Non-empty when the role's process is no longer running, with why.
  std::string failureOf(const std::string& role);
  // Waits up to timeout_s for every child to exit; returns the roles that failed, with why.
  std::vector<std::string> waitAll(double timeout_s);
  // SIGTERM, then SIGKILL after grace_s.
  void terminateAll(double grace_s);
  std::map<std::string, pid_t> pids() const;

  // The participants an earlier run launched into the same folder (its participants.pid: "role
  // pid" lines) that still run, connected to `endpoint` (their command line says so), stopped:
  // SIGTERM, SIGKILL after grace_s. A killed coupler leaves them for up to the heartbeat's
  // timeout, and a new coupler on the same ipc:// endpoint would keep them alive, holding their
  // routing ids against the new run's participants. Returns "role (pid N)" of each one stopped.
  static std::vector<std::string> stopLeftovers(const std::string& pid_file,
                                                const std::string& endpoint, double grace_s);

 private:
  struct Child {
    pid_t pid = -1;
    bool exited = false;
    int status = 0;
  };
  void poll(Child& child);
  static std::string describe(int status);
  std::map<std::string, Child> children_;
};

}  // namespace flexdie
