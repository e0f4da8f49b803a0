#include "coupler/Coupler.hpp"

#include <google/protobuf/util/json_util.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <algorithm>

#include "base/Error.hpp"
#include "base/ResidualForceCorrection.hpp"
#include "coupler/HistoryWriter.hpp"
#include "coupler/InterfaceForceCorrection.hpp"
#include "coupler/InterfaceSystem.hpp"
#include "coupler/LinearTie.hpp"
#include "coupler/NodeToSegmentContact.hpp"
#include "coupler/ParaViewCollection.hpp"
#include "protocol/SceneLoader.hpp"
#include "protocol/Version.hpp"
#include "protocol/WireConversion.hpp"
#include "run_record.pb.h"

namespace flexdie {
namespace {

double since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

std::vector<Target> targetsOf(const SceneParameters& scene) {
  std::vector<Target> targets;
  for (double h : scene.reported_heights) targets.push_back({"h", h, heightTag(h), false});
  if (scene.end.bulge_height) targets.push_back({"h", *scene.end.bulge_height, "", true});
  if (scene.end.stroke) targets.push_back({"stroke", *scene.end.stroke, "", true});
  return targets;
}

}  // namespace

Coupler::Coupler(SceneParameters scene, CouplerOptions options)
    : scene_(std::move(scene)), options_(std::move(options)), start_(std::chrono::steady_clock::now()) {
  if (!scene_.contacts.empty())
    contact_ = std::make_unique<NodeToSegmentContact>(scene_);
  std::filesystem::create_directories(options_.output_folder);
  history_ = std::make_unique<HistoryWriter>(options_.output_folder + "/history.csv");
  paraview_ = std::make_unique<ParaViewCollection>(options_.output_folder, scene_.name);
}

Coupler::~Coupler() = default;

void Coupler::admit(std::unique_ptr<Channel> channel) {
  const wire::Envelope e = channel->receive(scene_.numerics.handshake_timeout_s);
  if (!e.has_hello()) throw UserError("'" + channel->peer() + "' did not start with Hello");
  const auto& hello = e.hello();
  const auto missing = missingRoles();
  std::string refusal;
  if (std::find(missing.begin(), missing.end(), hello.role()) == missing.end())
    refusal = admitted_.count(hello.role())
                  ? "role '" + hello.role() + "' connected twice"
                  : "role '" + hello.role() + "' is not a participant of scene '" + scene_.name + "'";
  else if (hello.run_id() != options_.run_id)
    refusal = "run id '" + hello.run_id() + "' differs from the coupler's '" + options_.run_id + "'";
  if (!refusal.empty()) {
    wire::Envelope abort;
    abort.mutable_abort()->set_reason(refusal);
    channel->send(abort, 0);
    throw UserError("handshake refused: " + refusal);
  }
  channel->setPeerShape({hello.interface_dofs(),
                         static_cast<unsigned>(hello.geometry().points_size() / 2), true});
  wire::Envelope welcome;
  welcome.mutable_welcome()->set_run_id(options_.run_id);
  welcome.mutable_welcome()->set_output_folder(options_.output_folder);
  channel->send(welcome, 0);
  admitted_[hello.role()] = Peer{hello.role(), std::move(channel), {}, {}, hello.software()};
  if (allAdmitted())
    for (const auto& p : scene_.participants) peers_.push_back(std::move(admitted_.at(p.role)));
}

std::vector<std::string> Coupler::missingRoles() const {
  std::vector<std::string> missing;
  if (!peers_.empty()) return missing;
  for (const auto& p : scene_.participants)
    if (!admitted_.count(p.role)) missing.push_back(p.role);
  return missing;
}

void Coupler::handshake(std::vector<std::unique_ptr<Channel>> channels) {
  for (auto& channel : channels) admit(std::move(channel));
  if (!allAdmitted()) throw UserError("participant '" + missingRoles().front() + "' never said Hello");
}

wire::Envelope Coupler::expect(Peer& peer, int body, const char* what) {
  wire::Envelope e = peer.channel->receive(scene_.numerics.reply_timeout_s);
  if (e.has_abort())
    throw UserError("participant '" + peer.role + "' stopped the run: " + e.abort().reason());
  if (e.body_case() != body)
    throw UserError("protocol error: expected " + std::string(what) + " from '" + peer.role +
                    "' at increment " + std::to_string(increment_) + ", got message type " +
                    std::to_string(static_cast<int>(e.body_case())));
  return e;
}

long Coupler::run() {
  RMinimumControl control(targetsOf(scene_));
  bool ends = false;
  while (!ends) {
    if (increment_ >= scene_.end.max_increments)
      throw NumericalBreakdown("the run did not reach its end condition within max_increments = " +
                               std::to_string(scene_.end.max_increments) + " increments");
    if (stop_signal_)
      throw UserError("interrupted by signal " + std::to_string(stop_signal_) + " after increment " +
                      std::to_string(increment_) + " (history.csv and run.json keep the run so far)");
    ++increment_;
    step(control, ends);
  }
  for (auto& peer : peers_) {
    wire::Envelope finish;
    finish.mutable_finish()->set_reason("end condition reached");
    peer.channel->send(finish, increment_);
  }
  return increment_;
}

wire::BeginIncrement Coupler::trialLoad() const {
  wire::BeginIncrement b;
  const double trial = scene_.loading.trial_increment;
  switch (scene_.loading.control) {
    case LoadControl::Stroke: b.set_stroke_increment(trial); break;
    case LoadControl::Pressure: b.set_pressure_increment(trial); break;
    case LoadControl::PoleRise: b.set_control_increment(trial); break;
  }
  b.set_residual_step_fraction(correctionStepEstimate(last_r_min_));
  return b;
}

namespace {
CondensedSystem condensedOf(const wire::Condensed& c) {
  CondensedSystem block;
  block.S = fromWire(c.s(), c.s_sparse());
  block.g = toVector(c.g());
  block.geometry = fromWire(c.geometry());
  block.symmetric = c.symmetric();
  return block;
}
}  // namespace

void Coupler::step(RMinimumControl& control, bool& ends) {
  const auto increment_start = std::chrono::steady_clock::now();
  const std::vector<std::string> roles = peerRoles();
  // This increment's Condensed came with the last Committed (protocol version 3), or is asked
  // for now.
  std::vector<CondensedSystem> blocks = std::move(ahead_);
  ahead_.clear();
  if (blocks.empty()) {
    wire::Envelope begin;
    *begin.mutable_begin_increment() = trialLoad();
    for (auto& peer : peers_) peer.channel->send(begin, increment_);
    for (auto& peer : peers_)
      blocks.push_back(
          condensedOf(expect(peer, wire::Envelope::kCondensed, "Condensed").condensed()));
  }
  const auto solve_start = std::chrono::steady_clock::now();
  if (contact_ && !interface_forces_)
    interface_forces_ = std::make_unique<InterfaceForceCorrection>(peers_.size());
  const std::vector<Eigen::VectorXd> own_g =
      addInterfaceMismatch(blocks, correctionStepEstimate(last_r_min_), true);
  const InterfaceSystem system(roles, std::move(blocks));
  const ContactContribution ties = linearTies(system, scene_.ties);
  if (contact_) contact_->prepare(system);
  // Contact states due at r = 0 are switched at once and the interface system solved again:
  // S_i and g_i hold for the whole increment, so this needs no new message.
  InterfaceSolution solution;
  for (int pass = 0;; ++pass) {
    ContactContribution c = ties;
    if (contact_) {
      const ContactContribution cc = contact_->contribution(system);
      c.K += cc.K;
      c.f += cc.f;
      c.symmetric = c.symmetric && cc.symmetric;
    }
    solution = system.solve(c, "increment " + std::to_string(increment_), scene_.output.coupling_study);
    if (!contact_ || contact_->evaluate(solution.point_displacements) == 0) break;
    if (pass >= 100)
      throw NumericalBreakdown("increment " + std::to_string(increment_) +
                               ": contact states did not settle after 100 re-solves");
  }
  const double solve_s = since(solve_start);
  interface_solve_s_ += solve_s;

  for (std::size_t i = 0; i < peers_.size(); ++i) {
    wire::Envelope answer;
    assign(solution.dx[i], *answer.mutable_interface_increment()->mutable_dx());
    assign(solution.point_forces[i], *answer.mutable_interface_increment()->mutable_point_forces());
    peers_[i].channel->send(answer, increment_);
  }

  std::vector<LimitCandidate> limits;
  std::map<std::string, double> increments;
  for (auto& peer : peers_) {
    const wire::Envelope e = expect(peer, wire::Envelope::kLimits, "Limits");
    for (const auto& l : e.limits().limits())
      limits.push_back({l.value(), l.kind(), peer.role, l.where()});
    for (const auto& [name, value] : e.limits().quantity_increments()) increments.emplace(name, value);
  }
  if (contact_)
    for (const auto& l : contact_->limits()) limits.push_back(l);
  StepDecision decision = control.decide(limits, merged_, increments);
  if (decision.r_min < scene_.numerics.min_step_fraction) {
    throw NumericalBreakdown("increment " + std::to_string(increment_) + ": r_min = " +
                             std::to_string(decision.r_min) + " below min_step_fraction, set by " +
                             decision.controlling + likelyCause() + "; last committed state: " +
                             committedState());
  }
  ends = decision.ends || (scene_.end.increments && increment_ >= *scene_.end.increments);
  if (ends) decision.output_tags.push_back("final");

  // Not on an increment that lands on a reported value or the end (both have output tags): a
  // correction would move h (under stroke control) off the value r_out landed on. Nor while
  // backing off after undone iterations (where they are undone, they mostly are again: the
  // die's crushed corner).
  const bool iterate = scene_.numerics.equilibrium_iterations > 0 && decision.output_tags.empty() &&
                       increment_ >= iterate_from_;
  // The run goes on: the message that ends this increment carries the next one's load, and the
  // participants answer with its Condensed.
  const bool goes_on = !ends && increment_ < scene_.end.max_increments && !stop_signal_;
  last_r_min_ = decision.r_min;
  const wire::BeginIncrement next = trialLoad();
  wire::Envelope commit;
  commit.mutable_commit()->set_r_min(decision.r_min);
  commit.mutable_commit()->set_controlling_limit(decision.controlling);
  commit.mutable_commit()->set_equilibrium_iteration(iterate);
  if (!iterate) {
    for (const auto& tag : decision.output_tags) commit.mutable_commit()->add_output_tags(tag);
    if (goes_on) *commit.mutable_commit()->mutable_next() = next;
  }
  if (contact_) contact_->commit(decision.r_min);
  addGivenForces(system, solution, own_g, decision.r_min);
  takeContactForces(system);
  for (std::size_t i = 0; i < peers_.size(); ++i) {
    assign(contactForcesOf(system, i), *commit.mutable_commit()->mutable_contact_forces());
    peers_[i].channel->send(commit, increment_);
  }
  EquilibriumIteration iteration;
  std::vector<wire::Committed> committed;  // each participant's, in peers_ order
  if (iterate)
    iteration =
        iterateEquilibrium(system, decision.output_tags, goes_on ? &next : nullptr, committed);
  if (committed.empty())
    for (auto& peer : peers_)
      committed.push_back(expect(peer, wire::Envelope::kCommitted, "Committed").committed());

  merged_.clear();
  for (std::size_t i = 0; i < peers_.size(); ++i) {
    Peer& peer = peers_[i];
    peer.summary.clear();
    double busy = 0;  // the participant's own work in this increment [s]
    for (const auto& [name, value] : committed[i].summary()) {
      if (name.rfind("time.", 0) == 0) {
        if (name == "time.transport_s") {
          peer.phases["transport"] = value;  // cumulative
        } else {
          peer.phases[name.substr(5, name.size() - 7)] += value;
          busy += value;
        }
      } else {
        peer.summary[name] = value;
        if (name == "residual_norm") {  // the largest of the participants', and each one's
          merged_["residual_norm." + peer.role] = value;
          merged_["residual_norm"] = std::max(merged_["residual_norm"], value);
        } else {
          merged_.emplace(name, value);
        }
      }
    }
    merged_["seconds." + peer.role] = busy;
  }
  if (iterate) {
    merged_["residual_norm.committed"] = iteration.residual_before;
    merged_["equilibrium.corrections"] = iteration.accepted;
    merged_["equilibrium.reverted"] = iteration.reverted ? 1.0 : 0.0;
    merged_["equilibrium.diverged"] = iteration.diverged.empty() ? 0.0 : 1.0;
    merged_["seconds.equilibrium"] = iteration.seconds;
    equilibrium_s_ += iteration.seconds;
  }
  merged_["seconds.increment"] = since(increment_start);
  merged_["seconds.interface_solve"] = solve_s;
  merged_["interface.unknowns"] = double(system.dofCount());
  if (scene_.output.coupling_study) merged_["interface.condition"] = solution.condition;
  const ChannelTotals totals = channelTotals();
  merged_["bytes.increment"] = totals.bytes_sent + totals.bytes_received - bytes_moved_;
  merged_["seconds.coupler_waiting"] = totals.seconds_waiting - seconds_waited_;
  bytes_moved_ = totals.bytes_sent + totals.bytes_received;
  seconds_waited_ = totals.seconds_waiting;
  if (contact_)
    for (const auto& [name, value] : contact_->summary()) merged_[name] = value;
  for (const auto& [role, value] : interface_mismatch_) merged_["interface_mismatch." + role] = value;
  for (const auto& tag : decision.output_tags) paraview_->add(paraviewTime(), roles, tag);
  ++controlling_counts_[decision.controlling_kind];
  history_->write(increment_, merged_, decision.r_min, decision.controlling);
  progress(decision, ends);
  checkPenetration();
  // The next increment's Condensed; a participant that could not condense it has answered
  // without it and sends Abort now (the expect throws with its reason).
  if (goes_on)
    for (std::size_t i = 0; i < peers_.size(); ++i)
      ahead_.push_back(condensedOf(committed[i].has_next()
                                       ? committed[i].next()
                                       : expect(peers_[i], wire::Envelope::kCondensed,
                                                "the next increment's Condensed (Committed.next)")
                                             .condensed()));
}

std::vector<std::string> Coupler::peerRoles() const {
  std::vector<std::string> roles;
  for (const auto& peer : peers_) roles.push_back(peer.role);
  return roles;
}

Eigen::VectorXd Coupler::contactForcesOf(const InterfaceSystem& system, std::size_t i) const {
  if (!contact_) return {};
  const Eigen::VectorXd f = contact_->pointForces(system.pointCount());
  return f.segment(2 * system.pointOffset(i), 2 * system.blocks()[i].geometry.points.cols());
}

std::vector<Eigen::VectorXd> Coupler::addInterfaceMismatch(std::vector<CondensedSystem>& blocks,
                                                           double r_est, bool record) {
  std::vector<Eigen::VectorXd> own_g;
  if (!interface_forces_) return own_g;
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    own_g.push_back(blocks[i].g);
    const Eigen::SparseMatrix<double>& G = blocks[i].geometry.G;
    blocks[i].g += interface_forces_->mismatch(i, G) / r_est;
    if (record) interface_mismatch_[peers_[i].role] = interface_forces_->relativeMismatch(i, G);
  }
  return own_g;
}

