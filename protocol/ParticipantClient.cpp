#include "protocol/ParticipantClient.hpp"

#include <algorithm>
#include <chrono>

#include "base/Error.hpp"
#include "protocol/Version.hpp"
#include "protocol/WireConversion.hpp"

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

ParticipantClient::ParticipantClient(Channel& channel, std::string run_id, double timeout_s)
    : channel_(channel), run_id_(std::move(run_id)), timeout_s_(timeout_s) {}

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
    if (!e.abort().output_tag().empty() && participant_) {
      try {  // the last committed state, for the diagnosis of the stop
        participant_->writeOutput({e.abort().output_tag(), output_folder_});
      } catch (const std::exception& failure) {
        throw UserError(aborted + " (and writing the output of the last committed state failed: " +
                        failure.what() + ")");
      }
    }
    throw UserError(aborted);
  }
  const bool expected = std::find(bodies.begin(), bodies.end(), e.body_case()) != bodies.end();
  if (!expected && !(*bodies.begin() == wire::Envelope::kBeginIncrement && e.has_finish()))
    throw UserError("protocol error at increment " + std::to_string(increment_) + ": expected " +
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
  channel_.send(hello, 0);
  const wire::Envelope welcome = expect(wire::Envelope::kWelcome, "Welcome");
  if (welcome.welcome().run_id() != run_id_)
    throw UserError("the coupler runs '" + welcome.welcome().run_id() + "', this participant was " +
                    "started for run '" + run_id_ + "'");
  channel_.setPeerShape({static_cast<unsigned>(geometry.G.cols()),
                         static_cast<unsigned>(geometry.points.cols()), true});
  output_folder_ = welcome.welcome().output_folder();
  return output_folder_;
}

long ParticipantClient::exchange(CoupledParticipant& participant) {
  participant_ = &participant;
  try {
    wire::Envelope e = expect(wire::Envelope::kBeginIncrement, "BeginIncrement");
    for (;;) {
      if (e.has_finish()) return increment_;
      if (e.has_begin_increment()) {
        increment_ = static_cast<long>(e.increment());
        wire::Envelope condensed;
        condense(increment_, e.begin_increment(), *condensed.mutable_condensed());
        channel_.send(condensed, increment_);
        e = expect(wire::Envelope::kInterfaceIncrement, "InterfaceIncrement");
      } else {  // the InterfaceIncrement of the increment condensed with the last Committed
        if (e.increment() != static_cast<unsigned long>(increment_ + 1))
          throw UserError("protocol error: InterfaceIncrement for increment " +
                          std::to_string(e.increment()) + " after the Condensed of increment " +
                          std::to_string(increment_ + 1));
        ++increment_;
      }
      times_ = next_times_;
      next_times_ = Times{};
      e = serveIncrement(e);
    }
  } catch (const PeerLost&) {
    throw;
  } catch (const std::exception& e) {
    wire::Envelope abort;
    abort.mutable_abort()->set_reason(channel_.self() + " at increment " +
                                      std::to_string(increment_) + ": " + e.what());
    try {
      channel_.send(abort, increment_);
    } catch (...) {
    }
    throw;
  }
}

void ParticipantClient::condense(long k, const wire::BeginIncrement& b, wire::Condensed& c) {
  const auto start = std::chrono::steady_clock::now();
  const CondensedSystem system = participant_->condense(
      {k, b.stroke_increment(), b.pressure_increment(), b.control_increment(),
       b.residual_step_fraction()});
  // Summed: a condensation done again after a reverted iteration counts with the first one.
  next_times_.condense += secondsSince(start);
  if (system.assembly_seconds >= 0)
    next_times_.assembly = std::max(0.0, next_times_.assembly) + system.assembly_seconds;
  c.Clear();
  toWire(system.S, *c.mutable_s(), *c.mutable_s_sparse());
  assign(system.g, *c.mutable_g());
  toWire(system.geometry, *c.mutable_geometry());
  c.set_symmetric(system.symmetric);
}

wire::Envelope ParticipantClient::serveIncrement(const wire::Envelope& answer) {
  auto start = std::chrono::steady_clock::now();
  const Recovery recovery = participant_->recover(toVector(answer.interface_increment().dx()));
  times_.recover = secondsSince(start);
  wire::Envelope limits;
  for (const auto& limit : recovery.limits) {
    auto& l = *limits.mutable_limits()->add_limits();
    l.set_value(limit.value);
    l.set_kind(limit.kind);
    l.set_where(limit.where);
    l.set_r(limit.location.x());
    l.set_z(limit.location.y());
  }
  for (const auto& [name, value] : recovery.quantity_increments)
    (*limits.mutable_limits()->mutable_quantity_increments())[name] = value;
  channel_.send(limits, increment_);

  const wire::Envelope e = expect(wire::Envelope::kCommit, "Commit");
  const auto& commit = e.commit();
  start = std::chrono::steady_clock::now();
  Summary summary = participant_->commit(commit.r_min());
  if (commit.contact_forces_size() > 0) {
    // The summary of the committed state with its contact forces (residual_norm).
    participant_->setContactForces(toVector(commit.contact_forces()));
    if (Summary current = participant_->currentSummary(); !current.empty())
      summary = std::move(current);
  }
  if (commit.equilibrium_iteration()) {
    times_.commit = secondsSince(start);
    return iterateEquilibrium(std::move(summary));
  }
  for (const auto& tag : commit.output_tags()) participant_->writeOutput({tag, output_folder_});
  times_.commit = secondsSince(start);
  return sendCommitted(std::move(summary), commit.has_next() ? &commit.next() : nullptr);
}

