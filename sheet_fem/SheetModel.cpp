#include "sheet_fem/SheetModel.hpp"

#include "base/VtkPolyData.hpp"

#include <chrono>
#include <numbers>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "base/Error.hpp"

namespace flexdie {

namespace {

constexpr int kDofs = SheetBody::kDofsPerNode;
const char* const kDofLabel[kDofs] = {"u_r", "u_z", "rotation"};

FollowerPressureControl controlOf(const SheetParameters& sheet, const SceneParameters& scene) {
  const FollowerPressureControl own = sheet.pressure_control;
  if (own != FollowerPressureControl::None) return own;
  if (scene.loading.control == LoadControl::Pressure) return FollowerPressureControl::Pressure;
  if (scene.loading.control == LoadControl::PoleRise) return FollowerPressureControl::PoleRise;
  return FollowerPressureControl::None;
}

std::string formatNumber(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.10g", v);
  return buffer;
}

}  // namespace

SheetModel::SheetModel(const SheetParameters& sheet, const SceneParameters& scene)
    : p_(sheet), body_(p_), control_(controlOf(sheet, scene)), write_vtk_(scene.output.vtk) {
  interface_force_ = Eigen::VectorXd::Zero(body_.dofCount());
  buildDofMap();
}

void SheetModel::buildDofMap() {
  const int n = body_.nodeCount(), last = n - 1;
  enum : int { kFree = 0, kFixed = -1, kPrescribed = -2 };
  std::vector<int> kind(body_.dofCount(), kFree);
  if (p_.symmetry_axis) kind[0] = kind[2] = kFixed;
  if (p_.clamped_edge)
    kind[kDofs * last] = kind[kDofs * last + 1] = kind[kDofs * last + 2] = kFixed;
  for (const auto& d : p_.prescribed) kind[kDofs * d.node + d.dof] = kPrescribed;
  unknown_of_dof_.assign(body_.dofCount(), -1);
  dof_of_unknown_.clear();
  for (int dof = 0; dof < body_.dofCount(); ++dof)
    if (kind[dof] == kFree) {
      unknown_of_dof_[dof] = static_cast<int>(dof_of_unknown_.size());
      dof_of_unknown_.push_back(dof);
    }
  if (control_ == FollowerPressureControl::PoleRise) {
    if (unknown_of_dof_[1] < 0)
      throw UserError("sheet: pole-rise control needs the pole's u_z free (not prescribed)");
    pressure_unknown_ = static_cast<int>(dof_of_unknown_.size());
  }
  contact_nodes_.clear();
  interface_unknowns_.clear();
  if (p_.bottom_face_contact || p_.top_face_contact)
    for (int i = 0; i < n; ++i) {
      contact_nodes_.push_back(i);
      for (int c = 0; c < kDofs; ++c) {
        const int dof = kDofs * i + c;
        // Under pole-rise control the pole's u_z is the control (its equation is bordered by
        // dp), so it stays interior: the interior block would be singular otherwise.
        if (unknown_of_dof_[dof] >= 0 && !(pressure_unknown_ >= 0 && dof == 1))
          interface_unknowns_.push_back(unknown_of_dof_[dof]);
      }
    }
}

double SheetModel::poleRise() const {
  return body_.nodes()[0].x(1) - body_.nodes()[0].x0(1);
}

InterfaceGeometry SheetModel::interfaceGeometry() const {
  InterfaceGeometry geo;
  std::vector<int> column(dof_of_unknown_.size() + 1, -1);
  for (size_t j = 0; j < interface_unknowns_.size(); ++j) {
    column[interface_unknowns_[j]] = static_cast<int>(j);
    const int dof = dof_of_unknown_[interface_unknowns_[j]];
    geo.dof_names.push_back("node " + std::to_string(dof / kDofs) + " " + kDofLabel[dof % kDofs]);
  }
  std::vector<std::pair<std::string, int>> faces;  // name, side (-1 bottom, +1 top)
  if (p_.bottom_face_contact) faces.emplace_back("bottom", -1);
  if (p_.top_face_contact) faces.emplace_back("top", +1);
  const int m = static_cast<int>(faces.size() * contact_nodes_.size());
  geo.points.resize(2, m);
  std::vector<Eigen::Triplet<double>> g;
  int p = 0;
  for (const auto& [name, side] : faces) {
    Surface surface{name, {}, side, p_.thickness};  // a thin body: t0 for the penetration guard
    for (int i : contact_nodes_) {
      const SheetNode& node = body_.nodes()[i];
      const Eigen::Vector2d d(std::cos(node.alpha), std::sin(node.alpha));
      const Eigen::Vector2d dperp(-d(1), d(0));
      const double lever = side * 0.5 * node.thickness;
      geo.points.col(p) = node.x + lever * d;
      for (int c = 0; c < 2; ++c) {
        const int u = unknown_of_dof_[kDofs * i + c];
        if (u >= 0 && column[u] >= 0) g.emplace_back(2 * p + c, column[u], 1.0);
      }
      const int beta = unknown_of_dof_[kDofs * i + 2];
      if (beta >= 0 && column[beta] >= 0)
        for (int c = 0; c < 2; ++c) g.emplace_back(2 * p + c, column[beta], lever * dperp(c));
      surface.points.push_back(p++);
    }
    geo.surfaces.push_back(surface);
  }
  geo.G.resize(2 * m, static_cast<Eigen::Index>(interface_unknowns_.size()));
  geo.G.setFromTriplets(g.begin(), g.end());
  return geo;
}

Eigen::VectorXd SheetModel::prescribedIncrements(const IncrementLoad& load) const {
  Eigen::VectorXd dq = Eigen::VectorXd::Zero(body_.dofCount());
  for (const auto& d : p_.prescribed)
    dq(kDofs * d.node + d.dof) = d.value_per_stroke * load.stroke_increment;
  return dq;
}

// The full tangent K = K_int - p K_p on all 3N DOFs, the unit pressure load f_hat and the
// trial right-hand side (residual correction, pressure increment, prescribed motions).
void SheetModel::assembleTrial(const IncrementLoad& load, Eigen::SparseMatrix<double>& K,
                               Eigen::VectorXd& f_hat, Eigen::VectorXd& rhs) {
  Eigen::VectorXd f_int;
  assembleTangent(K, f_hat, f_int);
  trial_dq_ = prescribedIncrements(load);
  // The coupler scales the whole trial by r_min: the out-of-balance force enters divided by the
  // step fraction the coupler sizes the correction for (the last committed r_min, clamped), so
  // that about all of it is removed in this increment.
  const double amplification = 1.0 / load.residual_step_fraction;
  rhs = amplification * outOfBalance(f_int, f_hat) - K * trial_dq_;
  if (control_ == FollowerPressureControl::Pressure) rhs += load.pressure_increment * f_hat;
}

// K = K_int - p K_p on all 3N DOFs at the current state, the unit pressure load f_hat and f_int.
void SheetModel::assembleTangent(Eigen::SparseMatrix<double>& K, Eigen::VectorXd& f_hat,
                                 Eigen::VectorXd& f_int) {
  const int N = body_.dofCount();
  Triplets kt, kp;
  f_hat = Eigen::VectorXd::Zero(N);
  body_.assembleInternal(&kt, &f_int);
  if (control_ != FollowerPressureControl::None) {
    body_.assemblePressure(&kp, &f_hat);
    for (auto& t : kp) kt.emplace_back(t.row(), t.col(), -pressure_ * t.value());
  }
  K.resize(N, N);
  K.setFromTriplets(kt.begin(), kt.end());
}

// The reduced system on the free DOFs, bordered by dp under pole-rise control.
void SheetModel::buildReducedSystem(const IncrementLoad& load, const Eigen::SparseMatrix<double>& K,
                                    const Eigen::VectorXd& f_hat, const Eigen::VectorXd& rhs) {
  const int nu = static_cast<int>(dof_of_unknown_.size()) + (pressure_unknown_ >= 0 ? 1 : 0);
  Triplets kr;
  double scale = 0;
  for (int c = 0; c < K.outerSize(); ++c)
    for (Eigen::SparseMatrix<double>::InnerIterator it(K, c); it; ++it) {
      const int a = unknown_of_dof_[it.row()], b = unknown_of_dof_[it.col()];
      if (a >= 0 && b >= 0) kr.emplace_back(a, b, it.value());
      if (it.row() == it.col()) scale = std::max(scale, std::abs(it.value()));
    }
  system_.f.resize(nu);
  for (size_t u = 0; u < dof_of_unknown_.size(); ++u) system_.f(u) = rhs(dof_of_unknown_[u]);
  if (pressure_unknown_ >= 0) {
    for (size_t u = 0; u < dof_of_unknown_.size(); ++u)
      if (f_hat(dof_of_unknown_[u]) != 0)
        kr.emplace_back(u, pressure_unknown_, -f_hat(dof_of_unknown_[u]));
    kr.emplace_back(pressure_unknown_, unknown_of_dof_[1], scale);
    system_.f(pressure_unknown_) = scale * load.control_increment;
  }
  system_.K.resize(nu, nu);
  system_.K.setFromTriplets(kr.begin(), kr.end());
  system_.interface = interface_unknowns_;
  system_.unknown_names.clear();
  for (int dof : dof_of_unknown_)
    system_.unknown_names.push_back("node " + std::to_string(dof / kDofs) + " " +
                                    kDofLabel[dof % kDofs]);
  if (pressure_unknown_ >= 0) system_.unknown_names.push_back("pressure");
}

CondensedSystem SheetModel::condense(const IncrementLoad& load) {
  load_ = load;
  if (!std::isfinite(load.stroke_increment) || !std::isfinite(load.pressure_increment) ||
      !std::isfinite(load.control_increment))
    throw NumericalBreakdown("sheet: non-finite (NaN) trial load, increment " +
                             std::to_string(load.increment));
  const auto assembly_start = std::chrono::steady_clock::now();
  body_.classifyPoints();
  Eigen::SparseMatrix<double> K;
  Eigen::VectorXd f_hat, rhs;
  assembleTrial(load, K, f_hat, rhs);
  buildReducedSystem(load, K, f_hat, rhs);
  const double assembly_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - assembly_start).count();
  schur_.condense(system_.K, system_.f, system_.interface,
                  "sheet tangent, increment " + std::to_string(load.increment));
  CondensedSystem out;
  out.S = schur_.S();
  out.g = schur_.g();
  out.geometry = interfaceGeometry();
  out.symmetric = pressure_unknown_ < 0 && isSymmetric(system_.K, 1e-10);
  if (out.symmetric) out.S = 0.5 * (out.S + out.S.transpose()).eval();
  out.assembly_seconds = assembly_seconds;
  condensed_ = true;
  recovered_ = false;
  return out;
}