void Coupler::addGivenForces(const InterfaceSystem& system, const InterfaceSolution& solution,
                             const std::vector<Eigen::VectorXd>& own_g, double r) {
  if (!interface_forces_) return;
  for (std::size_t i = 0; i < own_g.size(); ++i) {
    const CondensedSystem& b = system.blocks()[i];
    interface_forces_->addGiven(i, r * (b.S * solution.dx[i] - own_g[i]));
  }
}

void Coupler::takeContactForces(const InterfaceSystem& system) {
  if (!interface_forces_) return;
  for (std::size_t i = 0; i < peers_.size(); ++i)
    interface_forces_->setContactForces(i, contactForcesOf(system, i));
}

namespace {
// The equilibrium iteration stops once the largest residual norm is below this.
constexpr double kEquilibriumTolerance = 1e-5;
}  // namespace

// One Correction from every participant into the blocks (g, geometry, and S when sent); returns
// the largest residual norm, and in `diverged` a participant's reason if it could not apply the
// last correction.
double Coupler::receiveCorrections(std::vector<CondensedSystem>& blocks, std::string& diverged,
                                   std::vector<wire::Committed>* committed) {
  double residual = 0;
  diverged.clear();
  for (std::size_t i = 0; i < peers_.size(); ++i) {
    const wire::Envelope e = expect(peers_[i], wire::Envelope::kCorrection, "Correction");
    const auto& c = e.correction();
    if (committed) {  // without it only when diverged: the Settle that undoes it follows
      if (!c.has_committed() && c.diverged().empty())
        throw UserError("protocol error: the last Correction from '" + peers_[i].role +
                        "' at increment " + std::to_string(increment_) +
                        " lacks the Committed asked for by CorrectionIncrement.next");
      committed->push_back(c.committed());
    }
    if (c.g_size() > 0 || c.geometry().points_size() > 0) {  // not residual-only
      blocks[i].g = toVector(c.g());
      blocks[i].geometry = fromWire(c.geometry());
    }
    if (c.s().rows() > 0 || c.s_sparse().rows() > 0) {
      blocks[i].S = fromWire(c.s(), c.s_sparse());
      blocks[i].symmetric = c.symmetric();
    }
    residual = std::max(residual, c.residual_norm());
    if (!c.diverged().empty()) diverged = peers_[i].role + ": " + c.diverged();
  }
  return residual;
}

