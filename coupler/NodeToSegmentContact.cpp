#include "coupler/NodeToSegmentContact.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "base/Error.hpp"

namespace flexdie {
namespace {
bool active(const ContactPoint& c) {
  return c.state != ContactState::Free;
}
// How far (as a fraction of the end segment's length) a slave may lie beyond the master's end
// and still project onto it.
constexpr double kEndExtension = 0.05;
// A state change due within this fraction of the trial is made at once (r = 0) and the
// interface system solved again, instead of a step of that length.
constexpr double kImmediateFraction = 1e-5;
// A free point that would touch within this fraction of the trial is brought into contact at
// once and the increment re-solved (a positive gap of at most this fraction of its approach, which
// the gap term of eq. (13) then closes). Without it a point whose approach is not linear in r can
// land short again and again with r4 shrinking geometrically to a zero step (as scene B's sheet
// top against the die ring's fillet does).
constexpr double kImmediateTouchFraction = 1e-3;
// The share of a pair's penetration bound (numerics.max_penetration_fraction of its thickness)
// within which the normal penalty holds a step's force increment, and the factor a raise puts
// above the bound's penalty (so that the raised trial, with its larger d lambda_n, holds it too).
constexpr double kPenaltyBoundShare = 0.25;
constexpr double kPenaltyRaise = 2.0;
}  // namespace

NodeToSegmentContact::NodeToSegmentContact(const SceneParameters& scene)
    : pair_parameters_(scene.contacts),
      normal_factor_(scene.numerics.normal_penalty_factor),
      tangential_factor_(scene.numerics.tangential_penalty_factor),
      max_penetration_fraction_(scene.numerics.max_penetration_fraction),
      slip_onset_lookahead_(scene.numerics.slip_onset_lookahead),
      geometric_stiffness_(scene.numerics.contact_geometric_stiffness) {
  for (const auto& p : pair_parameters_) laws_.emplace_back(p.friction);
  for (const auto& t : scene.rigid_tools) tools_.emplace_back(t);
}

void NodeToSegmentContact::setUp(const InterfaceSystem& system) {
  for (std::size_t k = 0; k < pair_parameters_.size(); ++k) {
    const auto& p = pair_parameters_[k];
    Pair pair;
    pair.parameters = p;
    std::tie(pair.slave_block, pair.slave) = system.surface(p.slave);
    std::vector<double> thickness{pair.slave->thickness};
    for (const auto& tool : tools_)
      if (tool.name() == p.master) pair.tool = &tool;
    if (!pair.tool) {
      const auto [block, master] = system.surface(p.master);
      pair.master_block = block;
      pair.master_points = master->points;
      pair.master_side = master->outward_side;
      thickness.push_back(master->thickness);
      if (master->points.size() < 2)
        throw UserError("contact master '" + p.master + "' needs at least two points");
    }
    for (double t : thickness)
      if (t > 0 && (pair.thickness == 0 || t < pair.thickness)) pair.thickness = t;
    pair.length_scale = pair.thickness > 0 ? pair.thickness : 1.0;
    pairs_.push_back(pair);
    for (int local : pair.slave->points) {
      ContactPoint c;
      c.pair = k;
      c.slave_local = local;
      c.slave = system.globalPoint(pair.slave_block, local);
      points_.push_back(c);
    }
  }
  set_up_ = true;
}

void NodeToSegmentContact::project(const InterfaceSystem& system, const Eigen::Matrix2Xd& x,
                                   ContactPoint& c) const {
  const Pair& pair = pairs_[c.pair];
  const Eigen::Vector2d xs = x.col(c.slave);
  c.candidate = false;
  if (pair.tool) {
    const ClosestPoint cp = pair.tool->closest(xs);
    c.master_a = c.master_b = -1;
    c.xi = cp.xi;
    c.gap = cp.gap;
    c.normal = cp.normal;
    c.tangent = cp.tangent;
    c.gap_rate = cp.normal;
    c.candidate = cp.beyond_ends == 0;  // past the tool's ends: no partner (as for segments)
    return;
  }
  projectOnSegments(system, x, c);
}

// The nearest of a deformable master's segments, with the smoothed normal there.
void NodeToSegmentContact::projectOnSegments(const InterfaceSystem& system,
                                             const Eigen::Matrix2Xd& x, ContactPoint& c) const {
  const Pair& pair = pairs_[c.pair];
  const Eigen::Vector2d xs = x.col(c.slave);
  double best = std::numeric_limits<double>::infinity();
  bool beyond_end = false;
  const auto& m = pair.master_points;
  for (std::size_t j = 0; j + 1 < m.size(); ++j) {
    const Eigen::Index a = system.globalPoint(pair.master_block, m[j]);
    const Eigen::Index b = system.globalPoint(pair.master_block, m[j + 1]);
    const Eigen::Vector2d xa = x.col(a), xb = x.col(b), d = xb - xa;
    const double length2 = d.squaredNorm();
    if (length2 == 0) continue;
    const double xi_free = (xs - xa).dot(d) / length2;
    // Beyond the ends of the whole master surface by more than kEndExtension of the end
    // segment: no contact partner. Within it the end segment is extended (contact at its end
    // node): a slave at a clamped master end (the die's corner under the clamped sheet edge,
    // off the end only by the wall penalty's compliance) keeps its partner and its force.
    if ((j == 0 && xi_free < -kEndExtension) ||
        (j + 2 == m.size() && xi_free > 1 + kEndExtension)) {
      beyond_end = true;
      continue;
    }
    const double xi = std::clamp(xi_free, 0.0, 1.0);
    const double distance = (xs - (xa + xi * d)).norm();
    if (distance < best - 1e-14) {
      best = distance;
      c.candidate = true;
      c.master_a = a;
      c.master_b = b;
      c.xi = xi;
      c.tangent = d / std::sqrt(length2);
      c.normal = outwardNormal(c.tangent, pair.master_side);
      c.gap = (xs - (xa + xi * d)).dot(c.normal);
      c.gap_rate = c.normal;
    }
  }
  if (c.candidate && m.size() > 2) smoothNormal(system, x, c);
  // A slave beyond the end of the whole master surface whose nearest remaining candidate is only
  // a segment's end node has no partner: taking that node's segment would give a false normal
  // and a false penetration (seen at the die's top outer corner beside the clamped sheet edge).
  if (beyond_end && c.candidate && (c.xi == 0.0 || c.xi == 1.0)) c.candidate = false;
}

// Smoothed normal: the nodal normals (mean of the two adjacent segments' normals) interpolated
// along the segment, so the normal, and with it a contact force, turns continuously as the
// contact point slides over a node instead of jumping by the kink angle.
void NodeToSegmentContact::smoothNormal(const InterfaceSystem& system, const Eigen::Matrix2Xd& x,
                                        ContactPoint& c) const {
  const Pair& pair = pairs_[c.pair];
  const auto& m = pair.master_points;
  const Eigen::Vector2d xs = x.col(c.slave);
  auto segmentNormal = [&](std::size_t j) {
    const Eigen::Vector2d d = x.col(system.globalPoint(pair.master_block, m[j + 1])) -
                              x.col(system.globalPoint(pair.master_block, m[j]));
    return outwardNormal(d.normalized(), pair.master_side);
  };
  std::size_t j = 0;
  while (system.globalPoint(pair.master_block, m[j]) != c.master_a) ++j;
  const Eigen::Vector2d n = segmentNormal(j);
  const Eigen::Vector2d na = j > 0 ? (n + segmentNormal(j - 1)).normalized() : n;
  const Eigen::Vector2d nb = j + 2 < m.size() ? (n + segmentNormal(j + 1)).normalized() : n;
  const Eigen::Vector2d xc = (1 - c.xi) * x.col(c.master_a) + c.xi * x.col(c.master_b);
  c.normal = ((1 - c.xi) * na + c.xi * nb).normalized();
  const Eigen::Vector2d t(-c.normal.y(), c.normal.x());
  c.tangent = t.dot(c.tangent) >= 0 ? t : Eigen::Vector2d(-t);
  c.gap = (xs - xc).dot(c.normal);
  // Inside the segment xs - xc lies along n_seg, g = h (n . n_seg): w = (n . n_seg) n_seg. At an
  // end node the closest point is the node itself: w = n.
  c.gap_rate = c.xi > 0 && c.xi < 1 ? Eigen::Vector2d(c.normal.dot(n) * n) : c.normal;
}

void NodeToSegmentContact::prepare(const InterfaceSystem& system) {
  if (!set_up_) {
    setUp(system);
    if (restored_) {
      if (restored_->size() != points_.size())
        throw UserError("the checkpoint's contact has " + std::to_string(restored_->size()) +
                        " slave points, this scene's " + std::to_string(points_.size()));
      points_ = std::move(*restored_);
      restored_.reset();
      countStates();
    }
  }
  const Eigen::Matrix2Xd x = system.points();
  statistics_ = {};
  statistics_.pair_penetration.assign(pairs_.size(), 0.0);
  const std::vector<double> pair_scale = pairPenaltyScales(system);
  for (auto& c : points_) {
    c.flips = 0;
    project(system, x, c);
    if (!active(c)) c.beta_n_floor = 0;
    c.beta_n = std::max(normal_factor_ * pair_scale[c.pair], c.beta_n_floor);
    c.beta_t = tangential_factor_ * pair_scale[c.pair];
    if (!c.candidate) {
      if (active(c)) switchState(c, ContactState::Free);  // slid off the master's end
      continue;
    }
    const double touch = 1e-9 * pairs_[c.pair].length_scale;
    if (!active(c) && (c.gap <= touch || c.touching)) switchState(c, law(c).touchState());
    c.touching = false;
    c.flips = 0;
    if (active(c)) {
      statistics_.max_penetration = std::max(statistics_.max_penetration, -c.gap);
      auto& pair = statistics_.pair_penetration[c.pair];
      pair = std::max(pair, -c.gap);
    }
  }
}

// One penalty scale per contact pair: the median over its slave points of the smaller of each
// point's two condensed stiffnesses. The smaller one is the material's: at a wall or an axis
// the other includes the essential condition's penalty, which must not enter the contact's.
std::vector<double> NodeToSegmentContact::pairPenaltyScales(const InterfaceSystem& system) const {
  const Eigen::VectorXd k = system.pointStiffness();
  std::vector<double> pair_scale(pairs_.size(), 0.0);
  for (std::size_t k_pair = 0; k_pair < pairs_.size(); ++k_pair) {
    std::vector<double> s;
    for (const auto& c : points_)
      if (c.pair == k_pair) s.push_back(std::min(k[2 * c.slave], k[2 * c.slave + 1]));
    std::nth_element(s.begin(), s.begin() + s.size() / 2, s.end());
    if (!s.empty()) pair_scale[k_pair] = s[s.size() / 2];
  }
  return pair_scale;
}

bool NodeToSegmentContact::raisePenalty(ContactPoint& c) const {
  const double bound = kPenaltyBoundShare * max_penetration_fraction_ * pairs_[c.pair].thickness;
  const double step_force = residualStepFraction() * std::max(c.dlambda_n, 0.0);
  if (!(bound > 0) || step_force <= bound * c.beta_n) return false;
  c.beta_n = c.beta_n_floor = kPenaltyRaise * step_force / bound;
  return true;
}

ContactContribution NodeToSegmentContact::contribution(const InterfaceSystem& system) const {
  const Eigen::Index m2 = 2 * system.pointCount();
  std::vector<Eigen::Triplet<double>> t;
  ContactContribution out;
  out.f = Eigen::VectorXd::Zero(m2);
  const Eigen::Matrix2Xd x = geometric_stiffness_ ? system.points() : Eigen::Matrix2Xd();
  if (geometric_stiffness_) out.symmetric = false;
  for (const auto& c : points_) {
    if (!active(c)) continue;
    if (geometric_stiffness_ && c.master_a >= 0) addGeometricStiffness(c, x, t);
    const Eigen::Matrix2d E = law(c).tangent(c, c.normal, c.tangent, c.gap_rate);
    if (law(c).unsymmetric(c) || c.gap_rate != c.normal) out.symmetric = false;
    const Eigen::Vector2d f =
        law(c).gapForce(c, c.gap, residualStepFraction(), c.normal, c.tangent);
    // N_c: +1 on the slave, -(1 - xi), -xi on the master's segment ends.
    const std::pair<Eigen::Index, double> nc[3] = {
        {c.slave, 1.0}, {c.master_a, -(1 - c.xi)}, {c.master_b, -c.xi}};
    for (const auto& [p, wp] : nc) {
      if (p < 0) continue;
      out.f.segment<2>(2 * p) += wp * f;
      for (const auto& [q, wq] : nc) {
        if (q < 0) continue;
        for (int i = 0; i < 2; ++i)
          for (int j = 0; j < 2; ++j)
            if (E(i, j) != 0) t.emplace_back(2 * p + i, 2 * q + j, wp * wq * E(i, j));
      }
    }
  }
  out.K.resize(m2, m2);
  out.K.setFromTriplets(t.begin(), t.end());
  return out;
}

// The geometric part of the contact force's rate on a deformable master segment a-b (length l,
// unit tangent t_s, normal n_s), at the point's forces lambda_n, lambda_t and f = lambda_n n +
// lambda_t t:
//   slave   dF_s = v n_s^T (dx_b - dx_a),               v = (lambda_t n_s - lambda_n t_s) / l
//   master  dF_a = -(1 - xi) dF_s + f dxi,   dF_b = -xi dF_s - f dxi,
//           dxi  = t_s^T (dx_s - (1 - xi) dx_a - xi dx_b) / l
// (the segment's rotation turns the force, dn = -t (n^T dd) / l and dt = n (n^T dd) / l; the
// force's point slides along the segment). The three sum to zero. Into K as -dF/dx.
void NodeToSegmentContact::addGeometricStiffness(const ContactPoint& c, const Eigen::Matrix2Xd& x,
                                                 std::vector<Eigen::Triplet<double>>& t) const {
  const Eigen::Vector2d d = x.col(c.master_b) - x.col(c.master_a);
  const double l = d.norm();
  if (!(l > 0)) return;
  const Eigen::Vector2d ts = d / l, ns = outwardNormal(ts, pairs_[c.pair].master_side);
  const Eigen::Vector2d v = (c.lambda_t * ns - c.lambda_n * ts) / l;
  const Eigen::Vector2d f = c.lambda_n * c.normal + c.lambda_t * c.tangent;
  const Eigen::Matrix2d rotation = v * ns.transpose();     // dF_s per (dx_b - dx_a)
  const Eigen::Matrix2d sliding = f * ts.transpose() / l;  // f dxi per unit of du_rel
  const Eigen::Index ids[3] = {c.slave, c.master_a, c.master_b};
  // dF_i = sum_j A_ij dx_j; rows: slave, a, b; columns: slave, a, b.
  const double w_rel[3] = {1.0, -(1 - c.xi), -c.xi};  // du_rel = sum w_rel_j dx_j
  const double w_rot[3] = {0.0, -1.0, 1.0};           // dd = dx_b - dx_a
  const double w_out[3] = {1.0, -(1 - c.xi), -c.xi};  // share of dF_s
  const double w_slide[3] = {0.0, 1.0, -1.0};         // share of f dxi
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const Eigen::Matrix2d A = w_out[i] * w_rot[j] * rotation + w_slide[i] * w_rel[j] * sliding;
      for (int r = 0; r < 2; ++r)
        for (int s = 0; s < 2; ++s)
          if (A(r, s) != 0) t.emplace_back(2 * ids[i] + r, 2 * ids[j] + s, -A(r, s));
    }
}

