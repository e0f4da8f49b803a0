#include "die_efgm/DieModel.hpp"

#include <algorithm>
#include <chrono>
#include <limits>
#include <numbers>

#include "base/Error.hpp"
#include "die_efgm/DieMaterialFactory.hpp"
#include "die_efgm/DieNodalOutput.hpp"

namespace flexdie {

namespace {

const DieParameters& checked(const DieParameters& die) {
  if (!(die.radius > 0) || !(die.height > 0)) throw UserError("die radius and height must be > 0");
  if (!(die.boundary_penalty_factor >= 1.0))
    throw UserError("die boundary_penalty_factor must be >= 1");
  return die;
}

// V = integral of 2 pi r dA = closed integral of pi r^2 dz along the boundary, counterclockwise
// in (r, z) (Green), exact on the polygon through the points.
double polygonVolume(const std::vector<Eigen::Vector2d>& ring) {
  double v = 0;
  for (size_t i = 0; i < ring.size(); ++i) {
    const Eigen::Vector2d &a = ring[i], &b = ring[(i + 1) % ring.size()];
    v += (b(1) - a(1)) * (a(0) * a(0) + a(0) * b(0) + b(0) * b(0));
  }
  return std::numbers::pi * v / 3;
}

}  // namespace

DieModel::DieModel(const DieParameters& die, const SceneParameters& scene)
    : parameters_(checked(die)), write_vtk_(scene.output.vtk) {
  const RectangleDomain domain{0.0, parameters_.radius, 0.0, parameters_.height};
  body_ = std::make_unique<EfgSolidBody>(domain, parameters_.nodes_radial, parameters_.nodes_axial,
                                         parameters_.meshfree, parameters_.perturbation,
                                         makeDieMaterialLaw(parameters_.material));
  const double factor = parameters_.boundary_penalty_factor;
  if (parameters_.symmetry_axis) axis_ = body_->addPenalty(DomainSide::Inner, 0, factor);
  if (parameters_.container_wall) wall_ = body_->addPenalty(DomainSide::Outer, 0, factor);
  if (parameters_.piston) piston_ = body_->addPenalty(DomainSide::Bottom, 1, factor);
  // Interface points: the top-face nodes, then the wall-face nodes less than wall_surface_depth
  // below the top corner, from the top down.
  std::vector<int> interface_nodes = body_->cloud().sideNodes(DomainSide::Top);
  top_points_ = Eigen::Index(interface_nodes.size());
  if (parameters_.wall_surface_depth > 0) {
    std::vector<int> wall = body_->cloud().sideNodes(DomainSide::Outer);
    std::sort(wall.begin(), wall.end(), [&](int a, int b) {
      return body_->cloud().position(a)(1) > body_->cloud().position(b)(1);
    });
    for (int n : wall) {
      const double depth = parameters_.height - body_->cloud().position(n)(1);
      if (depth > 1e-12 * parameters_.height && depth < parameters_.wall_surface_depth)
        interface_nodes.push_back(n);
    }
  }
  interface_reference_.resize(2, Eigen::Index(interface_nodes.size()));
  for (size_t p = 0; p < interface_nodes.size(); ++p) {
    interface_reference_.col(Eigen::Index(p)) = body_->cloud().position(interface_nodes[p]);
    interface_shapes_.push_back(
        body_->shapeFunctions().evaluate(interface_reference_.col(Eigen::Index(p)), false,
                                         "die interface point " + std::to_string(p)));
  }
  Gm_ = body_->displacementMap(interface_shapes_);
  condensation_ = std::make_unique<DieCondensation>(Gm_);
  lambda_ = Eigen::VectorXd::Zero(Gm_.rows());
  internal_force_ = body_->internalForce();
  setUpBoundaryRing();
}

DieModel::~DieModel() = default;

InterfaceGeometry DieModel::interfaceGeometry() const {
  InterfaceGeometry g;
  const Eigen::Index m = interface_reference_.cols();
  const Eigen::VectorXd d = Gm_ * body_->nodalParameters();
  g.points = interface_reference_ + d.reshaped(2, m);
  g.G.resize(2 * m, 2 * m);
  g.G.setIdentity();
  Surface top{"top", {}, +1, 0.0};    // a bulk body: thickness 0
  Surface wall{"wall", {}, +1, 0.0};  // from the top down: the outward normal is +r
  for (Eigen::Index p = 0; p < m; ++p) {
    const bool on_top = p < top_points_;
    (on_top ? top : wall).points.push_back(int(p));
    const std::string name =
        (on_top ? "top point " : "wall point ") + std::to_string(on_top ? p : p - top_points_);
    g.dof_names.push_back(name + " u_r");
    g.dof_names.push_back(name + " u_z");
  }
  g.surfaces.push_back(top);
  // Declared whenever asked for, even without a node that shallow (a coarse cloud), so that the
  // scene's contact pair stays valid.
  if (parameters_.wall_surface_depth > 0) g.surfaces.push_back(wall);
  return g;
}

Eigen::VectorXd DieModel::outOfBalance() const {
  return body_->penaltyForce({}) + Gm_.transpose() * lambda_ - internal_force_;
}

// |R| / max(|f_ext|, |f_int|) of the current state, f_ext the supports' penalty forces and the
// interface forces, the contact's totals where there is contact (docs/protocol.md,
// "residual_norm").
double DieModel::outOfBalanceNorm() const {
  const Eigen::VectorXd f_ext =
      body_->penaltyForce({}) +
      Gm_.transpose() * (contact_lambda_.size() ? contact_lambda_ : lambda_);
  const double scale = std::max(f_ext.norm(), internal_force_.norm());
  return scale > 0 ? (f_ext - internal_force_).norm() / scale : 0.0;
}

CondensedSystem DieModel::condense(const IncrementLoad& load) {
  increment_ = load.increment;
  stroke_increment_ = parameters_.piston ? load.stroke_increment : 0.0;
  std::vector<double> target_increments(3, 0.0);  // axis, wall, piston (at most)
  if (piston_ >= 0) target_increments[piston_] = stroke_increment_;
  // The trial: the stroke's rate term plus the out-of-balance force of the committed state
  // (residual-force correction), divided by the step fraction the coupler sizes it for.
  f_ = body_->penaltyForce(target_increments) - body_->penaltyForce({}) +
       outOfBalance() / load.residual_step_fraction;
  // die { tangent_reuse }: the last new tangent again, but not before the first one, nor while
  // the tangent is indefinite (factorised by LDL^T or LU: a new one every increment then).
  // Condensed again for the same increment (the coupler undid an equilibrium iteration after
  // the die had condensed this increment ahead), the same plan as the first time.
  if (load.increment != planned_increment_) {
    planned_increment_ = load.increment;
    plan_.tangent_age = tangent_age_;
    plan_.indefinite = condensation_->indefinite();
    plan_.reuse = tangent_age_ < parameters_.tangent_reuse && condensation_->condensed() &&
                  condensation_->symmetry() == Symmetry::SymmetricPositiveDefinite;
    plan_.shift = plan_.reuse ? Eigen::VectorXd()  // for a new tangent
                              : condensation_->interfaceShift(parameters_.interface_shift);
  }
  tangent_age_ = plan_.tangent_age;
  condensation_->setIndefinite(plan_.indefinite);
  if (plan_.reuse) {
    ++tangent_age_;
    condensation_->solve(f_);  // the last tangent's K', S and D, this increment's f
    return condensedSystem(0.0);
  }
  tangent_age_ = 0;
  // A new tangent K, with the springs D of plan_ (DieCondensation).
  const auto assembly_start = std::chrono::steady_clock::now();
  condensation_->setTangent(body_->assembleTangent(increment_), plan_.shift);
  const double assembly_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - assembly_start).count();
  condensation_->condense(f_, increment_, "die stiffness, increment " + std::to_string(increment_));
  return condensedSystem(assembly_seconds);
}