Recovery SheetModel::recover(const Eigen::VectorXd& x) {
  FLEXDIE_ASSERT(condensed_, "sheet: recover() before condense()");
  if (!x.allFinite())
    throw NumericalBreakdown("sheet: non-finite (NaN) interface increment, increment " +
                             std::to_string(load_.increment));
  solution_ = schur_.recover(x);
  for (size_t u = 0; u < dof_of_unknown_.size(); ++u) trial_dq_(dof_of_unknown_[u]) = solution_(u);
  trial_dp_ = 0;
  if (pressure_unknown_ >= 0)
    trial_dp_ = solution_(pressure_unknown_);
  else if (control_ == FollowerPressureControl::Pressure)
    trial_dp_ = load_.pressure_increment;
  trial_interface_force_ = schur_.S() * x - schur_.g();
  if (!trial_dq_.allFinite() || !std::isfinite(trial_dp_))
    throw NumericalBreakdown("sheet: the trial increment is not finite (NaN), increment " +
                             std::to_string(load_.increment));
  Recovery rec;
  rec.limits = body_.stepLimits(trial_dq_);
  rec.quantity_increments["h"] = trial_dq_(1);
  rec.quantity_increments["pressure"] = trial_dp_;
  recovered_ = true;
  return rec;
}

Summary SheetModel::commit(double r_min) {
  FLEXDIE_ASSERT(recovered_, "sheet: commit() before recover()");
  if (!(r_min > 0) || !std::isfinite(r_min))
    throw NumericalBreakdown("sheet: step fraction r_min = " + std::to_string(r_min) +
                             " not positive/finite, increment " + std::to_string(load_.increment));
  increment_start_ = body_;
  step_dq_ = r_min * trial_dq_;
  body_.advance(step_dq_, load_.increment);
  before_correction_.reset();
  pressure_ += r_min * trial_dp_;
  for (size_t j = 0; j < interface_unknowns_.size(); ++j)
    interface_force_(dof_of_unknown_[interface_unknowns_[j]]) += r_min * trial_interface_force_(j);
  ++increment_;
  condensed_ = recovered_ = false;

  outOfBalance();
  return summary();
}