void NodeToSegmentContact::switchState(ContactPoint& c, ContactState to) {
  if (to == ContactState::Free) c.lambda_n = c.lambda_t = 0;
  if (to == ContactState::Slip)
    c.slip_sign = c.lambda_t > 0 ? -1 : (c.lambda_t < 0 ? 1 : c.slip_sign);
  c.state = to;
  ++c.flips;
}

// eq. (12): the slave's motion relative to its contact point; the gap's rate along w, the
// tangential motion along t.
void NodeToSegmentContact::relativeMotion(ContactPoint& c, const Eigen::VectorXd& d) const {
  Eigen::Vector2d rel = d.segment<2>(2 * c.slave);
  if (c.master_a >= 0)
    rel -= (1 - c.xi) * d.segment<2>(2 * c.master_a) + c.xi * d.segment<2>(2 * c.master_b);
  c.dgap_n = c.gap_rate.dot(rel);
  c.dgap_t = c.tangent.dot(rel);
}

int NodeToSegmentContact::evaluate(const Eigen::VectorXd& d) {
  int switched = 0;
  for (auto& c : points_) {
    relativeMotion(c, d);
    c.dlambda_n = c.dlambda_t = 0;
    switched += active(c) ? switchActive(c) : switchFree(c);
  }
  statistics_.resolves += switched > 0;
  return switched;
}