// S and g = S' Gm K'^-1 f, sent to the coupler; recover() may follow.
CondensedSystem DieModel::condensedSystem(double assembly_seconds) {
  CondensedSystem system;
  system.S = condensation_->S();
  system.g = condensation_->g();
  system.geometry = interfaceGeometry();
  system.symmetric = true;
  system.assembly_seconds = assembly_seconds;
  condensed_ = true;
  recovered_ = false;
  return system;
}

Recovery DieModel::recover(const Eigen::VectorXd& interface_increment) {
  FLEXDIE_ASSERT(condensed_, "die recover() before condense()");
  if (interface_increment.size() != condensation_->interfaceSize())
    throw UserError("die: interface increment has " + std::to_string(interface_increment.size()) +
                    " entries, expected " + std::to_string(condensation_->interfaceSize()));
  condensation_->recover(interface_increment, du_, dlambda_);
  recovered_ = true;
  const StrainIncrementMeasure measure =
      body_->measureIncrement(du_, parameters_.strain_increment_cell_mean);
  last_strain_increment_ = measure.largest;
  Recovery recovery;
  StepLimit r2;
  r2.kind = "r2";
  r2.value = measure.largest > 0 ? parameters_.strain_increment_limit / measure.largest : 1e30;
  if (measure.point >= 0) {
    const MaterialPoint& p = body_->points()[measure.point];
    r2.where = body_->nodalIntegration()
                   ? "die node " + std::to_string(measure.point) + " (its nodal integration point)"
                   : "die material point " + std::to_string(measure.point) + " (cell " +
                         std::to_string(p.cell) + ")";
    r2.location = p.X + body_->displacementAt(p.shape);
  }
  recovery.limits.push_back(r2);
  recovery.quantity_increments["stroke"] = stroke_increment_;
  return recovery;
}

