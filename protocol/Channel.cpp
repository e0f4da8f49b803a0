#include "protocol/Channel.hpp"

#include <chrono>

#include "base/Error.hpp"
#include "protocol/MessageSizeLimit.hpp"
#include "protocol/Version.hpp"

namespace flexdie {

void Channel::send(wire::Envelope envelope, unsigned long increment) {
  envelope.set_protocol_version(kProtocolVersion);
  envelope.set_sender(self_);
  envelope.set_increment(increment);
  std::string bytes;
  FLEXDIE_ASSERT(envelope.SerializeToString(&bytes), "protobuf serialisation failed");
  bytes_sent_ += bytes.size();
  sendBytes(bytes);
}

wire::Envelope Channel::receive(double timeout_s) {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  const int slice_ms = 50;
  for (;;) {
    if (auto bytes = receiveBytes(slice_ms)) {
      seconds_waiting_ += std::chrono::duration<double>(Clock::now() - start).count();
      bytes_received_ += bytes->size();
      if (const std::size_t limit = messageSizeLimit(shape_); bytes->size() > limit)
        throw UserError("message from '" + peer_ + "' of " + std::to_string(bytes->size()) +
                        " bytes exceeds the limit of " + std::to_string(limit) + " bytes " +
                        (shape_.known
                             ? "for its interface (n = " + std::to_string(shape_.interface_dofs) +
                                   ", m = " + std::to_string(shape_.points) + ")"
                             : "before the handshake") +
                        " (docs/protocol.md, \"Message size\")");
      wire::Envelope envelope;
      if (!envelope.ParseFromString(*bytes))
        throw UserError("message from '" + peer_ + "' is not a valid flexdie Envelope (" +
                        std::to_string(bytes->size()) + " bytes): is the peer a flexdie " +
                        "participant of the same protocol version?");
      checkEnvelope(envelope, peer_, shape_);
      return envelope;
    }
    if (const std::string why = peerFailure(); !why.empty())
      throw PeerLost("'" + peer_ + "' is gone: " + why);
    const double waited = std::chrono::duration<double>(Clock::now() - start).count();
    if (timeout_s > 0 && waited > timeout_s)
      throw PeerLost("no message from '" + peer_ + "' within " + std::to_string(timeout_s) + " s");
  }
}

}  // namespace flexdie