// R = p f_hat + F_c - f_int of the current state on all 3N DOFs, F_c the given interface
// forces; sets the residual norm |R| / max(|f_ext|, |f_int|) over the free DOFs, with the
// contact's total forces in place of F_c where there is contact (docs/protocol.md,
// "residual_norm").
Eigen::VectorXd SheetModel::outOfBalance() {
  Eigen::VectorXd f_int, f_hat = Eigen::VectorXd::Zero(body_.dofCount());
  body_.assembleInternal(nullptr, &f_int);
  if (control_ != FollowerPressureControl::None) body_.assemblePressure(nullptr, &f_hat);
  return outOfBalance(f_int, f_hat);
}

// The same from the current state's f_int and f_hat, assembled already.
Eigen::VectorXd SheetModel::outOfBalance(const Eigen::VectorXd& f_int,
                                         const Eigen::VectorXd& f_hat) {
  residual_f_int_ = f_int;
  residual_f_hat_ = f_hat;
  updateResidualNorm();
  return pressure_ * f_hat + interface_force_ - f_int;
}

void SheetModel::updateResidualNorm() {
  const Eigen::VectorXd& f_int = residual_f_int_;
  const Eigen::VectorXd f_ext =
      pressure_ * residual_f_hat_ + (contact_force_.size() ? contact_force_ : interface_force_);
  double num = 0, ext = 0, internal = 0;
  for (int dof : dof_of_unknown_) {
    num += std::pow(f_ext(dof) - f_int(dof), 2);
    ext += f_ext(dof) * f_ext(dof);
    internal += f_int(dof) * f_int(dof);
  }
  const double den = std::max(ext, internal);
  last_residual_norm_ = den > 0 ? std::sqrt(num / den) : std::sqrt(num);
}