// Whatever its flips: a grazing point that separates when in contact and would touch at once
// when free is switched in again, and from the third flip on it is held in contact for the
// increment (the chatter hold of switchActive, counted). Left free, its r4 shrinks
// geometrically to a zero step.
bool NodeToSegmentContact::switchFree(ContactPoint& c) {
  if (!(c.candidate && c.gap > 0 && c.gap + c.dgap_n < 0 &&
        c.gap < kImmediateTouchFraction * -c.dgap_n))
    return false;
  switchState(c, law(c).touchState());
  return true;
}

// An active point's trial force increments, and its switch due at r = 0: a point with no force
// that would pull apart separates now; a sticking point that would reach the friction cone
// within kImmediateFraction of the trial slips now (it lies on the cone up to round-off of an
// earlier landing; its r5 would be a zero step), and with numerics.slip_onset_lookahead L one
// whose r5 < L r_est (within that share of a step of the expected size) does too, its stick
// phase in the step taken as slip; a slipping point whose slip reverses sticks.
bool NodeToSegmentContact::switchActive(ContactPoint& c) {
  const bool friction = law(c).frictional();
  forceIncrements(c);
  if (c.flips >= 3) {  // chatter: hold the point in contact for this increment
    ++statistics_.chatter;
    return false;
  }
  if (raisePenalty(c)) return true;
  const double scale = std::max(std::abs(c.lambda_n), std::abs(c.dlambda_n));
  const double r5 = law(c).stickSlipFraction(c);
  if (c.lambda_n <= 1e-12 * scale && c.dlambda_n < 0) {
    switchState(c, ContactState::Free);
  } else if (friction && c.state == ContactState::Stick &&
             r5 < std::max(kImmediateFraction, slip_onset_lookahead_ * residualStepFraction())) {
    // On the cone (or a new contact with no force yet) and pushed outward: slips now, in the
    // direction of the trial's tangential force.
    switchState(c, ContactState::Slip);
    c.slip_sign = c.lambda_t + c.dlambda_t > 0 ? -1 : 1;
  } else if (friction && c.state == ContactState::Slip && c.slip_sign * c.dgap_t < 0) {
    switchState(c, ContactState::Stick);  // the slip reverses: sticks now
  } else {
    return false;
  }
  return true;
}

