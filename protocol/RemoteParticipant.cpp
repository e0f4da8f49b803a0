#include "protocol/RemoteParticipant.hpp"

#include "base/Error.hpp"
#include "protocol/MessageConversion.hpp"

namespace flexdie {

RemoteParticipant::RemoteParticipant(std::unique_ptr<Channel> channel, std::string role,
                                     std::string software, double reply_timeout_s, bool saves_state)
    : channel_(std::move(channel)),
      role_(std::move(role)),
      software_(std::move(software)),
      reply_timeout_s_(reply_timeout_s),
      saves_state_(saves_state) {}

void RemoteParticipant::send(wire::Envelope envelope, long increment) {
  increment_ = increment;
  channel_->send(std::move(envelope), static_cast<unsigned long>(increment));
}

wire::Envelope RemoteParticipant::expect(wire::Envelope::BodyCase body, const char* what) {
  wire::Envelope e = channel_->receive(reply_timeout_s_);
  if (e.has_abort())
    throw UserError("participant '" + role_ + "' stopped the run: " + e.abort().reason());
  if (e.body_case() != body)
    throw UserError("protocol error: expected " + std::string(what) + " from '" + role_ +
                    "' at increment " + std::to_string(increment_) + ", got message type " +
                    std::to_string(static_cast<int>(e.body_case())));
  return e;
}

void RemoteParticipant::postBegin(const IncrementLoad& load) {
  wire::Envelope e;
  toWire(load, *e.mutable_begin_increment());
  send(std::move(e), load.increment);
}

// After a Committed without the `next` asked for, the participant's Abort follows (its reason
// is the error) or, from a participant that sends it late, the next increment's Condensed.
CondensedSystem RemoteParticipant::collectCondensed() {
  const char* what =
      next_missing_ ? "the next increment's Condensed (Committed.next)" : "Condensed";
  next_missing_ = false;
  return fromWire(expect(wire::Envelope::kCondensed, what).condensed());
}

void RemoteParticipant::postInterfaceIncrement(long increment, const InterfaceIncrement& answer) {
  wire::Envelope e;
  toWire(answer, *e.mutable_interface_increment());
  send(std::move(e), increment);
}

Recovery RemoteParticipant::collectRecovery() {
  return fromWire(expect(wire::Envelope::kLimits, "Limits").limits());
}

void RemoteParticipant::postCommit(long increment, const CommitOrder& order) {
  wire::Envelope e;
  toWire(order, *e.mutable_commit());
  next_asked_ = order.next.has_value();
  send(std::move(e), increment);
}

void RemoteParticipant::postCorrection(long increment, const CorrectionIncrement& correction) {
  wire::Envelope e;
  toWire(correction, *e.mutable_correction_increment());
  committed_asked_ = correction.last && correction.next;
  send(std::move(e), increment);
}

void RemoteParticipant::postSettle(long increment, const SettleOrder& order) {
  wire::Envelope e;
  toWire(order, *e.mutable_settle());
  next_asked_ = order.next.has_value();
  send(std::move(e), increment);
}

CommittedAnswer RemoteParticipant::collectCommitted() {
  CommittedAnswer answer = fromWire(expect(wire::Envelope::kCommitted, "Committed").committed());
  next_missing_ = next_asked_ && !answer.next;
  next_asked_ = false;
  return answer;
}

// Answering a CorrectionIncrement with `next`, the Correction carries the Committed unless the
// iteration diverged (the Settle that undoes it follows).
CorrectionAnswer RemoteParticipant::collectCorrection() {
  CorrectionAnswer answer =
      fromWire(expect(wire::Envelope::kCorrection, "Correction").correction());
  if (committed_asked_ && !answer.committed && answer.diverged.empty())
    throw UserError("protocol error: the last Correction from '" + role_ + "' at increment " +
                    std::to_string(increment_) +
                    " lacks the Committed asked for by CorrectionIncrement.next");
  committed_asked_ = false;
  return answer;
}

void RemoteParticipant::finish(long increment, const std::string& reason) {
  wire::Envelope e;
  e.mutable_finish()->set_reason(reason);
  send(std::move(e), increment);
}

void RemoteParticipant::abort(long increment, const std::string& reason,
                              const std::string& output_tag) noexcept {
  try {
    wire::Envelope e;
    e.mutable_abort()->set_reason(reason);
    e.mutable_abort()->set_output_tag(output_tag);
    send(std::move(e), increment);
  } catch (...) {
  }
}

LinkTraffic RemoteParticipant::traffic() const {
  return {double(channel_->bytesSent()), double(channel_->bytesReceived()),
          channel_->secondsWaiting()};
}

}  // namespace flexdie
