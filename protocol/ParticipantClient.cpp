#include "protocol/ParticipantClient.hpp"

#include <algorithm>

#include "base/Error.hpp"
#include "protocol/MessageConversion.hpp"
#include "protocol/Version.hpp"
#include "protocol/WireConversion.hpp"

namespace flexdie {

ParticipantClient::ParticipantClient(Channel& channel, std::string run_id, double timeout_s,
                                     double handshake_timeout_s)
    : channel_(channel),
      run_id_(std::move(run_id)),
      timeout_s_(timeout_s),
      handshake_timeout_s_(handshake_timeout_s) {}

wire::Envelope ParticipantClient::expect(wire::Envelope::BodyCase body, const char* what) {
  wire::Envelope e = channel_.receive(timeout_s_);
  check(e, {body}, what);
  return e;
}

void ParticipantClient::check(const wire::Envelope& e,
                              std::initializer_list<wire::Envelope::BodyCase> bodies,
                              const char* what) const {
  if (e.has_abort()) {
    const std::string aborted = "the coupler aborted the run at increment " +
                                std::to_string(e.increment()) + ": " + e.abort().reason();
    if (!e.abort().output_tag().empty() && responder_) {
      try {  // the last committed state, for the diagnosis of the stop
        responder_->writeOutput(e.abort().output_tag());
      } catch (const std::exception& failure) {
        throw UserError(aborted + " (and writing the output of the last committed state failed: " +
                        failure.what() + ")");
      }
    }
    throw UserError(aborted);
  }
  const bool expected = std::find(bodies.begin(), bodies.end(), e.body_case()) != bodies.end();
  if (!expected && !(*bodies.begin() == wire::Envelope::kBeginIncrement && e.has_finish()))
    throw UserError("protocol error at increment " + std::to_string(increment()) + ": expected " +
                    what + " from the coupler, got message type " +
                    std::to_string(static_cast<int>(e.body_case())));
}

std::string ParticipantClient::connect(const CoupledParticipant& participant) {
  const InterfaceGeometry geometry = participant.interfaceGeometry();
  wire::Envelope hello;
  auto& h = *hello.mutable_hello();
  h.set_role(channel_.self());
  h.set_run_id(run_id_);
  h.set_software(std::string("flexdie ") + kSoftwareVersion);
  h.set_interface_dofs(static_cast<unsigned>(geometry.G.cols()));
  toWire(geometry, *h.mutable_geometry());
  h.set_saves_state(participant.savesState());
  channel_.send(hello, 0);
  double wait = timeout_s_;
  if (handshake_timeout_s_ > 0 && (wait <= 0 || handshake_timeout_s_ < wait))
    wait = handshake_timeout_s_;
  const wire::Envelope welcome = channel_.receive(wait);
  check(welcome, {wire::Envelope::kWelcome}, "Welcome");
  if (welcome.welcome().run_id() != run_id_)
    throw UserError("the coupler runs '" + welcome.welcome().run_id() + "', this participant was " +
                    "started for run '" + run_id_ + "'");
  channel_.setPeerShape({static_cast<unsigned>(geometry.G.cols()),
                         static_cast<unsigned>(geometry.points.cols()), true});
  output_folder_ = welcome.welcome().output_folder();
  restore_file_ = welcome.welcome().restore_file();
  return output_folder_;
}

long ParticipantClient::exchange(CoupledParticipant& participant) {
  responder_ = std::make_unique<ParticipantResponder>(channel_.self(), participant, output_folder_,
                                                      [this] { return channel_.secondsWaiting(); });
  try {
    if (!restore_file_.empty()) responder_->restore(restore_file_);
    wire::Envelope e = expect(wire::Envelope::kBeginIncrement, "BeginIncrement");
    for (;;) {
      if (e.has_finish()) return increment();
      if (e.has_begin_increment()) {
        const long k = static_cast<long>(e.increment());
        wire::Envelope condensed;
        toWire(responder_->condense(fromWire(e.begin_increment(), k)),
               *condensed.mutable_condensed());
        channel_.send(condensed, k);
        e = expect(wire::Envelope::kInterfaceIncrement, "InterfaceIncrement");
      } else if (e.increment() != static_cast<unsigned long>(increment() + 1)) {
        // The InterfaceIncrement of the increment condensed with the last Committed.
        throw UserError("protocol error: InterfaceIncrement for increment " +
                        std::to_string(e.increment()) + " after the Condensed of increment " +
                        std::to_string(increment() + 1));
      }
      e = serveIncrement(e);
    }
  } catch (const PeerLost&) {
    throw;
  } catch (const std::exception& e) {
    wire::Envelope abort;
    abort.mutable_abort()->set_reason(responder_->stopReason(e));
    try {
      channel_.send(abort, increment());
    } catch (...) {
    }
    throw;
  }
}

wire::Envelope ParticipantClient::serveIncrement(const wire::Envelope& answer) {
  const Recovery recovery = responder_->recover(fromWire(answer.interface_increment()));
  wire::Envelope limits;
  toWire(recovery, *limits.mutable_limits());
  channel_.send(limits, increment());

  const wire::Envelope e = expect(wire::Envelope::kCommit, "Commit");
  auto committed = responder_->commit(fromWire(e.commit(), increment()));
  if (auto* correction = std::get_if<CorrectionAnswer>(&committed))
    return iterateEquilibrium(std::move(*correction));
  return sendCommitted(std::get<CommittedAnswer>(committed));
}

wire::Envelope ParticipantClient::sendCommitted(const CommittedAnswer& answer) {
  wire::Envelope committed;
  toWire(answer, *committed.mutable_committed());
  channel_.send(committed, increment());  // the increment stands (its history row is written)
  if (const std::exception_ptr failure = responder_->takeNextFailure())
    std::rethrow_exception(failure);  // exchange() sends the Abort, naming the next increment
  if (answer.next) return expect(wire::Envelope::kInterfaceIncrement, "InterfaceIncrement");
  return expect(wire::Envelope::kBeginIncrement, "BeginIncrement");  // or Finish
}

// Correction -> (CorrectionIncrement -> Correction)* -> Settle -> Committed, or, when the last
// CorrectionIncrement carries the next increment's load, its Correction carries the Committed
// and the next Condensed, and the increment is settled unless a Settle (revert) follows.
wire::Envelope ParticipantClient::iterateEquilibrium(CorrectionAnswer answer) {
  bool decision_due = false;  // the last CorrectionIncrement carried `next`
  for (;;) {
    wire::Envelope correction;
    toWire(answer, *correction.mutable_correction());
    channel_.send(correction, increment());
    wire::Envelope e = channel_.receive(timeout_s_);
    if (decision_due) {
      check(e, {wire::Envelope::kInterfaceIncrement, wire::Envelope::kSettle},
            "InterfaceIncrement or Settle");
      if (e.has_interface_increment()) return e;
    } else {
      check(e, {wire::Envelope::kCorrectionIncrement, wire::Envelope::kSettle},
            "CorrectionIncrement or Settle");
    }
    if (e.has_settle()) return sendCommitted(responder_->settle(fromWire(e.settle(), increment())));
    const CorrectionIncrement order = fromWire(e.correction_increment(), increment());
    decision_due = order.last && order.next;
    answer = responder_->correct(order);
  }
}

void ParticipantClient::close() {}

}  // namespace flexdie