std::string NodeToSegmentContact::describe(const ContactPoint& c) const {
  std::ostringstream out;
  out << pair_parameters_[c.pair].slave << " point " << c.slave_local << " on "
      << pair_parameters_[c.pair].master;
  return out.str();
}

std::vector<LimitCandidate> NodeToSegmentContact::limits() const {
  std::vector<LimitCandidate> out;
  for (const auto& c : points_) {
    if (!c.candidate) continue;
    if (!active(c)) {
      if (c.gap > 0 && c.gap + c.dgap_n < 0)
        out.push_back({c.gap / -c.dgap_n, "r4", "coupler", describe(c) + " touches"});
      continue;
    }
    if (c.flips >= 3) continue;
    if (const double r = law(c).separationFraction(c); r < 1)
      out.push_back({r, "r4", "coupler", describe(c) + " separates"});
    if (const double r = law(c).stickSlipFraction(c); r < 1)
      out.push_back({r, "r5", "coupler", describe(c) + " starts to slip"});
  }
  return out;
}

void NodeToSegmentContact::commit(double r, double residual_step_fraction) {
  residual_step_fraction_ = residual_step_fraction;
  for (auto& c : points_) {
    if (active(c)) {
      law(c).land(c, r);
    } else if (c.candidate && c.gap > 0 &&
               c.gap + r * c.dgap_n <= 1e-9 * std::max(c.gap, pairs_[c.pair].length_scale)) {
      c.touching = true;
    }
  }
  countStates();
}

