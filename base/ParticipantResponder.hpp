// The participant's side of the coupling scheme, without the wire: maps each coupler message
// (base/CouplingMessages.hpp) to its answer by calling the CoupledParticipant, in the order and
// with the timing keys of docs/protocol.md ("Sequence", "Committed"). The one place of this
// logic: ParticipantClient (protocol/) only converts wire messages to and from these structs,
// and LocalParticipant (coupler/) calls it directly, so the two cannot differ.
//
// A failure inside the solver propagates as thrown; the caller stops with stopReason(). The
// failure to condense a `next` increment is not thrown: the answer goes without its Condensed
// and takeNextFailure() returns it (the caller sends the answer first, then stops).
#pragma once

#include <chrono>
#include <exception>
#include <functional>
#include <optional>
#include <string>
#include <variant>

#include "base/CouplingMessages.hpp"

namespace flexdie {

class ParticipantResponder {
 public:
  // `seconds_waiting`: the participant's cumulative time spent waiting for the coupler so far
  // (time.transport_s; its share inside an equilibrium iteration is not the participant's work).
  ParticipantResponder(std::string role, CoupledParticipant& participant, std::string output_folder,
                       std::function<double()> seconds_waiting);

  // BeginIncrement: the Condensed of load.increment.
  CondensedSystem condense(const IncrementLoad& load);
  // InterfaceIncrement: the Limits (of the increment after the one condensed ahead, if any).
  Recovery recover(const InterfaceIncrement& answer);
  // Commit: a CommittedAnswer, or with equilibrium_iteration the first CorrectionAnswer.
  std::variant<CommittedAnswer, CorrectionAnswer> commit(const CommitOrder& order);
  CorrectionAnswer correct(const CorrectionIncrement& correction);
  CommittedAnswer settle(const SettleOrder& order);
  // The output of the current (last committed) state under `tag` (an Abort with output_tag).
  void writeOutput(const std::string& tag);
  // Welcome with a state file (a restart): the participant's state restored from it; UserError
  // naming the file when it is not this role's, truncated, or the participant has no checkpoints.
  void restore(const std::string& state_file);

  // The failure of the `next` condensation of the last CommittedAnswer (null: none); from then
  // on increment() is that next increment.
  std::exception_ptr takeNextFailure();
  // The increment being served: the last one condensed, or the one after it once its
  // InterfaceIncrement came (condensedAhead()).
  long increment() const { return increment_; }
  // The last answer carried the next increment's Condensed: the next InterfaceIncrement belongs
  // to increment() + 1.
  bool condensedAhead() const { return ahead_; }
  // "ROLE at increment K: what": the reason of a participant that stops on `failure`.
  std::string stopReason(const std::exception& failure) const;

 private:
  // The times of one increment [s].
  struct Times {
    double assembly = -1, condense = 0, recover = 0, commit = 0, equilibrium = -1;
  };
  // condense() of `load` timed into next_times_ (the increment condensed ahead).
  CondensedSystem timedCondense(const IncrementLoad& load);
  // The Correction of the current state (residual only after a `last` correction); with a
  // pending `next` also the Committed of the increment as it stands.
  CorrectionAnswer correction();
  // The increment's summary with the participant's current one merged in, and the iteration's
  // own time.
  Summary settled();
  // `summary` with this increment's time.* keys and, with `next`, increment_ + 1's Condensed;
  // where that fails, no next and the failure returned.
  std::exception_ptr fill(Summary summary, const std::optional<IncrementLoad>& next,
                          CommittedAnswer& out);
  CommittedAnswer committed(Summary summary, const std::optional<IncrementLoad>& next);

  std::string role_;
  CoupledParticipant& participant_;
  std::string output_folder_;
  std::function<double()> seconds_waiting_;
  long increment_ = 0;
  bool ahead_ = false;
  Times times_;       // of increment_
  Times next_times_;  // of the increment condensed ahead
  std::exception_ptr next_failure_;
  std::string checkpoint_file_;  // the order's, written by the next fill()
  // The equilibrium iteration of increment_.
  Summary summary_;                          // of the Commit, updated as it settles
  std::optional<IncrementLoad> next_ahead_;  // the last CorrectionIncrement's `next`
  bool last_ = false;                        // the coupler asks for the residual only
  std::string diverged_;
  std::chrono::steady_clock::time_point iteration_start_;
  double waited_at_start_ = 0;
};

}  // namespace flexdie
