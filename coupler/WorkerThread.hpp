// One job at a time on a thread of its own, the same thread for the object's whole life:
// start() hands a job over and returns at once, wait() returns when it is done and rethrows what
// it threw. A participant computed this way keeps its thread (and so its allocator arenas and
// any thread-local solver state) from one message to the next, as in a process of its own.
#pragma once

#include <condition_variable>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>

namespace flexdie {

class WorkerThread {
 public:
  WorkerThread();
  ~WorkerThread();  // waits for the job in hand, then ends the thread
  WorkerThread(const WorkerThread&) = delete;
  WorkerThread& operator=(const WorkerThread&) = delete;

  // Not while a job runs (wait() first).
  void start(std::function<void()> job);
  // Returns once no job runs; rethrows the failure of the last one, once.
  void wait();

 private:
  void loop();

  std::mutex mutex_;
  std::condition_variable changed_;
  std::function<void()> job_;  // handed over, not yet taken
  bool running_ = false;       // a job handed over and not finished
  bool quit_ = false;
  std::exception_ptr failure_;
  std::thread thread_;  // last: starts once the members above exist
};

}  // namespace flexdie
