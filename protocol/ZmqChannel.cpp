#include "protocol/ZmqChannel.hpp"

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <thread>

#include "base/Error.hpp"
#include "protocol/PrintableText.hpp"

namespace flexdie {

zmq::context_t& sharedZmqContext() {
  static zmq::context_t context(1);
  return context;
}

// Socket monitor: records disconnections (with the file descriptor of the dropped link).
// libzmq's I/O thread sends each event to the monitor with a blocking send: an event with no
// reader (this object gone, its socket still closing) would stall the I/O thread, and with it
// every socket of the context. So the monitoring stops before the reader closes.
class ZmqMonitor {
 public:
  ZmqMonitor(zmq::context_t& context, zmq::socket_t& socket, const std::string& name)
      : monitored_(socket.handle()) {
    static int counter = 0;
    const std::string address =
        "inproc://flexdie-monitor-" + name + "-" + std::to_string(++counter);
    if (zmq_socket_monitor(socket.handle(), address.c_str(),
                           ZMQ_EVENT_DISCONNECTED | ZMQ_EVENT_ACCEPTED | ZMQ_EVENT_CONNECTED) != 0)
      throw UserError("cannot monitor ZeroMQ socket: " + std::string(zmq_strerror(zmq_errno())));
    pair_ = zmq::socket_t(context, zmq::socket_type::pair);
    pair_.connect(address);
  }
  ~ZmqMonitor() { zmq_socket_monitor(monitored_, nullptr, 0); }
  ZmqMonitor(const ZmqMonitor&) = delete;
  ZmqMonitor& operator=(const ZmqMonitor&) = delete;
  // Drains the pending events; returns the fds that disconnected. `connected` is set once any
  // connection was made.
  std::vector<int> poll(bool& connected) {
    std::vector<int> dropped;
    for (;;) {
      zmq::message_t event;
      if (!pair_.recv(event, zmq::recv_flags::dontwait)) break;
      zmq::message_t address;
      (void)pair_.recv(address);  // second frame: endpoint
      if (event.size() < 6) continue;
      std::uint16_t id;
      std::int32_t value;
      std::memcpy(&id, event.data(), 2);
      std::memcpy(&value, static_cast<const char*>(event.data()) + 2, 4);
      if (id == ZMQ_EVENT_DISCONNECTED) dropped.push_back(value);
      if (id == ZMQ_EVENT_ACCEPTED || id == ZMQ_EVENT_CONNECTED) connected = true;
    }
    return dropped;
  }