// The correction's interface solve: the ties, the contact with the active points re-projected
// and their whole gap, committed in full into the contact; sent to every participant.
void Coupler::sendCorrection(const InterfaceSystem& correction,
                             const std::vector<Eigen::VectorXd>& own_g, bool last,
                             const wire::BeginIncrement* next) {
  ContactContribution c = linearTies(correction, scene_.ties);
  if (contact_) {
    contact_->prepareCorrection(correction);
    const ContactContribution cc = contact_->contribution(correction);
    c.K += cc.K;
    c.f += cc.f;
    c.symmetric = c.symmetric && cc.symmetric;
  }
  const InterfaceSolution solution =
      correction.solve(c, "equilibrium iteration, increment " + std::to_string(increment_));
  if (contact_) contact_->commitCorrection(solution.point_displacements);
  addGivenForces(correction, solution, own_g, 1.0);
  takeContactForces(correction);
  for (std::size_t i = 0; i < peers_.size(); ++i) {
    wire::Envelope answer;
    auto& a = *answer.mutable_correction_increment();
    assign(solution.dx[i], *a.mutable_dx());
    assign(contactForcesOf(correction, i), *a.mutable_contact_forces());
    a.set_last(last);
    if (last && next) *a.mutable_next() = *next;
    peers_[i].channel->send(answer, increment_);
  }
}

