#include "sheet_fem/SheetBody.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "base/Error.hpp"
#include "sheet_fem/FollowerPressureLoad.hpp"

namespace flexdie {

namespace {

void validate(const SheetParameters& p) {
  if (!(p.blank_radius > 0)) throw UserError("sheet blank_radius must be > 0");
  if (!(p.thickness > 0) || !(p.thickness < p.blank_radius))
    throw UserError("sheet thickness must lie in (0, blank_radius), got " +
                    std::to_string(p.thickness));
  if (p.elements < 1) throw UserError("sheet elements must be >= 1");
  if (p.thickness_points < 5 || p.thickness_points > 15)
    throw UserError("sheet thickness_points must lie in [5, 15], got " +
                    std::to_string(p.thickness_points));
  if (!(p.strain_increment_limit > 0) || !(p.rotation_increment_limit_deg > 0))
    throw UserError("sheet step limits must be > 0");
  for (const auto& d : p.prescribed)
    if (d.node < 0 || d.node > p.elements || d.dof < 0 || d.dof > 2)
      throw UserError("sheet prescribed displacement: node " + std::to_string(d.node) + " / dof " +
                      std::to_string(d.dof) + " out of range");
}

std::string place(int element, int point) {
  return "element " + std::to_string(element) + ", thickness point " + std::to_string(point);
}

}  // namespace

SheetBody::SheetBody(const SheetParameters& parameters)
    : p_((validate(parameters), parameters)),
      material_(parameters.material),
      rule_(parameters.thickness_points) {
  const int ne = p_.elements;
  nodes_.resize(ne + 1);
  for (int i = 0; i <= ne; ++i) {
    nodes_[i].x0 = {p_.blank_radius * i / ne, p_.mid_surface_z};
    nodes_[i].x = nodes_[i].x0;
    nodes_[i].alpha = 0.5 * std::numbers::pi;
    nodes_[i].thickness = p_.thickness;
  }
  elements_.resize(ne);
  for (int e = 0; e < ne; ++e) {
    SheetElement& el = elements_[e];
    el.thickness = el.thickness0 = p_.thickness;
    el.length0 = (nodes_[e + 1].x0 - nodes_[e].x0).norm();
    el.radius0 = 0.5 * (nodes_[e].x0(0) + nodes_[e + 1].x0(0));
    el.points.assign(p_.thickness_points, MaterialPointState{});
  }
}

ShellElementGeometry SheetBody::geometry(int e) const {
  return {nodes_[e].x, nodes_[e + 1].x, nodes_[e].alpha, nodes_[e + 1].alpha,
          elements_[e].thickness};
}

double SheetBody::zeta(int e, int k) const {
  return 0.5 * elements_[e].thickness * rule_.points[k];
}

double SheetBody::zetaWeight(int e, int k) const {
  return 0.5 * elements_[e].thickness * rule_.weights[k];
}

Eigen::Matrix<double, 6, 1> SheetBody::elementDofs(const Eigen::VectorXd& q, int e) const {
  return q.segment<6>(kDofsPerNode * e);
}

// A point within this fraction of its yield stress counts as plastic: an r1 landing puts a point
// on the surface, but the corotational and thickness updates of the commit move it by round-off
// of the step (~1e-6 sigma_y), which must not give a zero-length r1 step in the next increment.
constexpr double kYieldTolerance = 1e-4;

void SheetBody::classifyPoints() {
  for (SheetElement& el : elements_)
    for (MaterialPointState& s : el.points)
      s.plastic = material_.onYieldSurface(s, kYieldTolerance) && s.stress.squaredNorm() > 0;
}

void SheetBody::assembleInternal(Triplets* K, Eigen::VectorXd* f) const {
  if (f) f->setZero(dofCount());
  for (int e = 0; e < elementCount(); ++e) {
    Matrix6d Ke;
    const Vector6d fe = elementInternal(e, K ? &Ke : nullptr);
    const int o = kDofsPerNode * e;
    if (f) f->segment<6>(o) += fe;
    if (K)
      for (int a = 0; a < 6; ++a)
        for (int b = 0; b < 6; ++b) K->emplace_back(o + a, o + b, Ke(a, b));
  }
}

// f_e = sum_k B_k^T sigma_k dV_k with dV_k = 2 pi r(zeta_k) l(zeta_k) (t/2) w_k and
// zeta_k = zeta^_k t/2. Its consistent tangent along the update of advance():
//   d sigma_k = D_k B_k dq                          -> B^T D B dV        (eq. (10))
//   d B_k at fixed zeta (initial stress)            -> sum_c sigma_c H_c dV
//   d ln(r l) at zeta_k = (B_s + B_theta)_k dq      -> (B^T sigma dV) (B_s + B_theta)^T
//   d ln t = sum_k w_k/2 d eps_nn,k (thinning; it scales dV and the lever arms zeta_k)
//                                                   -> (d f_e / d ln t) (d ln t / d q)^T
// The last two make K non-symmetric; without them the static-explicit residual grows like the
// step instead of its square once the sheet is plastic (the moduli of eq. (10) are then of the
// order of the stress).
Vector6d SheetBody::elementInternal(int e, Matrix6d* K) const {
  const ShellElementGeometry g = geometry(e);
  const double t = elements_[e].thickness;
  const double nu = material_.poissonsRatio(), E = material_.youngsModulus();
  Vector6d fe = Vector6d::Zero(), df_dlnt = Vector6d::Zero(), dlnt_dq = Vector6d::Zero();
  if (K) K->setZero();
  for (int k = 0; k < p_.thickness_points; ++k) {
    const double z = zeta(e, k);
    const ShellPointKinematics pk = MindlinShellElement::evaluate(g, z, p_.axisymmetric);
    const MaterialPointState& s = elements_[e].points[k];
    const double dV = pk.volume_factor * zetaWeight(e, k);
    const Vector6d fk = pk.B.transpose() * s.stress * dV;
    fe += fk;
    if (!K) continue;
    const Eigen::Matrix3d D = material_.tangent(s);
    *K += pk.B.transpose() * D * pk.B * dV;
    for (int c = 0; c < 3; ++c) *K += s.stress(c) * pk.hessian[c] * dV;
    const Vector6d dln_rl = (pk.B.row(0) + pk.B.row(1)).transpose();  // row 1 is 0 in plane strain
    *K += fk * dln_rl.transpose();
    // d f_k / d ln t: dV is proportional to t, and zeta_k = zeta^_k t/2 moves B and r l.
    const double h = 1e-6 * t;
    const ShellPointKinematics kp = MindlinShellElement::evaluate(g, z + h, p_.axisymmetric);
    const ShellPointKinematics km = MindlinShellElement::evaluate(g, z - h, p_.axisymmetric);
    const StrainOperator dB = (kp.B - km.B) / (2 * h);
    const double dln_vf = std::log(kp.volume_factor / km.volume_factor) / (2 * h);
    df_dlnt += fk + (dB.transpose() * s.stress * dV + fk * dln_vf) * z;
    // d ln t / d q = sum_k w_k/2 [-(B_s + B_theta) + (1 - 2 nu)/E (e_s + e_theta)^T D B].
    const Eigen::RowVector3d in_plane(1, 1, 0);
    dlnt_dq +=
        0.5 * rule_.weights[k] * (-dln_rl + (1 - 2 * nu) / E * (in_plane * D * pk.B).transpose());
  }
  if (K) *K += df_dlnt * dlnt_dq.transpose();
  return fe;
}

void SheetBody::assemblePressure(Triplets* K, Eigen::VectorXd* f) const {
  if (f) f->setZero(dofCount());
  for (int e = 0; e < elementCount(); ++e) {
    const PressureLoadContribution c = FollowerPressureLoad::evaluate(
        geometry(e), nodes_[e].thickness, nodes_[e + 1].thickness, p_.axisymmetric);
    const int o = kDofsPerNode * e;
    if (f) f->segment<6>(o) += c.force;
    if (K)
      for (int a = 0; a < 6; ++a)
        for (int b = 0; b < 6; ++b) K->emplace_back(o + a, o + b, c.stiffness(a, b));
  }
}

std::vector<StepLimit> SheetBody::stepLimits(const Eigen::VectorXd& dq) const {
  const double inf = std::numeric_limits<double>::infinity();
  StepLimit r1{inf, "r1", "no elastic point reaches yield", {0, 0}};
  double max_strain = 0, max_rotation = 0;
  std::string strain_where = "nowhere", rotation_where = "nowhere";
  Eigen::Vector2d strain_at = Eigen::Vector2d::Zero(), rotation_at = Eigen::Vector2d::Zero();
  for (int e = 0; e < elementCount(); ++e) {
    const ShellElementGeometry g = geometry(e);
    const Vector6d qe = elementDofs(dq, e);
    const Eigen::Vector2d centre = 0.5 * (g.x1 + g.x2);
    for (int k = 0; k < p_.thickness_points; ++k) {
      const ShellPointKinematics pk = MindlinShellElement::evaluate(g, zeta(e, k), p_.axisymmetric);
      const Eigen::Vector3d de = pk.B * qe;
      const MaterialPointState& s = elements_[e].points[k];
      const double eq = equivalentStrainIncrement(de);
      if (eq > max_strain) {
        max_strain = eq;
        strain_where = place(e, k);
        strain_at = centre;
      }
      if (!s.plastic) {
        const double r = std::max(p_.yield_step_floor,
                                  material_.yieldFraction(s, material_.elasticMatrix() * de));
        if (r < r1.value) r1 = {r, "r1", place(e, k), centre};
      }
    }
    // Rotation of the chord (linearised) and of the two directors.
    const Eigen::Vector2d c = g.x2 - g.x1;
    const Eigen::Vector2d du = qe.segment<2>(3) - qe.segment<2>(0);
    const double chord = (c(0) * du(1) - c(1) * du(0)) / c.squaredNorm();
    for (double rot : {chord, qe(2), qe(5)}) {
      if (std::abs(rot) > max_rotation) {
        max_rotation = std::abs(rot);
        rotation_where = "element " + std::to_string(e);
        rotation_at = centre;
      }
    }
  }
  const double rot_limit = p_.rotation_increment_limit_deg * std::numbers::pi / 180;
  std::vector<StepLimit> limits;
  if (std::isfinite(r1.value)) limits.push_back(r1);
  limits.push_back({max_strain > 0 ? p_.strain_increment_limit / max_strain : inf, "r2",
                    strain_where, strain_at});
  limits.push_back(
      {max_rotation > 0 ? rot_limit / max_rotation : inf, "r3", rotation_where, rotation_at});
  return limits;
}

void SheetBody::advance(const Eigen::VectorXd& dq, long increment) {
  FLEXDIE_ASSERT(dq.size() == dofCount(), "sheet increment of the wrong size");
  for (int i = 0; i < nodeCount(); ++i)
    if (!dq.segment<3>(kDofsPerNode * i).allFinite())
      throw NumericalBreakdown("sheet: non-finite (NaN) displacement increment at node " +
                               std::to_string(i) + " (element " +
                               std::to_string(std::max(0, i - 1)) + "), increment " +
                               std::to_string(increment));
  std::vector<SheetNode> next = nodes_;
  for (int i = 0; i < nodeCount(); ++i) {
    next[i].x += dq.segment<2>(kDofsPerNode * i);
    next[i].alpha += dq(kDofsPerNode * i + 2);
  }
  for (int e = 0; e < elementCount(); ++e) {
    const ShellElementGeometry before = geometry(e);
    ShellElementGeometry after = before;
    after.x1 = next[e].x;
    after.x2 = next[e + 1].x;
    after.alpha1 = next[e].alpha;
    after.alpha2 = next[e + 1].alpha;
    const std::string bad =
        MindlinShellElement::inadmissibility(after, 0.5 * before.thickness, p_.axisymmetric);
    if (!bad.empty())
      throw NumericalBreakdown("sheet: element " + std::to_string(e) + ", increment " +
                               std::to_string(increment) + ": " + bad);
    double thickness_strain = 0;
    SheetElement& el = elements_[e];
    for (int k = 0; k < p_.thickness_points; ++k) {
      const double z = zeta(e, k);
      const Eigen::Vector3d de =
          MindlinShellElement::strainIncrement(before, after, z, p_.axisymmetric);
      const MaterialPointUpdate u = material_.update(el.points[k], de);
      el.points[k] = u.state;
      thickness_strain += 0.5 * rule_.weights[k] * u.thickness_strain_increment;
    }
    el.thickness *= std::exp(thickness_strain);
  }
  nodes_ = std::move(next);
  updateNodalThickness();
  checkAdmissible(increment);
}

void SheetBody::saveState(StateWriter& out) const {
  out.putInt(nodeCount());
  for (const SheetNode& n : nodes_) {
    out.put(n.x);
    out.put(n.alpha);
    out.put(n.thickness);
  }
  out.putInt(elementCount());
  for (const SheetElement& e : elements_) {
    out.put(e.thickness);
    out.putInt(static_cast<std::int64_t>(e.points.size()));
    for (const MaterialPointState& q : e.points) {
      out.put(q.stress);
      out.put(q.epsp);
      out.putBool(q.plastic);
    }
  }
}

void SheetBody::restoreState(StateReader& in) {
  in.check(in.getInt() == nodeCount(), "a sheet of another number of nodes");
  for (SheetNode& n : nodes_) {
    n.x = in.getFixed<Eigen::Vector2d>();
    n.alpha = in.get();
    n.thickness = in.get();
  }
  in.check(in.getInt() == elementCount(), "a sheet of another number of elements");
  for (SheetElement& e : elements_) {
    e.thickness = in.get();
    in.check(in.getInt() == static_cast<std::int64_t>(e.points.size()),
             "a sheet of another number of thickness points");
    for (MaterialPointState& q : e.points) {
      q.stress = in.getFixed<Eigen::Vector3d>();
      q.epsp = in.get();
      q.plastic = in.getBool();
    }
  }
}

void SheetBody::updateNodalThickness() {
  const int ne = elementCount();
  for (int i = 0; i <= ne; ++i) {
    if (i == 0)
      nodes_[i].thickness = elements_[0].thickness;
    else if (i == ne)
      nodes_[i].thickness = elements_[ne - 1].thickness;
    else
      nodes_[i].thickness = 0.5 * (elements_[i - 1].thickness + elements_[i].thickness);
  }
}

void SheetBody::checkAdmissible(long increment) const {
  for (int e = 0; e < elementCount(); ++e) {
    const ShellElementGeometry g = geometry(e);
    std::string bad = MindlinShellElement::inadmissibility(g, 0.5 * g.thickness, p_.axisymmetric);
    for (int k = 0; bad.empty() && k < p_.thickness_points; ++k) {
      const MaterialPointState& s = elements_[e].points[k];
      if (!s.stress.allFinite() || !std::isfinite(s.epsp))
        bad = "non-finite (NaN) stress at thickness point " + std::to_string(k);
    }
    if (!bad.empty())
      throw NumericalBreakdown("sheet: element " + std::to_string(e) + ", increment " +
                               std::to_string(increment) + ": " + bad);
  }
}

double SheetBody::maxYieldViolation() const {
  double worst = 0;
  for (const SheetElement& el : elements_)
    for (const MaterialPointState& s : el.points)
      if (s.plastic)
        worst = std::max(worst, std::abs(material_.yieldFunction(s)) /
                                    material_.hardening().yieldStress(s.epsp));
  return worst;
}

int SheetBody::plasticPointCount() const {
  int n = 0;
  for (const SheetElement& el : elements_)
    for (const MaterialPointState& s : el.points) n += s.plastic ? 1 : 0;
  return n;
}

double SheetBody::maxEquivalentPlasticStrain() const {
  double m = 0;
  for (const SheetElement& el : elements_)
    for (const MaterialPointState& s : el.points) m = std::max(m, s.epsp);
  return m;
}

double SheetBody::meridionalStrain(int i) const {
  auto elementStrain = [&](int e) {
    return std::log((nodes_[e + 1].x - nodes_[e].x).norm() / elements_[e].length0);
  };
  if (i == 0) return elementStrain(0);
  if (i == elementCount()) return elementStrain(i - 1);
  return 0.5 * (elementStrain(i - 1) + elementStrain(i));
}

double SheetBody::circumferentialStrain(int i) const {
  if (!p_.axisymmetric) return 0;
  if (nodes_[i].x0(0) > 0) return std::log(nodes_[i].x(0) / nodes_[i].x0(0));
  const double r = 0.5 * (nodes_[0].x(0) + nodes_[1].x(0));
  return std::log(r / elements_[0].radius0);
}

double SheetBody::thicknessStrain(int i) const {
  return std::log(nodes_[i].thickness / p_.thickness);
}

}  // namespace flexdie