void NodeToSegmentContact::countStates() {
  statistics_.active = statistics_.sticking = statistics_.slipping = 0;
  for (const auto& c : points_) {
    statistics_.active += active(c);
    statistics_.sticking += c.state == ContactState::Stick;
    statistics_.slipping += c.state == ContactState::Slip;
  }
}

void NodeToSegmentContact::prepareCorrection(const InterfaceSystem& system) {
  FLEXDIE_ASSERT(set_up_, "prepareCorrection() before the first prepare()");
  const Eigen::Matrix2Xd x = system.points();
  for (auto& c : points_) {
    if (!active(c)) continue;
    project(system, x, c);
    if (!c.candidate) switchState(c, ContactState::Free);  // slid off the master's end
  }
  correcting_ = true;
}

// The correction's force increments of the active points, eq. (13) with the whole gap of the
// current geometry and no state switch inside: a point that the correction would separate or
// push onto the friction cone lands there (land), the rest waits for the next increment's r4/r5.
void NodeToSegmentContact::commitCorrection(const Eigen::VectorXd& d) {
  FLEXDIE_ASSERT(correcting_, "commitCorrection() without prepareCorrection()");
  for (auto& c : points_) {
    if (!active(c)) continue;
    relativeMotion(c, d);
    forceIncrements(c);  // the whole gap: residualStepFraction() is 1 while correcting
    law(c).land(c, 1.0);
  }
  correcting_ = false;
  countStates();
}