Summary DieModel::commit(double r_min) {
  FLEXDIE_ASSERT(recovered_, "die commit() before recover()");
  if (!(r_min > 0 && r_min <= 1.0))
    throw UserError("die: commit fraction r_min must lie in (0, 1], got " + std::to_string(r_min));
  body_->commitIncrement(r_min * du_, increment_);
  before_correction_.reset();
  if (piston_ >= 0) body_->penalty(piston_).target += r_min * stroke_increment_;
  stroke_ += r_min * stroke_increment_;
  lambda_ += r_min * dlambda_;
  internal_force_ = body_->internalForce();
  condensed_ = recovered_ = false;
  planned_increment_ = 0;  // the next condense() plans anew (TangentPlan: only a redo repeats)
  return summary();
}

CorrectionSystem DieModel::condenseCorrection() {
  CorrectionSystem c;
  f_ = outOfBalance();
  c.residual_norm = outOfBalanceNorm();
  condensation_->solve(f_);
  c.g = condensation_->g();
  c.geometry = interfaceGeometry();
  recovered_ = false;
  return c;
}

void DieModel::applyCorrection(const Eigen::VectorXd& d) {
  if (d.size() != condensation_->interfaceSize())
    throw UserError("die: interface correction has " + std::to_string(d.size()) +
                    " entries, expected " + std::to_string(condensation_->interfaceSize()));
  if (!before_correction_)  // the committed trial's state
    before_correction_ = Saved{body_->state(), lambda_, contact_lambda_, internal_force_};
  condensation_->recover(d, du_, dlambda_);
  // A correction larger than an admissible step (r2) is a diverging iteration.
  const StrainIncrementMeasure measure =
      body_->measureIncrement(du_, parameters_.strain_increment_cell_mean);
  if (measure.largest > parameters_.strain_increment_limit)
    throw NumericalBreakdown("die: correction beyond the r2 limit (strain increment " +
                             std::to_string(measure.largest) + " at die point " +
                             std::to_string(measure.point) + ")");
  body_->commitIncrement(du_, increment_);
  lambda_ += dlambda_;
  internal_force_ = body_->internalForce();
}

void DieModel::revertCorrection() {
  if (!before_correction_) return;  // at the committed trial's state already
  body_->restore(before_correction_->body);
  lambda_ = before_correction_->lambda;
  contact_lambda_ = before_correction_->contact_lambda;
  internal_force_ = before_correction_->internal_force;
  before_correction_.reset();
}

// The coupler's total contact forces on the interface points, for the residual norm and the
// summary: the die's own equilibrium keeps the forces it was given (lambda_), whose lag behind
// the contact the coupler corrects.
void DieModel::setContactForces(const Eigen::VectorXd& point_forces) {
  if (point_forces.size() != lambda_.size())
    throw UserError("die: " + std::to_string(point_forces.size()) +
                    " contact force components for " + std::to_string(lambda_.size() / 2) +
                    " interface points");
  if (!point_forces.allFinite())
    throw NumericalBreakdown("die: non-finite (NaN) contact forces after increment " +
                             std::to_string(increment_));
  contact_lambda_ = point_forces;
}

double DieModel::pistonForce() const {
  return piston_ >= 0 ? body_->penaltyReaction(piston_) : 0.0;
}

// The boundary nodes counterclockwise (bottom, outer wall, top, axis) with their shape values,
// once: the volume is then one sum per summary.
void DieModel::setUpBoundaryRing() {
  const NodeCloud& cloud = body_->cloud();
  auto add = [&](DomainSide side, bool reverse) {
    std::vector<int> nodes = cloud.sideNodes(side);
    const int axis = (side == DomainSide::Bottom || side == DomainSide::Top) ? 0 : 1;
    std::sort(nodes.begin(), nodes.end(),
              [&](int a, int b) { return cloud.position(a)(axis) < cloud.position(b)(axis); });
    if (reverse) std::reverse(nodes.begin(), nodes.end());
    for (int n : nodes) {
      boundary_reference_.push_back(cloud.position(n));
      boundary_shapes_.push_back(
          body_->shapeFunctions().evaluate(cloud.position(n), false, "die boundary point"));
    }
  };
  add(DomainSide::Bottom, false);
  add(DomainSide::Outer, false);
  add(DomainSide::Top, true);
  add(DomainSide::Inner, true);
  boundary_volume0_ = polygonVolume(boundary_reference_);
}

double DieModel::boundaryVolume() const {
  std::vector<Eigen::Vector2d> ring(boundary_reference_.size());
  for (size_t i = 0; i < ring.size(); ++i)
    ring[i] = boundary_reference_[i] + body_->displacementAt(boundary_shapes_[i]);
  return polygonVolume(ring);
}

