#include "protocol/MessageConversion.hpp"

#include "protocol/WireConversion.hpp"

namespace flexdie {
namespace {

template <class Repeated>
std::vector<std::string> strings(const Repeated& in) {
  return {in.begin(), in.end()};
}

template <class Repeated>
void assignStrings(const std::vector<std::string>& values, Repeated& out) {
  out.Clear();
  for (const auto& value : values) out.Add()->assign(value);
}

std::optional<IncrementLoad> nextOf(bool has_next, const wire::BeginIncrement& next,
                                    long increment) {
  if (!has_next) return std::nullopt;
  return fromWire(next, increment + 1);
}

}  // namespace

void toWire(const IncrementLoad& load, wire::BeginIncrement& out) {
  out.set_stroke_increment(load.stroke_increment);
  out.set_pressure_increment(load.pressure_increment);
  out.set_control_increment(load.control_increment);
  out.set_residual_step_fraction(load.residual_step_fraction);
}

IncrementLoad fromWire(const wire::BeginIncrement& in, long increment) {
  return {increment, in.stroke_increment(), in.pressure_increment(), in.control_increment(),
          in.residual_step_fraction()};
}

void toWire(const CondensedSystem& system, wire::Condensed& out) {
  out.Clear();
  toWire(system.S, *out.mutable_s(), *out.mutable_s_sparse());
  assign(system.g, *out.mutable_g());
  toWire(system.geometry, *out.mutable_geometry());
  out.set_symmetric(system.symmetric);
}

CondensedSystem fromWire(const wire::Condensed& in) {
  CondensedSystem system;
  system.S = fromWire(in.s(), in.s_sparse());
  system.g = toVector(in.g());
  system.geometry = fromWire(in.geometry());
  system.symmetric = in.symmetric();
  return system;
}

void toWire(const Recovery& recovery, wire::Limits& out) {
  out.Clear();
  for (const auto& limit : recovery.limits) {
    auto& l = *out.add_limits();
    l.set_value(limit.value);
    l.set_kind(limit.kind);
    l.set_where(limit.where);
    l.set_r(limit.location.x());
    l.set_z(limit.location.y());
  }
  for (const auto& [name, value] : recovery.quantity_increments)
    (*out.mutable_quantity_increments())[name] = value;
}

Recovery fromWire(const wire::Limits& in) {
  Recovery recovery;
  for (const auto& l : in.limits())
    recovery.limits.push_back({l.value(), l.kind(), l.where(), Eigen::Vector2d(l.r(), l.z())});
  for (const auto& [name, value] : in.quantity_increments())
    recovery.quantity_increments.emplace(name, value);
  return recovery;
}

void toWire(const InterfaceIncrement& answer, wire::InterfaceIncrement& out) {
  assign(answer.dx, *out.mutable_dx());
  assign(answer.point_forces, *out.mutable_point_forces());
}

InterfaceIncrement fromWire(const wire::InterfaceIncrement& in) {
  return {toVector(in.dx()), toVector(in.point_forces())};
}

void toWire(const CommitOrder& order, wire::Commit& out) {
  out.set_r_min(order.r_min);
  out.set_controlling_limit(order.controlling_limit);
  assignStrings(order.output_tags, *out.mutable_output_tags());
  assign(order.contact_forces, *out.mutable_contact_forces());
  out.set_equilibrium_iteration(order.equilibrium_iteration);
  out.clear_next();
  if (order.next) toWire(*order.next, *out.mutable_next());
  out.set_checkpoint_file(order.checkpoint_file);
}

CommitOrder fromWire(const wire::Commit& in, long increment) {
  return {in.r_min(),
          in.controlling_limit(),
          strings(in.output_tags()),
          toVector(in.contact_forces()),
          in.equilibrium_iteration(),
          nextOf(in.has_next(), in.next(), increment),
          in.checkpoint_file()};
}

void toWire(const CorrectionIncrement& correction, wire::CorrectionIncrement& out) {
  assign(correction.dx, *out.mutable_dx());
  assign(correction.contact_forces, *out.mutable_contact_forces());
  out.set_last(correction.last);
  out.clear_next();
  if (correction.next) toWire(*correction.next, *out.mutable_next());
  out.set_checkpoint_file(correction.checkpoint_file);
}

CorrectionIncrement fromWire(const wire::CorrectionIncrement& in, long increment) {
  return {toVector(in.dx()), toVector(in.contact_forces()), in.last(),
          nextOf(in.has_next(), in.next(), increment), in.checkpoint_file()};
}

void toWire(const SettleOrder& order, wire::Settle& out) {
  out.set_revert(order.revert);
  assign(order.contact_forces, *out.mutable_contact_forces());
  assignStrings(order.output_tags, *out.mutable_output_tags());
  out.clear_next();
  if (order.next) toWire(*order.next, *out.mutable_next());
  out.set_checkpoint_file(order.checkpoint_file);
}

SettleOrder fromWire(const wire::Settle& in, long increment) {
  return {in.revert(), toVector(in.contact_forces()), strings(in.output_tags()),
          nextOf(in.has_next(), in.next(), increment), in.checkpoint_file()};
}

void toWire(const CommittedAnswer& answer, wire::Committed& out) {
  out.Clear();
  for (const auto& [name, value] : answer.summary) (*out.mutable_summary())[name] = value;
  if (answer.next) toWire(*answer.next, *out.mutable_next());
  if (answer.checkpoint) {
    out.set_checkpoint_bytes(static_cast<std::uint64_t>(answer.checkpoint->bytes));
    out.set_checkpoint_digest(answer.checkpoint->digest);
  }
}

CommittedAnswer fromWire(const wire::Committed& in) {
  CommittedAnswer answer;
  for (const auto& [name, value] : in.summary()) answer.summary[name] = value;
  if (in.has_next()) answer.next = fromWire(in.next());
  if (!in.checkpoint_digest().empty())
    answer.checkpoint =
        StateFileInfo{static_cast<std::int64_t>(in.checkpoint_bytes()), in.checkpoint_digest()};
  return answer;
}

void toWire(const CorrectionAnswer& answer, wire::Correction& out) {
  out.Clear();
  out.set_diverged(answer.diverged);
  out.set_residual_norm(answer.system.residual_norm);
  if (!answer.residualOnly()) {
    assign(answer.system.g, *out.mutable_g());
    toWire(answer.system.geometry, *out.mutable_geometry());
  }
  if (answer.system.S) {
    toWire(*answer.system.S, *out.mutable_s(), *out.mutable_s_sparse());
    out.set_symmetric(answer.system.symmetric);
  }
  if (answer.committed) toWire(*answer.committed, *out.mutable_committed());
}

// A Correction without g and geometry is residual only; S is sent when either matrix has rows.
CorrectionAnswer fromWire(const wire::Correction& in) {
  CorrectionAnswer answer;
  answer.diverged = in.diverged();
  answer.system.residual_norm = in.residual_norm();
  if (in.g_size() > 0 || in.geometry().points_size() > 0) {
    answer.system.g = toVector(in.g());
    answer.system.geometry = fromWire(in.geometry());
  }
  if (in.s().rows() > 0 || in.s_sparse().rows() > 0) {
    answer.system.S = fromWire(in.s(), in.s_sparse());
    answer.system.symmetric = in.symmetric();
  }
  if (in.has_committed()) answer.committed = fromWire(in.committed());
  return answer;
}

}  // namespace flexdie