// Equilibrium iteration on the committed state: each participant condenses its out-of-balance
// force (Correction: g_c, the current interface, and a tangent condensed again at the current
// state if it sends one, else the increment's S holds: modified Newton), the coupler solves
//   [sum S_i + G^T Kc G] x_c = sum g_c,i + G^T fc
// with the contact states of the increment, fc the active points' whole current gap (eq. 13,
// divisor 1), and the participants apply x_c in full; up to numerics.equilibrium_iterations
// times or until the largest residual norm is below kEquilibriumTolerance. Settle ends it (with
// the output tags), undoing all of it when it did not end below the committed trial's residual
// or a participant could not apply a correction; after k undone iterations in a row the next
// 2^(k-1) increments (at most kMaxEquilibriumBackoff) do not iterate.
Coupler::EquilibriumIteration Coupler::iterateEquilibrium(const InterfaceSystem& system,
                                                          const std::vector<std::string>& tags,
                                                          const wire::BeginIncrement* next,
                                                          std::vector<wire::Committed>& committed) {
  const auto start = std::chrono::steady_clock::now();
  EquilibriumIteration out;
  std::vector<CondensedSystem> blocks = system.blocks();
  const std::vector<std::string> roles = peerRoles();
  out.residual_before = receiveCorrections(blocks, out.diverged, nullptr);
  double residual = out.residual_before;
  // Undone as a whole, not per correction: a single correction may raise the residual where
  // points change state, the next, with their new tangent, then removes it.
  std::vector<ContactPoint> contact_before;
  if (contact_) contact_before = contact_->state();
  InterfaceForceCorrection::State forces_before;
  if (interface_forces_) forces_before = interface_forces_->state();
  for (int k = 0; k < scene_.numerics.equilibrium_iterations && residual > kEquilibriumTolerance &&
                  out.diverged.empty();
       ++k) {
    // The last correction carries the next increment's load: its answers then carry the
    // Committed and the next Condensed, and no Settle is needed unless the iteration is undone.
    const bool last = k + 1 == scene_.numerics.equilibrium_iterations;
    const std::vector<Eigen::VectorXd> own_g = addInterfaceMismatch(blocks, 1.0, false);
    sendCorrection(InterfaceSystem(roles, blocks), own_g, last, next);
    residual = receiveCorrections(blocks, out.diverged, last && next ? &committed : nullptr);
    ++out.accepted;
  }
  if (out.accepted > 0 && (!out.diverged.empty() || !(residual < out.residual_before))) {
    out.reverted = true;
    out.accepted = 0;
    if (contact_) contact_->restore(contact_before);
    if (interface_forces_) interface_forces_->restore(forces_before);
  }
  if (out.reverted || committed.empty()) {
    committed.clear();  // the answers' Committed described the undone state
    wire::Envelope settle;
    settle.mutable_settle()->set_revert(out.reverted);
    for (const auto& tag : tags) settle.mutable_settle()->add_output_tags(tag);
    if (next) *settle.mutable_settle()->mutable_next() = *next;
    for (std::size_t i = 0; i < peers_.size(); ++i) {
      assign(contactForcesOf(system, i), *settle.mutable_settle()->mutable_contact_forces());
      peers_[i].channel->send(settle, increment_);
    }
  }
  failed_iterations_ = out.reverted ? failed_iterations_ + 1 : 0;
  if (failed_iterations_ > 0)
    iterate_from_ =
        increment_ + 1 +
        std::min<long>(kMaxEquilibriumBackoff, 1L << std::min(failed_iterations_ - 1, 20));
  out.seconds = since(start);
  return out;
}