Summary DieModel::summary() const {
  Summary s;
  s["stroke"] = stroke_;
  s["piston_force"] = pistonForce();
  s["residual_norm"] = outOfBalanceNorm();
  const Eigen::VectorXd& top = contact_lambda_.size() ? contact_lambda_ : lambda_;
  s["die_top_force_z"] = -top(Eigen::seq(1, Eigen::last, 2)).sum();  // all interface points
  s["die_strain_increment"] = last_strain_increment_;
  // The smallest det F, and the volume-weighted mean pressure -tr(sigma)/3 to set against the
  // volume change of the deformed boundary (the bulk law: dV/V0 ~ -p / K).
  double min_j = std::numeric_limits<double>::infinity(), pressure = 0, volume = 0;
  for (const MaterialPoint& p : body_->points()) {
    const double J = p.F.determinant();
    min_j = std::min(min_j, J);
    pressure += -p.sigma.trace() / 3 * J * p.weight;
    volume += J * p.weight;
  }
  s["die_min_jacobian"] = min_j;
  // Crushed locally (a stagnation corner): its strain increment per trial grows without bound,
  // the likely cause of an r_min breakdown (docs/protocol.md, "Summary keys": diagnosis.*).
  constexpr double kCrushedJacobian = 0.25;
  if (min_j < kCrushedJacobian)
    s["diagnosis.the die is crushed locally, its smallest det F < 0.25"] = min_j;
  s["die_indefinite_tangent"] = condensation_->indefinite() ? 1.0 : 0.0;
  s["die_mean_pressure"] = pressure / volume;
  s["die_volume_change"] = boundaryVolume() / boundary_volume0_ - 1;
  return s;
}

// <folder>/die_<tag>.csv and die_<tag>.vtp (ParaView): per node its reference and current
// position, physical displacement, the stress and equivalent strain of its nearest integration
// point (with nodal integration: its own point's strain and the recovered stress,
// EfgSolidBody::recoveredStress).
void DieModel::writeOutput(const OutputRequest& request) {
  writeDieNodalOutput(*body_, request.folder, request.tag, write_vtk_);
}

// The body's committed state, the piston's target, the interface forces, the reused tangent with
// its age and plan (tangent_reuse: a restored run reuses the same K' as an uninterrupted one).
void DieModel::saveState(StateWriter& out) const {
  const EfgSolidBody::State body = body_->state();
  out.put(body.u);
  out.put(body.stabilization_force);
  out.putInt(static_cast<std::int64_t>(body.F.size()));
  for (std::size_t q = 0; q < body.F.size(); ++q) {
    out.put(body.F[q]);
    out.put(body.sigma[q]);
    out.put(body.equivalent_strain[q]);
  }
  out.put(piston_ >= 0 ? body_->penalty(piston_).target : 0.0);
  out.put(lambda_);
  out.put(contact_lambda_);
  out.put(stroke_);
  out.putInt(increment_);
  out.put(internal_force_);
  out.put(last_strain_increment_);
  out.putInt(tangent_age_);
  out.putInt(planned_increment_);
  out.putInt(plan_.tangent_age);
  out.putBool(plan_.indefinite);
  out.putBool(plan_.reuse);
  out.put(plan_.shift);
  condensation_->saveState(out);
}

void DieModel::restoreState(StateReader& in) {
  EfgSolidBody::State body;
  body.u = in.getVector();
  body.stabilization_force = in.getVector();
  const std::int64_t points = in.getInt();
  in.check(points == static_cast<std::int64_t>(body_->points().size()) &&
               body.u.size() == body_->nodalParameters().size(),
           "a die of another number of nodes or material points");
  for (std::int64_t q = 0; q < points; ++q) {
    body.F.push_back(in.getFixed<Eigen::Matrix3d>());
    body.sigma.push_back(in.getFixed<Eigen::Matrix3d>());
    body.equivalent_strain.push_back(in.get());
  }
  body_->restore(body);
  const double piston_target = in.get();
  if (piston_ >= 0) body_->penalty(piston_).target = piston_target;
  lambda_ = in.getVector();
  contact_lambda_ = in.getVector();
  stroke_ = in.get();
  increment_ = in.getInt();
  internal_force_ = in.getVector();
  last_strain_increment_ = in.get();
  tangent_age_ = int(in.getInt());
  planned_increment_ = in.getInt();
  plan_.tangent_age = int(in.getInt());
  plan_.indefinite = in.getBool();
  plan_.reuse = in.getBool();
  plan_.shift = in.getVector();
  condensation_->restoreState(in);
  condensed_ = recovered_ = false;
  before_correction_.reset();
}

}  // namespace flexdie
