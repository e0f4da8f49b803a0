#include "base/ParticipantResponder.hpp"

#include <algorithm>
#include <utility>

#include "base/Error.hpp"
#include "base/StateArchive.hpp"

namespace flexdie {
namespace {
double secondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

std::string whatOf(const std::exception_ptr& failure) {
  try {
    std::rethrow_exception(failure);
  } catch (const std::exception& e) {
    return e.what();
  }
}
}  // namespace

ParticipantResponder::ParticipantResponder(std::string role, CoupledParticipant& participant,
                                           std::string output_folder,
                                           std::function<double()> seconds_waiting)
    : role_(std::move(role)),
      participant_(participant),
      output_folder_(std::move(output_folder)),
      seconds_waiting_(std::move(seconds_waiting)) {}

CondensedSystem ParticipantResponder::condense(const IncrementLoad& load) {
  increment_ = load.increment;
  ahead_ = false;
  return timedCondense(load);
}

CondensedSystem ParticipantResponder::timedCondense(const IncrementLoad& load) {
  const auto start = std::chrono::steady_clock::now();
  CondensedSystem system = participant_.condense(load);
  // Summed: a condensation done again after a reverted iteration counts with the first one.
  next_times_.condense += secondsSince(start);
  if (system.assembly_seconds >= 0)
    next_times_.assembly = std::max(0.0, next_times_.assembly) + system.assembly_seconds;
  return system;
}

Recovery ParticipantResponder::recover(const InterfaceIncrement& answer) {
  if (ahead_) ++increment_;
  ahead_ = false;
  times_ = next_times_;
  next_times_ = Times{};
  const auto start = std::chrono::steady_clock::now();
  Recovery recovery = participant_.recover(answer.dx);
  times_.recover = secondsSince(start);
  return recovery;
}

std::variant<CommittedAnswer, CorrectionAnswer> ParticipantResponder::commit(
    const CommitOrder& order) {
  const auto start = std::chrono::steady_clock::now();
  checkpoint_file_ = order.equilibrium_iteration ? std::string() : order.checkpoint_file;
  Summary summary = participant_.commit(order.r_min);
  if (order.contact_forces.size() > 0) {
    // The summary of the committed state with its contact forces (residual_norm).
    participant_.setContactForces(order.contact_forces);
    if (Summary current = participant_.currentSummary(); !current.empty())
      summary = std::move(current);
  }
  if (order.equilibrium_iteration) {
    times_.commit = secondsSince(start);
    summary_ = std::move(summary);
    next_ahead_.reset();
    last_ = false;
    diverged_.clear();
    iteration_start_ = std::chrono::steady_clock::now();
    waited_at_start_ = seconds_waiting_();
    return correction();
  }
  for (const auto& tag : order.output_tags) writeOutput(tag);
  times_.commit = secondsSince(start);
  return committed(std::move(summary), order.next);
}

CorrectionAnswer ParticipantResponder::correct(const CorrectionIncrement& correction_increment) {
  last_ = correction_increment.last;
  next_ahead_ = correction_increment.next;
  checkpoint_file_ = correction_increment.next ? correction_increment.checkpoint_file : "";
  try {
    participant_.applyCorrection(correction_increment.dx);
  } catch (const NumericalBreakdown& breakdown) {
    // The committed trial's state is intact: the iteration diverged, not the run.
    participant_.revertCorrection();
    diverged_ = breakdown.what();
    return correction();
  }
  if (correction_increment.contact_forces.size() > 0)
    participant_.setContactForces(correction_increment.contact_forces);
  return correction();
}

// When the last CorrectionIncrement carries the next increment's load, the answer carries the
// Committed and the next Condensed, condensed at the corrected state, which the coupler may
// still undo: where that condensation fails, the iteration counts as diverged, and the Settle
// that undoes it brings the next increment's load again, to be condensed from the committed
// trial's state.
CorrectionAnswer ParticipantResponder::correction() {
  CorrectionAnswer answer;
  answer.diverged = diverged_;
  if (last_)
    answer.system.residual_norm = participant_.residualNorm();
  else
    answer.system = participant_.condenseCorrection();
  if (!(last_ && next_ahead_)) return answer;
  answer.committed.emplace();
  if (const std::exception_ptr failure = fill(settled(), next_ahead_, *answer.committed)) {
    answer.committed.reset();
    if (answer.diverged.empty())
      answer.diverged = "condensing increment " + std::to_string(increment_ + 1) +
                        " at the corrected state failed: " + whatOf(failure);
    return answer;
  }
  ahead_ = true;  // settled unless the coupler undoes the iteration
  return answer;
}

CommittedAnswer ParticipantResponder::settle(const SettleOrder& order) {
  next_ahead_.reset();
  ahead_ = false;
  checkpoint_file_ = order.checkpoint_file;
  if (order.revert) participant_.revertCorrection();
  if (order.contact_forces.size() > 0) participant_.setContactForces(order.contact_forces);
  const auto output_start = std::chrono::steady_clock::now();
  for (const auto& tag : order.output_tags) writeOutput(tag);
  times_.commit += secondsSince(output_start);
  return committed(settled(), order.next);
}

// The participant's own work in the iteration: its waiting is in time.transport_s, and a
// condensation of the next increment is in that increment's times.
Summary ParticipantResponder::settled() {
  for (auto& [name, value] : participant_.currentSummary()) summary_[name] = value;
  times_.equilibrium = secondsSince(iteration_start_) - (seconds_waiting_() - waited_at_start_) -
                       next_times_.condense;
  return summary_;
}

std::exception_ptr ParticipantResponder::fill(Summary summary,
                                              const std::optional<IncrementLoad>& next,
                                              CommittedAnswer& out) {
  if (times_.assembly >= 0) {
    summary["time.assembly_s"] = times_.assembly;
    summary["time.condensation_s"] = std::max(0.0, times_.condense - times_.assembly);
  } else {
    summary["time.condense_s"] = times_.condense;
  }
  summary["time.recover_s"] = times_.recover;
  summary["time.commit_s"] = times_.commit;
  if (times_.equilibrium >= 0) summary["time.equilibrium_s"] = times_.equilibrium;
  summary["time.transport_s"] = seconds_waiting_();
  out.summary = std::move(summary);
  out.next.reset();
  out.checkpoint.reset();
  if (!checkpoint_file_.empty()) {
    if (!participant_.savesState())
      throw UserError(role_ + ": this participant cannot write checkpoints");
    StateWriter state(role_);
    participant_.saveState(state);
    out.checkpoint = writeStateFile(std::exchange(checkpoint_file_, {}), state.bytes());
  }
  if (!next) return nullptr;
  IncrementLoad load = *next;
  load.increment = increment_ + 1;
  try {
    out.next = timedCondense(load);
  } catch (const std::exception&) {
    out.next.reset();
    return std::current_exception();
  }
  return nullptr;
}

CommittedAnswer ParticipantResponder::committed(Summary summary,
                                                const std::optional<IncrementLoad>& next) {
  CommittedAnswer out;
  next_failure_ = fill(std::move(summary), next, out);
  ahead_ = next && !next_failure_;
  return out;
}

std::exception_ptr ParticipantResponder::takeNextFailure() {
  std::exception_ptr failure = std::exchange(next_failure_, nullptr);
  if (failure) ++increment_;  // the increment that could not be condensed
  return failure;
}

void ParticipantResponder::writeOutput(const std::string& tag) {
  participant_.writeOutput({tag, output_folder_});
}

void ParticipantResponder::restore(const std::string& state_file) {
  if (!participant_.savesState())
    throw UserError(role_ + ": this participant has no checkpoints and cannot restart from " +
                    state_file);
  StateReader state(readStateFile(state_file), role_, state_file);
  participant_.restoreState(state);
  state.finish();
}

std::string ParticipantResponder::stopReason(const std::exception& failure) const {
  return role_ + " at increment " + std::to_string(increment_) + ": " + failure.what();
}

}  // namespace flexdie