Eigen::VectorXd NodeToSegmentContact::pointForces(Eigen::Index points) const {
  Eigen::VectorXd f = Eigen::VectorXd::Zero(2 * points);
  for (const auto& c : points_) {
    if (!active(c)) continue;
    const Eigen::Vector2d fs = c.lambda_n * c.normal + c.lambda_t * c.tangent;
    f.segment<2>(2 * c.slave) += fs;
    if (c.master_a >= 0) {
      f.segment<2>(2 * c.master_a) -= (1 - c.xi) * fs;
      f.segment<2>(2 * c.master_b) -= c.xi * fs;
    }
  }
  return f;
}

std::vector<PairPenetration> NodeToSegmentContact::penetrations() const {
  std::vector<PairPenetration> out;
  for (std::size_t k = 0; k < pairs_.size() && k < statistics_.pair_penetration.size(); ++k)
    if (pairs_[k].thickness > 0)
      out.push_back({pairs_[k].parameters.slave, pairs_[k].parameters.master,
                     statistics_.pair_penetration[k], pairs_[k].thickness});
  return out;
}

std::map<std::string, double> NodeToSegmentContact::summary() const {
  std::map<std::string, double> s;
  // contact_force_z: the axial force of every pair with the first pair's slave and master
  // (the die on the sheet: its top face and, where declared, its wall face).
  const auto role = [](const std::string& surface) { return surface.substr(0, surface.find('.')); };
  double first_pairs = 0;
  for (std::size_t k = 0; k < pair_parameters_.size(); ++k) {
    double fz = 0;  // axial force the slaves exert on the master (full ring) [N]
    for (const auto& c : points_)
      if (c.pair == k && active(c)) fz -= (c.lambda_n * c.normal + c.lambda_t * c.tangent).y();
    s["contact_force_z." + pair_parameters_[k].slave] = fz;
    if (role(pair_parameters_[k].slave) == role(pair_parameters_[0].slave) &&
        pair_parameters_[k].master == pair_parameters_[0].master)
      first_pairs += fz;
  }
  if (!pair_parameters_.empty()) s["contact_force_z"] = first_pairs;
  s["contact.active"] = statistics_.active;
  s["contact.slipping"] = statistics_.slipping;
  s["contact.max_penetration"] = statistics_.max_penetration;
  s["contact.resolves"] = statistics_.resolves;
  s["contact.chatter"] = statistics_.chatter;
  return s;
}