// ParaView time of the committed state: the stroke where there is one, else h, else the
// increment.
double Coupler::paraviewTime() const {
  double time = double(increment_);
  for (const char* key : {"h", "stroke"})
    if (const auto it = merged_.find(key); it != merged_.end()) time = it->second;
  return time;
}

Coupler::ChannelTotals Coupler::channelTotals() const {
  ChannelTotals t;
  for (const auto& peer : peers_) {
    t.bytes_sent += double(peer.channel->bytesSent());
    t.bytes_received += double(peer.channel->bytesReceived());
    t.seconds_waiting += peer.channel->secondsWaiting();
  }
  return t;
}

std::string Coupler::committedState() const {
  // The state the run stopped in, for the diagnosis (e.g. a die crushed in a corner: its
  // smallest det F far below 1 while the mean pressure is a few MPa).
  std::string state;
  for (const char* key : {"h", "stroke", "die_min_jacobian", "die_mean_pressure", "residual_norm",
                          "contact.max_penetration"})
    if (const auto it = merged_.find(key); it != merged_.end())
      state += std::string(state.empty() ? "" : ", ") + key + " = " + std::to_string(it->second);
  return state;
}

std::string Coupler::likelyCause() const {
  // A die whose smallest det F has fallen far below 1 while its mean pressure is moderate is
  // crushed locally (a stagnation corner): its strain increment per trial grows without bound.
  const auto j = merged_.find("die_min_jacobian");
  if (j != merged_.end() && j->second < kCrushedJacobian)
    return " (likely cause: the die is crushed locally, its smallest det F is " + std::to_string(j->second) +
           " < " + std::to_string(kCrushedJacobian) + ")";
  return "";
}

