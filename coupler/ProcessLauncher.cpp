#include "coupler/ProcessLauncher.hpp"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <fstream>
#include <sstream>
#include <thread>

#include "base/Error.hpp"

extern char** environ;

namespace flexdie {

namespace {

// The coupler's environment, with OMP_THREAD_LIMIT=1 unless the user set it: CHOLMOD's
// supernodal factorisation opens OpenMP teams of a fixed size (4 threads here) whose spinning
// costs more than it gains at the die's size and takes the CPU from the other two processes
// (docs/performance.md, "Design choices").
std::vector<std::string> participantEnvironment() {
  std::vector<std::string> env;
  bool limit = false;
  for (char** e = environ; e && *e; ++e) {
    env.emplace_back(*e);
    limit = limit || env.back().rfind("OMP_THREAD_LIMIT=", 0) == 0;
  }
  if (!limit) env.emplace_back("OMP_THREAD_LIMIT=1");
  return env;
}

}  // namespace

ProcessLauncher::~ProcessLauncher() {
  terminateAll(2.0);
}

void ProcessLauncher::launch(const std::string& role, const std::vector<std::string>& argv) {
  FLEXDIE_ASSERT(!argv.empty(), "empty command for " + role);
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  // Built before fork: the child of a threaded process (ZeroMQ's I/O threads) may only call
  // async-signal-safe functions, so no setenv there.
  const std::vector<std::string> environment = participantEnvironment();
  std::vector<char*> envp;
  for (const auto& e : environment) envp.push_back(const_cast<char*>(e.c_str()));
  envp.push_back(nullptr);
  const pid_t pid = fork();
  if (pid < 0) throw UserError("cannot start '" + argv[0] + "' for " + role + ": fork failed");
  if (pid == 0) {
    // Own process group: a Ctrl-C meant for the run reaches the coupler, which stops the
    // participants in order (Abort) and keeps what was written.
    setpgid(0, 0);
    execvpe(args[0], args.data(), envp.data());
    const std::string message = "flexdie-coupler: cannot execute '" + argv[0] + "' for role " +
                                role + ": " + std::strerror(errno) + "\n";
    (void)!write(2, message.data(), message.size());
    _exit(127);
  }
  children_[role] = Child{pid};
}

void ProcessLauncher::poll(Child& child) {
  if (child.exited || child.pid <= 0) return;
  int status = 0;
  if (waitpid(child.pid, &status, WNOHANG) == child.pid) {
    child.exited = true;
    child.status = status;
  }
}

std::string ProcessLauncher::describe(int status) {
  if (WIFEXITED(status)) return "exited with status " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status))
    return "was killed by signal " + std::to_string(WTERMSIG(status)) + " (" +
           strsignal(WTERMSIG(status)) + ")";
  return "stopped";
}

std::string ProcessLauncher::failureOf(const std::string& role) {
  const auto it = children_.find(role);
  if (it == children_.end()) return {};
  poll(it->second);
  if (!it->second.exited) return {};
  return "its process (pid " + std::to_string(it->second.pid) + ") " + describe(it->second.status);
}

std::vector<std::string> ProcessLauncher::waitAll(double timeout_s) {
  const auto start = std::chrono::steady_clock::now();
  std::vector<std::string> failed;
  for (auto& [role, child] : children_) {
    while (!child.exited &&
           std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() <
               timeout_s) {
      poll(child);
      if (!child.exited) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    if (!child.exited)
      failed.push_back(role + " did not exit within " + std::to_string(timeout_s) + " s");
    else if (!(WIFEXITED(child.status) && WEXITSTATUS(child.status) == 0))
      failed.push_back(role + " " + describe(child.status));
  }
  return failed;
}

void ProcessLauncher::terminateAll(double grace_s) {
  bool any = false;
  for (auto& [role, child] : children_) {
    poll(child);
    if (!child.exited && child.pid > 0) {
      kill(child.pid, SIGTERM);
      any = true;
    }
  }
  if (!any) return;
  waitAll(grace_s);
  for (auto& [role, child] : children_)
    if (!child.exited && child.pid > 0) {
      kill(child.pid, SIGKILL);
      waitpid(child.pid, &child.status, 0);
      child.exited = true;
    }
}

std::map<std::string, pid_t> ProcessLauncher::pids() const {
  std::map<std::string, pid_t> out;
  for (const auto& [role, child] : children_) out[role] = child.pid;
  return out;
}

namespace {

// The NUL-separated command line of a running process, empty when there is none.
std::string commandLineOf(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/cmdline", std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

bool connectedTo(pid_t pid, const std::string& endpoint) {
  const std::string command = commandLineOf(pid);
  const std::string wanted = std::string("--connect") + '\0' + endpoint + '\0';
  return command.find(wanted) != std::string::npos;
}

}  // namespace

std::vector<std::string> ProcessLauncher::stopLeftovers(const std::string& pid_file,
                                                        const std::string& endpoint,
                                                        double grace_s) {
  std::vector<std::pair<std::string, pid_t>> running;
  std::ifstream in(pid_file);
  std::string role;
  long pid = 0;
  while (in >> role >> pid)
    if (pid > 1 && pid != long(getpid()) && connectedTo(pid_t(pid), endpoint)) {
      kill(pid_t(pid), SIGTERM);
      running.emplace_back(role, pid_t(pid));
    }
  std::vector<std::string> stopped;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(grace_s);
  for (const auto& [who, p] : running) {
    while (connectedTo(p, endpoint) && std::chrono::steady_clock::now() < deadline)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    if (connectedTo(p, endpoint)) kill(p, SIGKILL);
    stopped.push_back(who + " (pid " + std::to_string(p) + ")");
  }
  return stopped;
}

}  // namespace flexdie
