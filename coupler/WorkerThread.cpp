#include "coupler/WorkerThread.hpp"

#include <utility>

#include "base/Error.hpp"

namespace flexdie {

WorkerThread::WorkerThread() : thread_([this] { loop(); }) {}

WorkerThread::~WorkerThread() {
  {
    std::unique_lock lock(mutex_);
    changed_.wait(lock, [this] { return !running_; });
    quit_ = true;
  }
  changed_.notify_all();
  thread_.join();
}

void WorkerThread::start(std::function<void()> job) {
  {
    std::lock_guard lock(mutex_);
    FLEXDIE_ASSERT(!running_, "WorkerThread::start while a job runs");
    job_ = std::move(job);
    running_ = true;
    failure_ = nullptr;
  }
  changed_.notify_all();
}

void WorkerThread::wait() {
  std::unique_lock lock(mutex_);
  changed_.wait(lock, [this] { return !running_; });
  if (failure_) std::rethrow_exception(std::exchange(failure_, nullptr));
}

void WorkerThread::loop() {
  for (;;) {
    std::function<void()> job;
    {
      std::unique_lock lock(mutex_);
      changed_.wait(lock, [this] { return quit_ || job_; });
      if (quit_) return;
      job = std::exchange(job_, nullptr);
    }
    std::exception_ptr failure;
    try {
      job();
    } catch (...) {
      failure = std::current_exception();
    }
    {
      std::lock_guard lock(mutex_);
      failure_ = failure;
      running_ = false;
    }
    changed_.notify_all();
  }
}

}  // namespace flexdie