void Coupler::checkPenetration() const {
  // A penalty contact that lets the bodies overlap by more than a fraction of the thinner body's
  // thickness (a sheet's t0, Surface::thickness) gives a wrong answer, not a less accurate one:
  // stop (the row is in history.csv). A pair of bulk bodies only has no such bound.
  if (!contact_) return;
  const double fraction = scene_.numerics.max_penetration_fraction;
  for (const auto& pair : contact_->penetrations()) {
    const double bound = fraction * pair.thickness;
    if (pair.penetration <= bound) continue;
    throw NumericalBreakdown(
        "increment " + std::to_string(increment_) + ": contact penetration " +
        std::to_string(pair.penetration) + " mm of " + pair.slave + " on " + pair.master +
        " exceeds numerics.max_penetration_fraction = " + std::to_string(fraction) +
        " of the thickness " + std::to_string(pair.thickness) + " mm (" + std::to_string(bound) +
        " mm): the penalty no longer holds the contact (raise numerics.normal_penalty_factor, "
        "or the step limits); last committed state: " + committedState());
  }
}

void Coupler::progress(const StepDecision& decision, bool final) {
  if (!options_.progress) return;
  // On a terminal one live line; in a log (not a terminal) a line every 2 s and the last one.
  static const bool terminal = isatty(2);
  if (!terminal && !final && since(start_) - last_progress_s_ < 2.0) return;
  last_progress_s_ = since(start_);
  auto value = [&](const char* key) {
    const auto it = merged_.find(key);
    return it == merged_.end() ? std::string("-") : std::to_string(it->second).substr(0, 8);
  };
  std::fprintf(stderr, "%s[%s] increment %ld  stroke %s  h %s  r_min %.4f  %-34.34s  %.1f s%s",
               terminal ? "\r" : "", scene_.name.c_str(), increment_, value("stroke").c_str(), value("h").c_str(),
               decision.r_min, decision.controlling.c_str(), since(start_),
               final || !terminal ? "\n" : "");
  std::fflush(stderr);
}

