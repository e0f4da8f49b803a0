// The participant's side of the protocol, in three calls (docs/protocol.md, "Sequence"):
//   connect()   Hello (version, role, run id, interface declaration) -> Welcome
//   exchange()  serve increments: BeginIncrement -> Condensed, InterfaceIncrement -> Limits,
//               Commit -> Committed (+ outputs), until Finish; with an equilibrium iteration
//               Commit -> Correction, (CorrectionIncrement -> Correction)*, Settle -> Committed
//   close()     nothing more is sent; the channel may be destroyed.
// A failure inside the solver (NumericalBreakdown, UserError) is sent to the coupler as Abort
// with its text before it propagates, so the whole run stops with the diagnostic. An Abort from
// the coupler with an output tag (a numerical stop) first writes the last committed state.
#pragma once

#include <initializer_list>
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
  std::vector<std::string> iterateEquilibrium(CoupledParticipant& participant);

  Channel& channel_;
  std::string run_id_;
  double timeout_s_;
  std::string output_folder_;
  long increment_ = 0;
  CoupledParticipant* participant_ = nullptr;  // during exchange()
};

}  // namespace flexdie