 private:
  void* monitored_;  // outlives this object (declared before it in its owner)
  zmq::socket_t pair_;
};

namespace {
// zmq::poll that treats a signal's interruption (EINTR) as "nothing arrived yet", so a Ctrl-C
// handled by the coupler's loop does not turn into an error in the middle of a message.
void pollFor(zmq::pollitem_t& item, int timeout_ms) {
  try {
    zmq::poll(&item, 1, std::chrono::milliseconds(timeout_ms));
  } catch (const zmq::error_t& e) {
    if (e.num() != EINTR) throw;
    item.revents = 0;
  }
}

void configure(zmq::socket_t& socket) {
  socket.set(zmq::sockopt::linger, 2000);  // let the last messages leave on close
  // Heartbeats (ZMTP PING/PONG, answered by the peer's I/O thread even while it computes): a
  // connection silent for 5 s (a frozen or vanished host) drops, which the monitor reports.
  socket.set(zmq::sockopt::heartbeat_ivl, 1000);
  socket.set(zmq::sockopt::heartbeat_timeout, 5000);
  // No allocation beyond what protobuf can parse (2 GiB); the limits of docs/protocol.md,
  // "Message size", are checked on receipt (Channel::receive).
  socket.set(zmq::sockopt::maxmsgsize, std::int64_t{std::numeric_limits<std::int32_t>::max()});
}

// tcp://:PORT (no address) listens on the loopback interface only: a coupler is reachable from
// other hosts only when an address is given (tcp://0.0.0.0:PORT, tcp://HOST:PORT).
std::string listenAddress(const std::string& endpoint) {
  const std::string bare = "tcp://:";
  if (endpoint.rfind(bare, 0) == 0) return "tcp://127.0.0.1:" + endpoint.substr(bare.size());
  return endpoint;
}
}  // namespace

// ---- participant side ----------------------------------------------------------------------

ZmqChannel::ZmqChannel(const std::string& endpoint, const std::string& role,
                       zmq::context_t& context)
    : Channel(role, "coupler"), socket_(context, zmq::socket_type::dealer), endpoint_(endpoint) {
  configure(socket_);
  socket_.set(zmq::sockopt::routing_id, role);
  monitor_ = std::make_unique<ZmqMonitor>(context, socket_, role);
  try {
    socket_.connect(endpoint);
  } catch (const zmq::error_t& e) {
    throw UserError("cannot connect to '" + endpoint + "': " + e.what() +
                    " (expected tcp://HOST:PORT, ipc://PATH or inproc://NAME)");
  }
}

ZmqChannel::~ZmqChannel() = default;

void ZmqChannel::sendBytes(const std::string& bytes) {
  socket_.send(zmq::buffer(bytes), zmq::send_flags::none);
}

std::optional<std::string> ZmqChannel::receiveBytes(int timeout_ms) {
  zmq::pollitem_t item{socket_.handle(), 0, ZMQ_POLLIN, 0};
  pollFor(item, timeout_ms);
  if (!(item.revents & ZMQ_POLLIN)) return std::nullopt;
  zmq::message_t message;
  (void)socket_.recv(message);
  return message.to_string();
}

std::string ZmqChannel::peerFailure() {
  bool connected = false;
  if (!monitor_->poll(connected).empty())
    return "the connection to the coupler at " + endpoint_ + " was dropped";
  return {};
}

// ---- coupler side --------------------------------------------------------------------------

ZmqRouterHub::ZmqRouterHub(const std::string& endpoint, zmq::context_t& context)
    : socket_(context, zmq::socket_type::router), endpoint_(endpoint) {
  configure(socket_);
  socket_.set(zmq::sockopt::router_mandatory, true);
  monitor_ = std::make_unique<ZmqMonitor>(context, socket_, "hub");
  try {
    socket_.bind(listenAddress(endpoint));
  } catch (const zmq::error_t& e) {
    throw UserError("cannot bind the coupler endpoint '" + endpoint + "': " + e.what() +
                    " (is another coupler running on it?)");
  }
  endpoint_ = socket_.get(zmq::sockopt::last_endpoint);
}

ZmqRouterHub::~ZmqRouterHub() = default;

void ZmqRouterHub::pump(int timeout_ms) {
  zmq::pollitem_t item{socket_.handle(), 0, ZMQ_POLLIN, 0};
  pollFor(item, timeout_ms);
  while (item.revents & ZMQ_POLLIN) {
    zmq::message_t id, body;
    if (!socket_.recv(id, zmq::recv_flags::dontwait)) break;
    (void)socket_.recv(body);
    const std::string peer = id.to_string();
    if (admission_closed_ && !handed_out_.count(peer)) {
      if (strangers_.insert(peer).second)
        std::fprintf(stderr,
                     "flexdie-coupler: dropped a message from '%s' (%zu bytes): not a "
                     "participant of this run (further ones from it are dropped silently)\n",
                     printableText(peer, 64).c_str(), body.size());
      item.revents = 0;
      pollFor(item, 0);
      continue;
    }
    const int fd = zmq_msg_get(body.handle(), ZMQ_SRCFD);  // -1 where there is no fd (inproc)
    if (fd >= 0) peer_of_fd_[fd] = peer;
    queues_[peer].push_back(body.to_string());
    item.revents = 0;
    pollFor(item, 0);
  }
  bool connected = false;
  for (int fd : monitor_->poll(connected)) {
    const auto it = peer_of_fd_.find(fd);
    if (it != peer_of_fd_.end()) failures_[it->second] = "its connection was dropped";
  }
}

std::unique_ptr<Channel> ZmqRouterHub::accept(double timeout_s) {
  class PeerChannel : public Channel {
   public:
    PeerChannel(ZmqRouterHub& hub, const std::string& peer) : Channel("coupler", peer), hub_(hub) {}

   protected:
    void sendBytes(const std::string& bytes) override { hub_.sendTo(peer(), bytes); }
    std::optional<std::string> receiveBytes(int timeout_ms) override {
      return hub_.receiveFrom(peer(), timeout_ms);
    }
    std::string peerFailure() override { return hub_.failureOf(peer()); }

   private:
    ZmqRouterHub& hub_;
  };
  const auto start = std::chrono::steady_clock::now();
  for (;;) {
    for (const auto& [peer, queue] : queues_)
      if (!queue.empty() && !handed_out_.count(peer)) {
        handed_out_.insert(peer);
        return std::make_unique<PeerChannel>(*this, peer);
      }
    const double waited =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (waited > timeout_s) return nullptr;
    pump(50);
  }
}

void ZmqRouterHub::forget(const std::string& peer) {
  handed_out_.erase(peer);
  queues_.erase(peer);
}

void ZmqRouterHub::sendTo(const std::string& peer, const std::string& bytes) {
  try {
    socket_.send(zmq::buffer(peer), zmq::send_flags::sndmore);
    socket_.send(zmq::buffer(bytes), zmq::send_flags::none);
  } catch (const zmq::error_t& e) {
    // The connection is gone; the liveness probe (e.g. the launcher) may know why.
    pump(0);
    if (const std::string why = failureOf(peer); !why.empty())
      throw PeerLost("'" + peer + "' is gone: " + why);
    throw PeerLost("'" + peer + "' is gone: cannot send to it (" + e.what() + ")");
  }
}

std::optional<std::string> ZmqRouterHub::receiveFrom(const std::string& peer, int timeout_ms) {
  auto& queue = queues_[peer];
  if (queue.empty()) pump(timeout_ms);
  if (queue.empty()) return std::nullopt;
  std::string bytes = std::move(queue.front());
  queue.pop_front();
  return bytes;
}

std::string ZmqRouterHub::failureOf(const std::string& peer) {
  if (probe_)
    if (std::string why = probe_(peer); !why.empty()) return why;
  const auto it = failures_.find(peer);
  if (it == failures_.end()) return {};
  // The connection dropped: a dying process closes its sockets just before it can be reaped,
  // so give the probe (the launcher) a moment to say why.
  for (int i = 0; probe_ && i < 50; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    if (std::string why = probe_(peer); !why.empty()) return why;
  }
  return it->second;
}

}  // namespace flexdie
