// The participant's side of the protocol, in three calls (docs/protocol.md, "Sequence"):
//   connect()   Hello (version, role, run id, interface declaration) -> Welcome
//   exchange()  serve increments: BeginIncrement -> Condensed, InterfaceIncrement -> Limits,
//               Commit -> Committed (+ outputs), until Finish; with an equilibrium iteration
//               Commit -> Correction, (CorrectionIncrement -> Correction)*, Settle -> Committed.
//               The message that ends an increment may carry the next one's load (`next`): the
//               answer then carries the next increment's Condensed, and no BeginIncrement comes;
//               the last CorrectionIncrement with `next` settles the increment unless a Settle
//               follows (version 3).
//   close()     nothing more is sent; the channel may be destroyed.
// A failure inside the solver (NumericalBreakdown, UserError) is sent to the coupler as Abort
// with its text before it propagates, so the whole run stops with the diagnostic. An Abort from
// the coupler with an output tag (a numerical stop) first writes the last committed state.
#pragma once

#include <exception>
#include <initializer_list>
#include <optional>
#include <string>
#include <vector>

#include "base/CoupledParticipant.hpp"
#include "protocol/Channel.hpp"

namespace flexdie {

class ParticipantClient {
 public:
  ParticipantClient(Channel& channel, std::string run_id, double timeout_s);

  // Returns the run's output folder, as the coupler announced it.
  std::string connect(const CoupledParticipant& participant);
  // Returns the number of increments committed; throws on Abort or a lost coupler.
  long exchange(CoupledParticipant& participant);
  void close();

  long increment() const { return increment_; }

 private:
  wire::Envelope expect(wire::Envelope::BodyCase body, const char* what);
  // Throws on an Abort (writing the last committed state when it asks) or an unexpected body.
  void check(const wire::Envelope& e, std::initializer_list<wire::Envelope::BodyCase> bodies,
             const char* what) const;
  // condense() for increment k with the load of `begin`, into `out`; keeps its timing for the
  // summary of increment k.
  void condense(long k, const wire::BeginIncrement& begin, wire::Condensed& out);
  // InterfaceIncrement -> Limits, Commit -> ... -> Committed of increment_; returns the next
  // message: BeginIncrement or Finish, or the next increment's InterfaceIncrement when its
  // Condensed went with the Committed.
  wire::Envelope serveIncrement(const wire::Envelope& interface_increment);
  // The Committed of increment_: `summary` with this increment's times, and, when `next` is
  // set, the Condensed of increment_ + 1. Where that condensation fails, `out` has no next and
  // the failure is returned.
  std::exception_ptr fillCommitted(Summary summary, const wire::BeginIncrement* next,
                                   wire::Committed& out);
  // Sends it; returns the next message: the next InterfaceIncrement when `next` is set, else
  // BeginIncrement or Finish. A failed condensation of the next increment is rethrown after
  // the Committed has gone (exchange() then sends the Abort).
  wire::Envelope sendCommitted(Summary summary, const wire::BeginIncrement* next);
  // Correction -> (CorrectionIncrement -> Correction)* [-> Settle] -> Committed; returns the
  // next message as serveIncrement().
  wire::Envelope iterateEquilibrium(Summary summary);

  // The times of the increment being served [s].
  struct Times {
    double assembly = -1, condense = 0, recover = 0, commit = 0, equilibrium = -1;
  };

  Channel& channel_;
  std::string run_id_;
  double timeout_s_;
  std::string output_folder_;
  long increment_ = 0;
  CoupledParticipant* participant_ = nullptr;  // during exchange()
  Times times_;                                // of increment_
  Times next_times_;  // of the increment condensed ahead (its Condensed went with a Committed)
  std::optional<wire::BeginIncrement> next_ahead_;  // the last CorrectionIncrement's `next`
};

}  // namespace flexdie