// The sheet's tangent is cheap and changes where points yield inside the step (an r1 step of
// 0.01 carries them past the yield point with the elastic modulus): it is assembled and condensed
// again at the current state (Newton for the sheet, modified Newton for the die).
CorrectionSystem SheetModel::condenseCorrection() {
  body_.classifyPoints();
  Eigen::SparseMatrix<double> K;
  Eigen::VectorXd f_hat, f_int;
  assembleTangent(K, f_hat, f_int);
  const Eigen::VectorXd R = outOfBalance(f_int, f_hat);
  CorrectionSystem c;
  c.residual_norm = last_residual_norm_;
  c.geometry = interfaceGeometry();
  IncrementLoad hold = load_;  // no load; under pole-rise control the pole is held (dh = 0)
  hold.stroke_increment = hold.pressure_increment = hold.control_increment = 0;
  buildReducedSystem(hold, K, f_hat, R);
  schur_.condense(
      system_.K, system_.f, system_.interface,
      "sheet tangent (equilibrium iteration), increment " + std::to_string(load_.increment));
  c.g = schur_.g();
  c.S = schur_.S();
  c.symmetric = pressure_unknown_ < 0 && isSymmetric(system_.K, 1e-10);
  if (c.symmetric) *c.S = 0.5 * (*c.S + c.S->transpose()).eval();
  return c;
}