std::exception_ptr ParticipantClient::fillCommitted(Summary summary,
                                                    const wire::BeginIncrement* next,
                                                    wire::Committed& out) {
  if (times_.assembly >= 0) {
    summary["time.assembly_s"] = times_.assembly;
    summary["time.condensation_s"] = std::max(0.0, times_.condense - times_.assembly);
  } else {
    summary["time.condense_s"] = times_.condense;
  }
  summary["time.recover_s"] = times_.recover;
  summary["time.commit_s"] = times_.commit;
  if (times_.equilibrium >= 0) summary["time.equilibrium_s"] = times_.equilibrium;
  summary["time.transport_s"] = channel_.secondsWaiting();
  out.Clear();
  for (const auto& [name, value] : summary) (*out.mutable_summary())[name] = value;
  if (!next) return nullptr;
  try {
    condense(increment_ + 1, *next, *out.mutable_next());
  } catch (const std::exception&) {
    out.clear_next();
    return std::current_exception();
  }
  return nullptr;
}

wire::Envelope ParticipantClient::sendCommitted(Summary summary, const wire::BeginIncrement* next) {
  wire::Envelope committed;
  const std::exception_ptr failure =
      fillCommitted(std::move(summary), next, *committed.mutable_committed());
  channel_.send(committed, increment_);  // increment_ stands (its history row is written)
  if (failure) {  // the next increment could not be condensed: exchange() sends the Abort
    ++increment_;
    std::rethrow_exception(failure);
  }
  if (next) return expect(wire::Envelope::kInterfaceIncrement, "InterfaceIncrement");
  return expect(wire::Envelope::kBeginIncrement, "BeginIncrement");  // or Finish
}

// Correction -> (CorrectionIncrement -> Correction)* -> Settle -> Committed, or, when the last
// CorrectionIncrement carries the next increment's load, its Correction carries the Committed
// and the next Condensed, and the increment is settled unless a Settle (revert) follows.
wire::Envelope ParticipantClient::iterateEquilibrium(Summary summary) {
  CoupledParticipant& participant = *participant_;
  const auto iteration_start = std::chrono::steady_clock::now();
  const double waited = channel_.secondsWaiting();
  // The participant's own work in it (its waiting is in time.transport_s; a condensation of
  // the next increment is in that increment's times).
  auto settled = [&] {
    for (auto& [name, value] : participant.currentSummary()) summary[name] = value;
    times_.equilibrium =
        secondsSince(iteration_start) - (channel_.secondsWaiting() - waited) - next_times_.condense;
    return summary;
  };
  std::string diverged;
  bool last = false;  // the coupler asks for the residual only
  for (;;) {
    wire::Envelope correction;
    auto& c = *correction.mutable_correction();
    c.set_diverged(diverged);
    if (last) {
      c.set_residual_norm(participant.residualNorm());
    } else {
      const CorrectionSystem system = participant.condenseCorrection();
      assign(system.g, *c.mutable_g());
      toWire(system.geometry, *c.mutable_geometry());
      c.set_residual_norm(system.residual_norm);
      if (system.S) {
        toWire(*system.S, *c.mutable_s(), *c.mutable_s_sparse());
        c.set_symmetric(system.symmetric);
      }
    }
    wire::Envelope e;
    if (last && next_ahead_) {  // settled unless the coupler undoes the iteration
      // Condensed ahead at the corrected state, which the coupler may still undo: where that
      // fails, the iteration counts as diverged, and the Settle that undoes it brings the next
      // increment's load again, to be condensed from the committed trial's state.
      if (const std::exception_ptr failure =
              fillCommitted(settled(), &*next_ahead_, *c.mutable_committed())) {
        c.clear_committed();
        if (c.diverged().empty())
          c.set_diverged("condensing increment " + std::to_string(increment_ + 1) +
                         " at the corrected state failed: " + whatOf(failure));
      }
      channel_.send(correction, increment_);
      e = channel_.receive(timeout_s_);
      check(e, {wire::Envelope::kInterfaceIncrement, wire::Envelope::kSettle},
            "InterfaceIncrement or Settle");
      if (e.has_interface_increment()) return e;
    } else {
      channel_.send(correction, increment_);
      e = channel_.receive(timeout_s_);
      check(e, {wire::Envelope::kCorrectionIncrement, wire::Envelope::kSettle},
            "CorrectionIncrement or Settle");
    }
    if (e.has_correction_increment()) {
      const auto& increment = e.correction_increment();
      last = increment.last();
      next_ahead_.reset();
      if (increment.has_next()) next_ahead_ = increment.next();
      try {
        participant.applyCorrection(toVector(increment.dx()));
      } catch (const NumericalBreakdown& breakdown) {
        // The committed trial's state is intact: the iteration diverged, not the run.
        participant.revertCorrection();
        diverged = breakdown.what();
        continue;
      }
      if (increment.contact_forces_size() > 0)
        participant.setContactForces(toVector(increment.contact_forces()));
      continue;
    }
    next_ahead_.reset();
    const auto& settle = e.settle();
    if (settle.revert()) participant.revertCorrection();
    if (settle.contact_forces_size() > 0)
      participant.setContactForces(toVector(settle.contact_forces()));
    const auto output_start = std::chrono::steady_clock::now();
    for (const auto& tag : settle.output_tags()) participant.writeOutput({tag, output_folder_});
    times_.commit += secondsSince(output_start);
    return sendCommitted(settled(), settle.has_next() ? &settle.next() : nullptr);
  }
}

void ParticipantClient::close() {}

}  // namespace flexdie
