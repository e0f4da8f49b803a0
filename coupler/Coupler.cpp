#include "coupler/Coupler.hpp"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <sstream>

#include "base/Error.hpp"
#include "base/ResidualForceCorrection.hpp"
#include "base/StateFile.hpp"
#include "coupler/BreakdownDiagnosis.hpp"
#include "coupler/HistoryWriter.hpp"
#include "coupler/InterfaceForceCorrection.hpp"
#include "coupler/InterfaceSolveObserver.hpp"
#include "coupler/InterfaceSystem.hpp"
#include "coupler/LinearTie.hpp"
#include "coupler/NodeToSegmentContact.hpp"
#include "coupler/ParaViewCollection.hpp"

namespace flexdie {
namespace {

double since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

std::string shortest(double v) {
  std::ostringstream out;
  out.precision(12);
  out << v;
  return out.str();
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
    : scene_(std::move(scene)),
      options_(std::move(options)),
      statistics_(scene_.participants.size()),
      progress_(options_.progress, scene_.name),
      control_(targetsOf(scene_)),
      residual_limit_(scene_.numerics.residual_tolerance),
      checkpoints_(options_.output_folder, options_.scene_text) {
  if (!scene_.contacts.empty()) contact_ = std::make_unique<NodeToSegmentContact>(scene_);
  std::filesystem::create_directories(options_.output_folder);
  std::vector<std::string> roles;
  for (const auto& p : scene_.participants) roles.push_back(p.role);
  paraview_ = std::make_unique<ParaViewCollection>(options_.output_folder, scene_.name);
  if (options_.restart) {
    const std::string file = options_.restart->fileOf("coupler");
    StateReader state(readStateFile(file), "coupler", file);
    restoreState(state);
    state.finish();
  }
  const std::string history = "/history.csv";
  const std::string& resume_from =
      options_.restart_run_folder.empty() ? options_.output_folder : options_.restart_run_folder;
  history_ =
      std::make_unique<HistoryWriter>(options_.output_folder + history, roles,
                                      options_.restart ? increment_ : -1, resume_from + history);
  if (options_.restart && resume_from != options_.output_folder) copyReachedOutputs();
  if (options_.restart) paraview_->restore(restored_paraview_);
}

Coupler::~Coupler() = default;

void Coupler::setParticipants(std::vector<std::unique_ptr<ParticipantLink>> participants) {
  FLEXDIE_ASSERT(peers_.empty(), "the coupler's participants are set once");
  std::vector<std::unique_ptr<ParticipantLink>> peers;
  for (const auto& p : scene_.participants) {
    const auto it = std::find_if(participants.begin(), participants.end(),
                                 [&](const auto& link) { return link && link->role() == p.role; });
    if (it == participants.end()) throw UserError("participant '" + p.role + "' is missing");
    peers.push_back(std::move(*it));
  }
  for (const auto& link : participants)
    if (link)
      throw UserError("participant '" + link->role() + "' is not a participant of scene '" +
                      scene_.name + "', or given twice");
  peers_ = std::move(peers);
}

long Coupler::run() {
  bool ends = ended_;
  while (!ends) {
    if (increment_ >= scene_.end.max_increments)
      throw NumericalBreakdown("the run did not reach its end condition within max_increments = " +
                               std::to_string(scene_.end.max_increments) + " increments");
    if (stop_signal_)
      throw UserError("interrupted by signal " + std::to_string(stop_signal_) +
                      " after increment " + std::to_string(increment_) +
                      " (history.csv and run.json keep the run so far; its checkpoint goes on with "
                      "--restart)");
    ++increment_;
    step(ends);
  }
  for (auto& peer : peers_) peer->finish(increment_, "end condition reached");
  return increment_;
}

double Coupler::residualStepFraction() const {
  return flexdie::residualStepFraction(last_r_min_, scene_.numerics.residual_step_fraction_floor);
}

IncrementLoad Coupler::trialLoad(long increment) const {
  IncrementLoad load;
  load.increment = increment;
  const double trial = scene_.loading.trial_increment;
  switch (scene_.loading.control) {
    case LoadControl::Stroke:
      load.stroke_increment = trial;
      break;
    case LoadControl::Pressure:
      load.pressure_increment = trial;
      break;
    case LoadControl::PoleRise:
      load.control_increment = trial;
      break;
  }
  load.residual_step_fraction = residualStepFraction();
  return load;
}

void Coupler::step(bool& ends) {
  const auto increment_start = std::chrono::steady_clock::now();
  std::vector<CondensedSystem> blocks = condensedSystems();
  const auto solve_start = std::chrono::steady_clock::now();
  if (contact_ && !interface_forces_)
    interface_forces_ = std::make_unique<InterfaceForceCorrection>(peers_.size());
  const InterfaceMismatch mismatch = addInterfaceMismatch(blocks, residualStepFraction(), true);
  const InterfaceSystem system(peerRoles(), std::move(blocks));
  const ContactContribution ties = linearTies(system, scene_.ties);
  if (contact_) contact_->prepare(system);
  ContactContribution contribution;
  const InterfaceSolution solution = solveTrial(system, ties, contribution);
  const double solve_s = since(solve_start);
  statistics_.addInterfaceSolve(solve_s);
  const InterfaceSolve observed{false, increment_, system, contribution, solution, mismatch.added};
  if (observer_) observer_->solved(observed);

  std::vector<LimitCandidate> limits;
  std::map<std::string, double> increments;
  recoverTrial(solution, limits, increments);
  if (observer_) observer_->answered(observed);
  const StepDecision decision = decide(std::move(limits), increments, ends);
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
  const int every = scene_.output.checkpoint_every_increments;
  const double every_s = scene_.output.checkpoint_every_seconds;
  checkpoint_due_ = std::all_of(peers_.begin(), peers_.end(),
                                [](const auto& peer) { return peer->savesState(); }) &&
                    (!goes_on || (every > 0 && increment_ % every == 0) ||
                     (every_s > 0 && since(last_checkpoint_) >= every_s));
  std::optional<IncrementLoad> next;
  if (goes_on) next = trialLoad(increment_ + 1);
  if (contact_) contact_->commit(decision.r_min, residualStepFraction());
  addGivenForces(system, solution, mismatch.own_g, decision.r_min);
  const std::vector<Eigen::VectorXd> contact_forces = contactForcesOf(system);
  takeContactForces(contact_forces);
  postCommit(contact_forces, decision, iterate, next);
  EquilibriumIteration iteration;
  std::vector<CommittedAnswer> committed;  // each participant's, in peers_ order
  if (iterate) iteration = iterateEquilibrium(system, decision.output_tags, next, committed);
  if (committed.empty())
    for (auto& peer : peers_) committed.push_back(peer->collectCommitted());

  mergeSummaries(committed);
  recordIncrement(decision, iterate ? &iteration : nullptr, since(increment_start), solve_s, system,
                  solution);
  // r6's reference: a step set by a rate limit (r2, r3, r6 or the trial itself), not by an event
  // (a point yielding, touching, separating or starting to slip, a landing on a reported
  // value): an event's step is as short as the event is near and says little of the next.
  const std::string& kind = decision.controlling_kind;
  const auto residual = merged_.find("residual_norm");
  if (residual != merged_.end() && decision.output_tags.empty() &&
      (kind == "r2" || kind == "r3" || kind == "r6" || kind == "trial"))
    residual_limit_.observe(decision.r_min, residual->second);
  progress_.show(increment_, merged_, decision, statistics_.elapsed(), ends);
  checkPenetration();
  ended_ = ends;
  if (checkpoint_due_) writeCheckpoint(committed);
  if (goes_on) takeNextCondensed(committed);
}

std::vector<CondensedSystem> Coupler::condensedSystems() {
  std::vector<CondensedSystem> blocks = std::move(ahead_);
  ahead_.clear();
  if (!blocks.empty()) return blocks;
  const IncrementLoad load = trialLoad(increment_);
  for (auto& peer : peers_) peer->postBegin(load);
  for (auto& peer : peers_) blocks.push_back(peer->collectCondensed());
  return blocks;
}

// Contact states due at r = 0 are switched at once and the interface system solved again: S_i
// and g_i hold for the whole increment, so this needs no new message.
InterfaceSolution Coupler::solveTrial(const InterfaceSystem& system,
                                      const ContactContribution& ties, ContactContribution& used) {
  InterfaceSolution solution;
  for (int pass = 0;; ++pass) {
    ContactContribution c = ties;
    if (contact_) {
      const ContactContribution cc = contact_->contribution(system);
      c.K += cc.K;
      c.f += cc.f;
      c.symmetric = c.symmetric && cc.symmetric;
    }
    solution =
        system.solve(c, "increment " + std::to_string(increment_), scene_.output.coupling_study);
    used = std::move(c);
    if (!contact_ || contact_->evaluate(solution.point_displacements) == 0) return solution;
    if (pass >= 100)
      throw NumericalBreakdown("increment " + std::to_string(increment_) +
                               ": contact states did not settle after 100 re-solves");
  }
}

void Coupler::recoverTrial(const InterfaceSolution& solution, std::vector<LimitCandidate>& limits,
                           std::map<std::string, double>& increments) {
  for (std::size_t i = 0; i < peers_.size(); ++i)
    peers_[i]->postInterfaceIncrement(increment_, {solution.dx[i], solution.point_forces[i]});
  for (auto& peer : peers_) {
    const Recovery recovery = peer->collectRecovery();
    for (const auto& l : recovery.limits)
      limits.push_back({l.value, l.kind, peer->role(), l.where});
    for (const auto& [name, value] : recovery.quantity_increments) increments.emplace(name, value);
  }
}

StepDecision Coupler::decide(std::vector<LimitCandidate> limits,
                             const std::map<std::string, double>& increments, bool& ends) {
  if (contact_)
    for (const auto& l : contact_->limits()) limits.push_back(l);
  double r_others = 1;
  for (const auto& l : limits) r_others = std::min(r_others, l.value);
  if (const auto r6 = residual_limit_.limit(r_others)) limits.push_back(*r6);
  StepDecision decision = control_.decide(limits, merged_, increments);
  if (decision.r_min < scene_.numerics.min_step_fraction) {
    throw NumericalBreakdown(
        "increment " + std::to_string(increment_) + ": r_min = " + std::to_string(decision.r_min) +
        " below min_step_fraction, set by " + decision.controlling + likelyCause(merged_) +
        "; last committed state: " + committedState(merged_));
  }
  ends = decision.ends || (scene_.end.increments && increment_ >= *scene_.end.increments);
  if (ends) decision.output_tags.push_back("final");
  return decision;
}

void Coupler::postCommit(const std::vector<Eigen::VectorXd>& contact_forces,
                         const StepDecision& decision, bool iterate,
                         const std::optional<IncrementLoad>& next) {
  CommitOrder order;
  order.r_min = decision.r_min;
  order.controlling_limit = decision.controlling;
  order.equilibrium_iteration = iterate;
  if (!iterate) {
    order.output_tags = decision.output_tags;
    order.next = next;
  }
  for (std::size_t i = 0; i < peers_.size(); ++i) {
    order.contact_forces = contact_forces[i];
    if (!iterate) order.checkpoint_file = checkpointFile(i);
    peers_[i]->postCommit(increment_, order);
  }
}

void Coupler::mergeSummaries(const std::vector<CommittedAnswer>& committed) {
  merged_.clear();
  for (std::size_t i = 0; i < peers_.size(); ++i) {
    const std::string& role = peers_[i]->role();
    const double busy = statistics_.takePhases(i, committed[i].summary);
    for (const auto& [name, value] : committed[i].summary) {
      if (RunStatistics::isPhase(name)) continue;
      if (name == "residual_norm") {  // the largest of the participants', and each one's
        merged_["residual_norm." + role] = value;
        merged_["residual_norm"] = std::max(merged_["residual_norm"], value);
      } else {
        merged_.emplace(name, value);
      }
    }
    merged_["seconds." + role] = busy;
    for (const auto& warning : out_of_balance_.observe(increment_, role, committed[i].summary))
      progress_.warn(warning);
  }
}

void Coupler::recordIncrement(const StepDecision& decision, const EquilibriumIteration* iteration,
                              double increment_seconds, double solve_seconds,
                              const InterfaceSystem& system, const InterfaceSolution& solution) {
  if (iteration) {
    merged_["residual_norm.committed"] = iteration->residual_before;
    merged_["equilibrium.corrections"] = iteration->accepted;
    merged_["equilibrium.reverted"] = iteration->reverted ? 1.0 : 0.0;
    merged_["equilibrium.diverged"] = iteration->diverged.empty() ? 0.0 : 1.0;
    merged_["seconds.equilibrium"] = iteration->seconds;
    statistics_.addEquilibrium(iteration->seconds);
  }
  merged_["seconds.increment"] = increment_seconds;
  merged_["seconds.interface_solve"] = solve_seconds;
  merged_["interface.unknowns"] = double(system.dofCount());
  if (scene_.output.coupling_study) merged_["interface.condition"] = solution.condition;
  const RunStatistics::IncrementTraffic traffic =
      statistics_.incrementTraffic(RunStatistics::totals(peers_));
  merged_["bytes.increment"] = traffic.bytes;
  merged_["seconds.coupler_waiting"] = traffic.seconds_waiting;
  if (contact_)
    for (const auto& [name, value] : contact_->summary()) merged_[name] = value;
  for (const auto& [role, value] : interface_mismatch_)
    merged_["interface_mismatch." + role] = value;
  for (const auto& tag : decision.output_tags) paraview_->add(paraviewTime(), peerRoles(), tag);
  statistics_.countControlling(decision.controlling_kind);
  history_->write(increment_, merged_, decision.r_min, decision.controlling);
}

// A participant that could not condense the next increment has answered without it, and its
// collectCondensed() throws with its reason.
void Coupler::takeNextCondensed(std::vector<CommittedAnswer>& committed) {
  for (std::size_t i = 0; i < peers_.size(); ++i)
    ahead_.push_back(committed[i].next ? std::move(*committed[i].next)
                                       : peers_[i]->collectCondensed());
}

std::vector<std::string> Coupler::peerRoles() const {
  std::vector<std::string> roles;
  for (const auto& peer : peers_) roles.push_back(peer->role());
  return roles;
}

std::vector<Eigen::VectorXd> Coupler::contactForcesOf(const InterfaceSystem& system) const {
  std::vector<Eigen::VectorXd> forces(peers_.size());
  if (!contact_) return forces;
  const Eigen::VectorXd f = contact_->pointForces(system.pointCount());
  for (std::size_t i = 0; i < forces.size(); ++i)
    forces[i] = f.segment(2 * system.pointOffset(i), 2 * system.blocks()[i].geometry.points.cols());
  return forces;
}

Coupler::InterfaceMismatch Coupler::addInterfaceMismatch(std::vector<CondensedSystem>& blocks,
                                                         double residual_step_fraction,
                                                         bool record) {
  InterfaceMismatch mismatch;
  if (!interface_forces_) return mismatch;
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    mismatch.own_g.push_back(blocks[i].g);
    const InterfaceForceCorrection::Mismatch m =
        interface_forces_->mismatch(i, blocks[i].geometry.G);
    mismatch.added.push_back(m.delta / residual_step_fraction);
    blocks[i].g += mismatch.added.back();
    if (record) interface_mismatch_[peers_[i]->role()] = m.relative;
  }
  return mismatch;
}

void Coupler::addGivenForces(const InterfaceSystem& system, const InterfaceSolution& solution,
                             const std::vector<Eigen::VectorXd>& own_g, double r) {
  if (!interface_forces_) return;
  for (std::size_t i = 0; i < own_g.size(); ++i) {
    const CondensedSystem& b = system.blocks()[i];
    interface_forces_->addGiven(i, r * (b.S * solution.dx[i] - own_g[i]));
  }
}

void Coupler::takeContactForces(const std::vector<Eigen::VectorXd>& contact_forces) {
  if (!interface_forces_) return;
  for (std::size_t i = 0; i < contact_forces.size(); ++i)
    interface_forces_->setContactForces(i, contact_forces[i]);
}

namespace {
// The equilibrium iteration stops once the largest residual norm is below this.
constexpr double kEquilibriumTolerance = 1e-5;
}  // namespace

// One Correction from every participant into the blocks (g, geometry, and S when sent); returns
// the largest residual norm, and in `diverged` a participant's reason if it could not apply the
// last correction.
double Coupler::collectCorrections(std::vector<CondensedSystem>& blocks, std::string& diverged,
                                   std::vector<CommittedAnswer>* committed) {
  double residual = 0;
  diverged.clear();
  for (std::size_t i = 0; i < peers_.size(); ++i) {
    CorrectionAnswer c = peers_[i]->collectCorrection();
    // Without the Committed only when diverged: the Settle that undoes it follows.
    if (committed) committed->push_back(c.committed ? std::move(*c.committed) : CommittedAnswer{});
    if (!c.residualOnly()) {
      blocks[i].g = std::move(c.system.g);
      blocks[i].geometry = std::move(c.system.geometry);
    }
    if (c.system.S && c.system.S->rows() > 0) {
      blocks[i].S = std::move(*c.system.S);
      blocks[i].symmetric = c.system.symmetric;
    }
    residual = std::max(residual, c.system.residual_norm);
    if (!c.diverged.empty()) diverged = peers_[i]->role() + ": " + c.diverged;
  }
  return residual;
}

// The correction's interface solve: the ties, the contact with the active points re-projected
// and their whole gap, committed in full into the contact.
InterfaceSolution Coupler::solveCorrection(const InterfaceSystem& correction,
                                           const std::vector<Eigen::VectorXd>& own_g,
                                           ContactContribution& used,
                                           std::vector<Eigen::VectorXd>& contact_forces) {
  used = linearTies(correction, scene_.ties);
  if (contact_) {
    contact_->prepareCorrection(correction);
    const ContactContribution cc = contact_->contribution(correction);
    used.K += cc.K;
    used.f += cc.f;
    used.symmetric = used.symmetric && cc.symmetric;
  }
  InterfaceSolution solution =
      correction.solve(used, "equilibrium iteration, increment " + std::to_string(increment_));
  if (contact_) contact_->commitCorrection(solution.point_displacements);
  addGivenForces(correction, solution, own_g, 1.0);
  contact_forces = contactForcesOf(correction);
  takeContactForces(contact_forces);
  return solution;
}

void Coupler::postCorrections(const std::vector<Eigen::VectorXd>& contact_forces,
                              const InterfaceSolution& solution, bool last,
                              const std::optional<IncrementLoad>& next) {
  for (std::size_t i = 0; i < peers_.size(); ++i) {
    CorrectionIncrement order{solution.dx[i], contact_forces[i], last, std::nullopt, ""};
    if (last && next) {
      order.next = next;
      order.checkpoint_file = checkpointFile(i);
    }
    peers_[i]->postCorrection(increment_, order);
  }
}

void Coupler::postSettle(const InterfaceSystem& system, bool revert,
                         const std::vector<std::string>& output_tags,
                         const std::optional<IncrementLoad>& next) {
  SettleOrder order{revert, {}, output_tags, next, ""};
  const std::vector<Eigen::VectorXd> contact_forces = contactForcesOf(system);
  for (std::size_t i = 0; i < peers_.size(); ++i) {
    order.contact_forces = contact_forces[i];
    order.checkpoint_file = checkpointFile(i);
    peers_[i]->postSettle(increment_, order);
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
                                                          const std::optional<IncrementLoad>& next,
                                                          std::vector<CommittedAnswer>& committed) {
  const auto start = std::chrono::steady_clock::now();
  EquilibriumIteration out;
  std::vector<CondensedSystem> blocks = system.blocks();
  const std::vector<std::string> roles = peerRoles();
  out.residual_before = collectCorrections(blocks, out.diverged, nullptr);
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
    const InterfaceMismatch mismatch = addInterfaceMismatch(blocks, 1.0, false);
    const InterfaceSystem correction(roles, blocks);
    ContactContribution contribution;
    std::vector<Eigen::VectorXd> contact_forces;
    const InterfaceSolution solution =
        solveCorrection(correction, mismatch.own_g, contribution, contact_forces);
    const InterfaceSolve observed{true,         increment_, correction,
                                  contribution, solution,   mismatch.added};
    if (observer_) observer_->solved(observed);
    postCorrections(contact_forces, solution, last, next);
    residual = collectCorrections(blocks, out.diverged, last && next ? &committed : nullptr);
    if (observer_) observer_->answered(observed);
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
    postSettle(system, out.reverted, tags, next);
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
        "or the step limits); last committed state: " +
        committedState(merged_));
  }
}

void Coupler::abortAll(const std::string& reason, const std::string& output_tag) noexcept {
  for (auto& peer : peers_) peer->abort(increment_, reason, output_tag);
  if (output_tag.empty() || peers_.empty()) return;
  try {
    paraview_->add(paraviewTime(), peerRoles(), output_tag);
  } catch (...) {
  }
}

RunRecord Coupler::record(bool completed, const std::string& end_reason) const {
  RunRecord r;
  r.scene = scene_.name;
  r.scene_file = scene_.source_file;
  r.run_id = options_.run_id;
  r.options = options_.command_line;
  r.endpoint = options_.endpoint;
  r.increments = increment_;
  r.end_reason = end_reason;
  r.completed = completed;
  r.final_summary = merged_;
  r.warnings = out_of_balance_.warnings();
  if (options_.restart)
    r.restart = RestartRecord{options_.restart->folder, options_.restart->increment,
                              options_.restart_changes};
  statistics_.fill(r, peers_);
  return r;
}

std::string Coupler::checkpointFile(std::size_t i) const {
  return checkpoint_due_ ? checkpoints_.fileOf(increment_, peers_[i]->role()) : std::string();
}

// After the increment's row: every participant has written its file (its Committed says so),
// then the coupler's, then the manifest, which makes the checkpoint usable.
void Coupler::writeCheckpoint(const std::vector<CommittedAnswer>& committed) {
  std::map<std::string, StateFileInfo> files;
  for (std::size_t i = 0; i < peers_.size(); ++i) {
    if (!committed[i].checkpoint)
      throw UserError("participant '" + peers_[i]->role() + "' did not write its checkpoint of " +
                      "increment " + std::to_string(increment_));
    files[peers_[i]->role()] = *committed[i].checkpoint;
  }
  StateWriter state("coupler");
  saveState(state);
  files["coupler"] = writeStateFile(checkpoints_.fileOf(increment_, "coupler"), state.bytes());
  checkpoints_.complete(increment_, files);
  last_checkpoint_ = std::chrono::steady_clock::now();
}

// What the next increments use of the past: the load and control state, the contact's and the
// interface forces' states, the equilibrium back-off, r6's reference, the last summary (r_out's
// current values); and for run.json the out-of-balance warnings and the counts of controlling
// limits.
void Coupler::saveState(StateWriter& out) const {
  out.putInt(increment_);
  out.put(last_r_min_);
  out.putInt(failed_iterations_);
  out.putInt(iterate_from_);
  out.put(residual_limit_.stepObserved());
  out.put(residual_limit_.residualObserved());
  out.putBool(ended_);
  out.put(merged_);
  out.put(interface_mismatch_);
  out_of_balance_.saveState(out);
  statistics_.saveState(out);
  out.putInt(static_cast<std::int64_t>(paraview_->entries().size()));
  for (const ParaViewCollection::Entry& e : paraview_->entries()) {
    out.put(e.time);
    out.putInt(e.part);
    out.put(e.file);
  }
  out.putInt(static_cast<std::int64_t>(control_.targets().size()));
  for (const Target& t : control_.targets()) {
    out.put(t.quantity);
    out.put(t.value);
    out.put(t.tag);
    out.putBool(t.ends);
    out.putBool(t.reached);
  }
  out.putBool(contact_ != nullptr);
  if (contact_) contact_->saveState(out);
  out.putBool(interface_forces_ != nullptr);
  if (!interface_forces_) return;
  const InterfaceForceCorrection::State& forces = interface_forces_->state();
  out.putInt(static_cast<std::int64_t>(forces.given.size()));
  for (std::size_t i = 0; i < forces.given.size(); ++i) {
    out.put(forces.given[i]);
    out.put(forces.contact_forces[i]);
  }
}

void Coupler::restoreState(StateReader& in) {
  increment_ = in.getInt();
  last_r_min_ = in.get();
  failed_iterations_ = int(in.getInt());
  iterate_from_ = in.getInt();
  const double r6_step = in.get();
  residual_limit_.observe(r6_step, in.get());
  const bool ended = in.getBool();
  merged_ = in.getMap();
  interface_mismatch_ = in.getMap();
  out_of_balance_.restoreState(in);
  statistics_.restoreState(in);
  restored_paraview_.clear();
  for (std::int64_t n = in.getInt(), i = 0; i < n; ++i) {
    ParaViewCollection::Entry e;
    e.time = in.get();
    e.part = int(in.getInt());
    e.file = in.getString();
    restored_paraview_.push_back(e);
  }
  std::vector<Target> saved(static_cast<std::size_t>(in.getInt()));
  for (Target& t : saved) {
    t.quantity = in.getString();
    t.value = in.get();
    t.tag = in.getString();
    t.ends = in.getBool();
    t.reached = in.getBool();
  }
  restoreTargets(saved);
  if (ended_ && !ended)
    throw UserError("cannot branch: end.increments = " + std::to_string(*scene_.end.increments) +
                    " is not beyond the checkpoint's increment " + std::to_string(increment_) +
                    ": a branch may move the end only beyond its checkpoint");
  in.check(in.getBool() == (contact_ != nullptr), "another scene's contact");
  if (contact_) contact_->restoreState(in);
  if (!in.getBool()) return;
  interface_forces_ = std::make_unique<InterfaceForceCorrection>(peers_.size());
  InterfaceForceCorrection::State forces;
  const std::int64_t n = in.getInt();
  for (std::int64_t i = 0; i < n; ++i) {
    forces.given.push_back(in.getVector());
    forces.contact_forces.push_back(in.getVector());
  }
  interface_forces_->restore(std::move(forces));
}

// A target of this scene that the checkpoint's scene has too keeps its state; another (a branch
// moved it) must lie beyond the checkpoint. The run had ended when an end condition is reached.
void Coupler::restoreTargets(const std::vector<Target>& saved) {
  std::vector<bool> reached;
  for (const Target& t : control_.targets()) {
    const auto same = std::find_if(saved.begin(), saved.end(), [&](const Target& s) {
      return s.quantity == t.quantity && s.value == t.value && s.tag == t.tag && s.ends == t.ends;
    });
    if (same != saved.end()) {
      reached.push_back(same->reached);
      continue;
    }
    const auto current = merged_.find(t.quantity);
    const std::string field =
        !t.ends ? "report.bulge_heights" : (t.quantity == "h" ? "end.bulge_height" : "end.stroke");
    if (current != merged_.end() && current->second >= t.value)
      throw UserError("cannot branch: " + field + " = " + shortest(t.value) +
                      " lies at or below the checkpoint's " + t.quantity + " = " +
                      shortest(current->second) + " (increment " + std::to_string(increment_) +
                      "): a branch may move reported values and the end only beyond its "
                      "checkpoint");
    reached.push_back(false);
  }
  control_.setReached(reached);
  ended_ = scene_.end.increments && increment_ >= *scene_.end.increments;
  for (const Target& t : control_.targets()) ended_ = ended_ || (t.ends && t.reached);
}

void Coupler::copyReachedOutputs() const {
  namespace fs = std::filesystem;
  std::vector<std::string> endings;
  for (const Target& t : control_.targets())
    if (t.reached && !t.tag.empty())
      for (const char* type : {".csv", ".vtp"}) endings.push_back("_" + t.tag + type);
  std::error_code error;
  for (const auto& entry : fs::directory_iterator(options_.restart_run_folder, error)) {
    const std::string name = entry.path().filename().string();
    for (const std::string& ending : endings)
      if (name.size() > ending.size() &&
          name.compare(name.size() - ending.size(), ending.size(), ending) == 0)
        fs::copy_file(entry.path(), fs::path(options_.output_folder) / name,
                      fs::copy_options::overwrite_existing);
  }
}

}  // namespace flexdie