void NodeToSegmentContact::saveState(StateWriter& out) const {
  // Restored and not yet prepared: the restored points are the state.
  const std::vector<ContactPoint>& points = restored_ ? *restored_ : points_;
  out.put(residual_step_fraction_);
  out.putInt(static_cast<std::int64_t>(points.size()));
  for (const ContactPoint& c : points) {
    out.putInt(static_cast<std::int64_t>(c.state));
    out.put(std::vector<double>{c.lambda_n, c.lambda_t, c.beta_n, c.beta_t, c.dgap_n, c.dgap_t,
                                c.dlambda_n, c.dlambda_t, c.xi, c.gap, c.beta_n_floor});
    out.putInt(c.slip_sign);
    out.putInt(static_cast<std::int64_t>(c.pair));
    out.putInt(c.slave_local);
    out.putInt(c.slave);
    out.putBool(c.touching);
    out.putInt(c.flips);
    out.putBool(c.candidate);
    out.putInt(c.master_a);
    out.putInt(c.master_b);
    out.put(c.normal);
    out.put(c.tangent);
  }
}

void NodeToSegmentContact::restoreState(StateReader& in) {
  residual_step_fraction_ = in.get();
  std::vector<ContactPoint> points(static_cast<std::size_t>(in.getInt()));
  for (ContactPoint& c : points) {
    c.state = static_cast<ContactState>(in.getInt());
    const std::vector<double> v = in.getDoubles();
    in.check(v.size() == 11, "a contact point of another format");
    c.lambda_n = v[0], c.lambda_t = v[1], c.beta_n = v[2], c.beta_t = v[3];
    c.dgap_n = v[4], c.dgap_t = v[5], c.dlambda_n = v[6], c.dlambda_t = v[7];
    c.xi = v[8], c.gap = v[9], c.beta_n_floor = v[10];
    c.slip_sign = int(in.getInt());
    c.pair = static_cast<std::size_t>(in.getInt());
    c.slave_local = int(in.getInt());
    c.slave = in.getInt();
    c.touching = in.getBool();
    c.flips = int(in.getInt());
    c.candidate = in.getBool();
    c.master_a = in.getInt();
    c.master_b = in.getInt();
    c.normal = in.getFixed<Eigen::Vector2d>();
    c.tangent = in.getFixed<Eigen::Vector2d>();
  }
  restored_ = std::move(points);
}

}  // namespace flexdie