void SheetModel::applyCorrection(const Eigen::VectorXd& x) {
  if (!before_correction_)  // the committed trial's state
    before_correction_ = Saved{
        body_,           pressure_,       interface_force_, contact_force_, last_residual_norm_,
        residual_f_int_, residual_f_hat_, step_dq_};
  if (!x.allFinite() || x.size() != Eigen::Index(interface_unknowns_.size()))
    throw NumericalBreakdown("sheet: interface correction of size " + std::to_string(x.size()) +
                             " not finite or of the wrong size, increment " +
                             std::to_string(load_.increment));
  solution_ = schur_.recover(x);
  const Eigen::VectorXd& y = solution_;
  Eigen::VectorXd dq = Eigen::VectorXd::Zero(body_.dofCount());
  for (size_t u = 0; u < dof_of_unknown_.size(); ++u) dq(dof_of_unknown_[u]) = y(Eigen::Index(u));
  // A correction larger than an admissible step (r2, r3) is a diverging iteration.
  for (const StepLimit& limit : body_.stepLimits(dq))
    if ((limit.kind == "r2" || limit.kind == "r3") && limit.value < 1)
      throw NumericalBreakdown("sheet: correction beyond the " + limit.kind + " limit (r = " +
                               std::to_string(limit.value) + ", " + limit.where + ")");
  // The stress update from the increment's start with the whole step (trial and corrections so
  // far), as an implicit scheme's return mapping: applied on its own, a correction would unload
  // every plastic point it strains backwards, with the elastic modulus against the tangent's
  // elastoplastic one (the hydraulic bulge: the residual grew 13 x per correction).
  step_dq_ += dq;
  body_ = *increment_start_;
  body_.advance(step_dq_, load_.increment);
  if (pressure_unknown_ >= 0) pressure_ += y(pressure_unknown_);
  const Eigen::VectorXd f_c = schur_.S() * x - schur_.g();
  for (size_t j = 0; j < interface_unknowns_.size(); ++j)
    interface_force_(dof_of_unknown_[interface_unknowns_[j]]) += f_c(Eigen::Index(j));
}

void SheetModel::revertCorrection() {
  if (!before_correction_) return;  // at the committed trial's state already
  body_ = before_correction_->body;
  pressure_ = before_correction_->pressure;
  interface_force_ = before_correction_->interface_force;
  contact_force_ = before_correction_->contact_force;
  last_residual_norm_ = before_correction_->residual_norm;
  residual_f_int_ = before_correction_->residual_f_int;
  residual_f_hat_ = before_correction_->residual_f_hat;
  step_dq_ = before_correction_->step_dq;
  before_correction_.reset();
}

void SheetModel::setContactForces(const Eigen::VectorXd& point_forces) {
  const int faces = (p_.bottom_face_contact ? 1 : 0) + (p_.top_face_contact ? 1 : 0);
  const int m = faces * static_cast<int>(contact_nodes_.size());
  if (point_forces.size() != 2 * m)
    throw UserError("sheet: " + std::to_string(point_forces.size()) +
                    " contact force components for " + std::to_string(m) + " interface points");
  if (!point_forces.allFinite())
    throw NumericalBreakdown("sheet: non-finite (NaN) contact forces after increment " +
                             std::to_string(load_.increment));
  contact_force_ = Eigen::VectorXd::Zero(body_.dofCount());
  int p = 0;
  for (int side : {-1, +1}) {
    if ((side < 0 && !p_.bottom_face_contact) || (side > 0 && !p_.top_face_contact)) continue;
    for (int i : contact_nodes_) {
      const SheetNode& node = body_.nodes()[i];
      const Eigen::Vector2d dperp(-std::sin(node.alpha), std::cos(node.alpha));
      const Eigen::Vector2d f = point_forces.segment<2>(2 * p++);
      contact_force_.segment<2>(kDofs * i) += f;
      contact_force_(kDofs * i + 2) += side * 0.5 * node.thickness * dperp.dot(f);
    }
  }
  if (residual_f_int_.size()) updateResidualNorm();
}

