// The participant's side of the protocol, in three calls (docs/protocol.md, "Sequence"):
//   connect()   Hello (version, role, run id, interface declaration) -> Welcome
//   exchange()  serve increments: BeginIncrement -> Condensed, InterfaceIncrement -> Limits,
//               Commit -> Committed (+ outputs), until Finish; with an equilibrium iteration
//               Commit -> Correction, (CorrectionIncrement -> Correction)*, Settle -> Committed.
//               The message that ends an increment may carry the next one's load (`next`): the
//               answer then carries the next increment's Condensed, and no BeginIncrement comes;
//               the last CorrectionIncrement with `next` settles the increment unless a Settle
//               follows.
//   close()     nothing more is sent; the channel may be destroyed.
// What the participant does for each message is ParticipantResponder's (base/); this class
// converts the wire messages to and from its structs, checks their order and moves them.
// A failure inside the solver (NumericalBreakdown, UserError) is sent to the coupler as Abort
// with its text before it propagates, so the whole run stops with the diagnostic. An Abort from
// the coupler with an output tag (a numerical stop) first writes the last committed state.
#pragma once

#include <initializer_list>
#include <memory>
#include <string>

#include "base/CoupledParticipant.hpp"
#include "base/ParticipantResponder.hpp"
#include "protocol/Channel.hpp"

namespace flexdie {

class ParticipantClient {
 public:
  // timeout_s bounds the wait for each coupler message (0: as long as the connection stands);
  // handshake_timeout_s, when > 0, bounds the wait for the Welcome: a coupler that is gone
  // before the connection was made cannot be seen to drop it.
  ParticipantClient(Channel& channel, std::string run_id, double timeout_s,
                    double handshake_timeout_s = 0);

  // Returns the run's output folder, as the coupler announced it.
  std::string connect(const CoupledParticipant& participant);
  // Returns the number of increments committed; throws on Abort or a lost coupler.
  long exchange(CoupledParticipant& participant);
  void close();

  long increment() const { return responder_ ? responder_->increment() : 0; }

 private:
  wire::Envelope expect(wire::Envelope::BodyCase body, const char* what);
  // Throws on an Abort (writing the last committed state when it asks) or an unexpected body.
  void check(const wire::Envelope& e, std::initializer_list<wire::Envelope::BodyCase> bodies,
             const char* what) const;
  // InterfaceIncrement -> Limits, Commit -> ... -> Committed of the current increment; returns
  // the next message: BeginIncrement or Finish, or the next increment's InterfaceIncrement when
  // its Condensed went with the Committed.
  wire::Envelope serveIncrement(const wire::Envelope& interface_increment);
  // Sends it; returns the next message as serveIncrement(). A failed condensation of the next
  // increment is rethrown after the Committed has gone (exchange() then sends the Abort).
  wire::Envelope sendCommitted(const CommittedAnswer& answer);
  // Correction -> (CorrectionIncrement -> Correction)* [-> Settle] -> Committed, from the
  // Commit's answer `first`; returns the next message as serveIncrement().
  wire::Envelope iterateEquilibrium(CorrectionAnswer first);

  Channel& channel_;
  std::string run_id_;
  double timeout_s_;
  double handshake_timeout_s_;
  std::string output_folder_;
  std::string restore_file_;  // Welcome.restore_file: a restart from that state
  std::unique_ptr<ParticipantResponder> responder_;  // during exchange()
};

}  // namespace flexdie
