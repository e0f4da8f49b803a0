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
    double assembly_s = -1;
    for (;;) {
      const wire::Envelope begin = expect(wire::Envelope::kBeginIncrement, "BeginIncrement");
      if (begin.has_finish()) return increment_;
      increment_ = static_cast<long>(begin.increment());
      const auto& b = begin.begin_increment();

      auto start = std::chrono::steady_clock::now();
      const CondensedSystem system =
          participant.condense({increment_, b.stroke_increment(), b.pressure_increment(),
                                b.control_increment()});
      const double t_condense = secondsSince(start);
      wire::Envelope condensed;
      auto& c = *condensed.mutable_condensed();
      toWire(system.S, *c.mutable_s());
      assign(system.g, *c.mutable_g());
      toWire(system.geometry, *c.mutable_geometry());
      c.set_symmetric(system.symmetric);
      assembly_s = system.assembly_seconds;
      channel_.send(condensed, increment_);

      const wire::Envelope answer =
          expect(wire::Envelope::kInterfaceIncrement, "InterfaceIncrement");
      start = std::chrono::steady_clock::now();
      const Recovery recovery = participant.recover(toVector(answer.interface_increment().dx()));
      const double t_recover = secondsSince(start);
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

      const wire::Envelope commit = expect(wire::Envelope::kCommit, "Commit");
      start = std::chrono::steady_clock::now();
      Summary summary = participant.commit(commit.commit().r_min());
      if (commit.commit().contact_forces_size() > 0)
        participant.setContactForces(toVector(commit.commit().contact_forces()));
      std::vector<std::string> tags(commit.commit().output_tags().begin(),
                                    commit.commit().output_tags().end());
      double t_iteration = 0;  // wall time of the iteration, waiting for the coupler included
      if (commit.commit().equilibrium_iteration()) {
        const auto iteration_start = std::chrono::steady_clock::now();
        const double waited = channel_.secondsWaiting();
        tags = iterateEquilibrium(participant);
        Summary current = participant.currentSummary();
        for (auto& [name, value] : current) summary[name] = value;
        t_iteration = secondsSince(iteration_start);
        // The participant's own work in it (its waiting is in time.transport_s).
        summary["time.equilibrium_s"] = t_iteration - (channel_.secondsWaiting() - waited);
      }
      for (const auto& tag : tags) participant.writeOutput({tag, output_folder_});
      if (assembly_s >= 0) {
        summary["time.assembly_s"] = assembly_s;
        summary["time.condensation_s"] = std::max(0.0, t_condense - assembly_s);
      } else {
        summary["time.condense_s"] = t_condense;
      }
      summary["time.recover_s"] = t_recover;
      summary["time.commit_s"] = secondsSince(start) - t_iteration;
      summary["time.transport_s"] = channel_.secondsWaiting();
      wire::Envelope committed;
      for (const auto& [name, value] : summary) (*committed.mutable_committed()->mutable_summary())[name] = value;
      channel_.send(committed, increment_);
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

// Correction -> (CorrectionIncrement -> Correction)* -> Settle; returns Settle's output tags.
std::vector<std::string> ParticipantClient::iterateEquilibrium(CoupledParticipant& participant) {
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
        toWire(*system.S, *c.mutable_s());
        c.set_symmetric(system.symmetric);
      }
    }
    channel_.send(correction, increment_);

    const wire::Envelope e = channel_.receive(timeout_s_);
    check(e, {wire::Envelope::kCorrectionIncrement, wire::Envelope::kSettle},
          "CorrectionIncrement or Settle");
    if (e.has_correction_increment()) {
      last = e.correction_increment().last();
      try {
        participant.applyCorrection(toVector(e.correction_increment().dx()));
      } catch (const NumericalBreakdown& breakdown) {
        // The committed trial's state is intact: the iteration diverged, not the run.
        participant.revertCorrection();
        diverged = breakdown.what();
        continue;
      }
      if (e.correction_increment().contact_forces_size() > 0)
        participant.setContactForces(toVector(e.correction_increment().contact_forces()));
      continue;
    }
    const auto& settle = e.settle();
    if (settle.revert()) participant.revertCorrection();
    if (settle.contact_forces_size() > 0)
      participant.setContactForces(toVector(settle.contact_forces()));
    return {settle.output_tags().begin(), settle.output_tags().end()};
  }
}

void ParticipantClient::close() {}

}  // namespace flexdie
