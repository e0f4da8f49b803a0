// ZeroMQ transport. The coupler binds one ROUTER socket (ZmqRouterHub); each participant
// connects a DEALER whose routing id is its role (ZmqChannel). Any endpoint ZeroMQ knows works:
// ipc:// (default, one machine), tcp:// (other hosts), inproc:// (one process, shared context).
// Liveness: a socket monitor reports a dropped connection, so a killed peer is noticed at once
// (TCP heartbeats catch a silent host).
#pragma once

#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <zmq.hpp>

#include "protocol/Channel.hpp"

namespace flexdie {

zmq::context_t& sharedZmqContext();

class ZmqMonitor;

// Participant side: a DEALER connected to the coupler.
class ZmqChannel : public Channel {
 public:
  ZmqChannel(const std::string& endpoint, const std::string& role,
             zmq::context_t& context = sharedZmqContext());
  ~ZmqChannel() override;

 protected:
  void sendBytes(const std::string& bytes) override;
  std::optional<std::string> receiveBytes(int timeout_ms) override;
  std::string peerFailure() override;

 private:
  zmq::socket_t socket_;
  std::unique_ptr<ZmqMonitor> monitor_;
  std::string endpoint_;
};

// Coupler side: one bound ROUTER, a queue per peer, channels handed out as peers connect.
class ZmqRouterHub {
 public:
  explicit ZmqRouterHub(const std::string& endpoint, zmq::context_t& context = sharedZmqContext());
  ~ZmqRouterHub();
  const std::string& endpoint() const { return endpoint_; }

  // Waits up to timeout_s for a peer not seen before; returns its channel (whose first message,
  // its Hello, is already queued), or nullptr on timeout.
  std::unique_ptr<Channel> accept(double timeout_s);
  // The peer's channel was dropped in the handshake: forget it, so that a later Hello under the
  // same routing id (the participant restarted) is accepted anew.
  void forget(const std::string& peer);
  // The handshake is over: from now on a message from a peer without a channel is dropped (and
  // named once on stderr, escaped) instead of queued.
  void closeAdmission() { admission_closed_ = true; }

  // Used by the hub's channels.
  void sendTo(const std::string& peer, const std::string& bytes);
  std::optional<std::string> receiveFrom(const std::string& peer, int timeout_ms);
  std::string failureOf(const std::string& peer);
  // An extra liveness source, e.g. the launcher's view of its child processes.
  void setLivenessProbe(std::function<std::string(const std::string& peer)> probe) {
    probe_ = std::move(probe);
  }

 private:
  void pump(int timeout_ms);  // move whatever arrived into the queues, watch the monitor

  zmq::socket_t socket_;
  std::unique_ptr<ZmqMonitor> monitor_;
  std::string endpoint_;
  std::map<std::string, std::deque<std::string>> queues_;
  std::set<std::string> handed_out_;
  bool admission_closed_ = false;
  std::set<std::string> strangers_;  // named on stderr already
  std::map<int, std::string> peer_of_fd_;
  std::map<std::string, std::string> failures_;
  std::function<std::string(const std::string&)> probe_;
};

}  // namespace flexdie