Summary SheetModel::summary() const {
  Summary s;
  s["h"] = poleRise();
  s["pressure"] = pressure_;
  s["pole_thickness"] = body_.nodes()[0].thickness;
  // Metal volume sum 2 pi r_c l t over the elements, relative to the initial one (plastic flow
  // is isochoric: the change is the elastic part, ~1e-3 at most, plus discretisation).
  double volume = 0, volume0 = 0;
  for (int e = 0; e + 1 < int(body_.nodes().size()); ++e) {
    const SheetNode &a = body_.nodes()[e], &b = body_.nodes()[e + 1];
    const SheetElement& el = body_.elements()[e];
    volume += 2 * std::numbers::pi * 0.5 * (a.x(0) + b.x(0)) * (b.x - a.x).norm() * el.thickness;
    volume0 += 2 * std::numbers::pi * el.radius0 * el.length0 * el.thickness0;
  }
  s["sheet_volume_change"] = volume / volume0 - 1;
  double t_min = body_.nodes()[0].thickness;
  for (const SheetNode& n : body_.nodes()) t_min = std::min(t_min, n.thickness);
  s["min_thickness"] = t_min;
  s["residual_norm"] = last_residual_norm_;
  s["max_yield_violation"] = body_.maxYieldViolation();
  s["plastic_points"] = body_.plasticPointCount();
  s["max_equivalent_plastic_strain"] = body_.maxEquivalentPlasticStrain();
  s["sheet_increments"] = static_cast<double>(increment_);
  return s;
}

// <folder>/profile_<tag>.csv (pole to clamp) and sheet_<tag>.vtp (ParaView: the mid-surface as
// a polyline with thickness, strains and displacement).
void SheetModel::writeOutput(const OutputRequest& request) {
  std::filesystem::create_directories(request.folder);
  const std::string path = request.folder + "/profile_" + request.tag + ".csv";
  std::ofstream out(path);
  if (!out) throw UserError("sheet: cannot write " + path);
  out << "r0,r,z,t,eps_r,eps_theta,eps_t\n";
  const int n = body_.nodeCount();
  Eigen::Matrix2Xd x(2, n), u(2, n);
  Eigen::VectorXd t(n), er(n), et(n), en(n);
  for (int i = 0; i < n; ++i) {
    const SheetNode& node = body_.nodes()[i];
    x.col(i) = node.x;
    u.col(i) = node.x - node.x0;
    t[i] = node.thickness;
    er[i] = body_.meridionalStrain(i);
    et[i] = body_.circumferentialStrain(i);
    en[i] = body_.thicknessStrain(i);
    out << formatNumber(node.x0(0)) << ',' << formatNumber(node.x(0)) << ','
        << formatNumber(node.x(1)) << ',' << formatNumber(t[i]) << ',' << formatNumber(er[i]) << ','
        << formatNumber(et[i]) << ',' << formatNumber(en[i]) << '\n';
  }
  if (!out) throw UserError("sheet: writing " + path + " failed");
  VtkPolyData vtk(x, VtkPolyData::Topology::Polyline);
  vtk.addVector("displacement", u);
  vtk.addScalar("thickness", t);
  vtk.addScalar("eps_r", er);
  vtk.addScalar("eps_theta", et);
  vtk.addScalar("eps_t", en);
  if (write_vtk_) vtk.write(request.folder + "/sheet_" + request.tag + ".vtp");
}

// The committed state and what the next increment's trial uses of the last one: the
// accumulated interface and contact forces and the residual of the last evaluation.
void SheetModel::saveState(StateWriter& out) const {
  body_.saveState(out);
  out.put(pressure_);
  out.putInt(increment_);
  out.put(interface_force_);
  out.put(contact_force_);
  out.put(last_residual_norm_);
  out.put(residual_f_int_);
  out.put(residual_f_hat_);
}

void SheetModel::restoreState(StateReader& in) {
  body_.restoreState(in);
  pressure_ = in.get();
  increment_ = in.getInt();
  interface_force_ = in.getVector();
  contact_force_ = in.getVector();
  last_residual_norm_ = in.get();
  residual_f_int_ = in.getVector();
  residual_f_hat_ = in.getVector();
  in.check(interface_force_.size() == body_.dofCount(), "a sheet of another number of DOFs");
  condensed_ = recovered_ = false;
  increment_start_.reset();
  before_correction_.reset();
}

}  // namespace flexdie