void Coupler::abortAll(const std::string& reason, const std::string& output_tag) noexcept {
  auto tell = [&](Peer& peer) {
    if (!peer.channel) return;
    try {
      wire::Envelope abort;
      abort.mutable_abort()->set_reason(reason);
      abort.mutable_abort()->set_output_tag(output_tag);
      peer.channel->send(abort, increment_);
    } catch (...) {
    }
  };
  for (auto& peer : peers_) tell(peer);
  for (auto& [role, peer] : admitted_) tell(peer);  // admitted while others were still missing
  if (output_tag.empty() || peers_.empty()) return;
  try {
    paraview_->add(paraviewTime(), peerRoles(), output_tag);
  } catch (...) {
  }
}

void Coupler::writeRecord(bool completed, const std::string& end_reason) const {
  record::RunRecord r;
  r.set_scene(scene_.name);
  r.set_scene_file(scene_.source_file);
  r.set_scene_text(sceneText(scene_.source_file));
  r.set_run_id(options_.run_id);
  r.set_software_version(kSoftwareVersion);
  r.set_protocol_version(kProtocolVersion);
  for (const auto& [k, v] : options_.command_line) (*r.mutable_options())[k] = v;
  r.set_endpoint(options_.endpoint);
  r.set_increments(increment_);
  r.set_end_reason(end_reason);
  r.set_completed(completed);
  for (const auto& [k, v] : controlling_counts_) (*r.mutable_controlling_limits())[k] = v;
  for (const auto& [k, v] : merged_) (*r.mutable_final_summary())[k] = v;
  auto& coupler = *r.add_processes();
  coupler.set_role("coupler");
  coupler.set_software(std::string("flexdie-coupler ") + kSoftwareVersion);
  coupler.set_wall_time_s(since(start_));
  (*coupler.mutable_phases_s())["interface_solve"] = interface_solve_s_;
  // The whole equilibrium iteration as the coupler saw it (its solves, and waiting for the
  // participants, whose own part is their phase "equilibrium"; since protocol version 3 it
  // includes their condensation of the next increment, which rides on the last correction).
  (*coupler.mutable_phases_s())["equilibrium"] = equilibrium_s_;
  for (const auto& peer : peers_) {
    auto& p = *r.add_processes();
    p.set_role(peer.role);
    p.set_software(peer.software);
    double total = 0;
    for (const auto& [k, v] : peer.phases) {
      (*p.mutable_phases_s())[k] = v;
      total += v;
    }
    p.set_wall_time_s(total);
    p.set_bytes_sent(peer.channel->bytesReceived());
    p.set_bytes_received(peer.channel->bytesSent());
  }
  const ChannelTotals totals = channelTotals();
  (*coupler.mutable_phases_s())["transport"] = totals.seconds_waiting;
  coupler.set_bytes_sent(static_cast<std::uint64_t>(totals.bytes_sent));
  coupler.set_bytes_received(static_cast<std::uint64_t>(totals.bytes_received));
  std::string json;
  google::protobuf::util::JsonPrintOptions print;
  print.add_whitespace = true;
  print.always_print_primitive_fields = true;
  print.preserve_proto_field_names = true;
  (void)google::protobuf::util::MessageToJsonString(r, &json, print);
  std::ofstream(options_.output_folder + "/run.json") << json;
}

}  // namespace flexdie
