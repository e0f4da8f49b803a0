#include "protocol/InprocChannel.hpp"

#include <chrono>
#include <condition_variable>
#include <deque>
#include <mutex>

namespace flexdie {

struct InprocLink {
  std::mutex mutex;
  std::condition_variable arrived;
  std::deque<std::string> queue[2];  // queue[s]: messages for side s
  bool closed[2] = {false, false};
};

std::pair<std::unique_ptr<Channel>, std::unique_ptr<Channel>> InprocChannel::makePair(
    const std::string& role) {
  auto link = std::make_shared<InprocLink>();
  return {std::make_unique<InprocChannel>(link, 0, "coupler", role),
          std::make_unique<InprocChannel>(link, 1, role, "coupler")};
}

InprocChannel::InprocChannel(std::shared_ptr<InprocLink> link, int side, std::string self,
                             std::string peer)
    : Channel(std::move(self), std::move(peer)), link_(std::move(link)), side_(side) {}

InprocChannel::~InprocChannel() {
  std::lock_guard lock(link_->mutex);
  link_->closed[side_] = true;
  link_->arrived.notify_all();
}

void InprocChannel::sendBytes(const std::string& bytes) {
  std::lock_guard lock(link_->mutex);
  link_->queue[1 - side_].push_back(bytes);
  link_->arrived.notify_all();
}

std::optional<std::string> InprocChannel::receiveBytes(int timeout_ms) {
  std::unique_lock lock(link_->mutex);
  auto& queue = link_->queue[side_];
  link_->arrived.wait_for(lock, std::chrono::milliseconds(timeout_ms),
                          [&] { return !queue.empty() || link_->closed[1 - side_]; });
  if (queue.empty()) return std::nullopt;
  std::string bytes = std::move(queue.front());
  queue.pop_front();
  return bytes;
}

std::string InprocChannel::peerFailure() {
  std::lock_guard lock(link_->mutex);
  return link_->closed[1 - side_] && link_->queue[side_].empty() ? "its in-process channel closed"
                                                                 : "";
}

}  // namespace flexdie
