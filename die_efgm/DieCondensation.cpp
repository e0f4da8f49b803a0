#include "die_efgm/DieCondensation.hpp"

#include <algorithm>

#include "base/Error.hpp"

namespace flexdie {

DieCondensation::DieCondensation(const Eigen::SparseMatrix<double>& interface_map)
    : interface_map_(interface_map) {}

// Scaled per point: S grows with the ring's radius. None before the first condensation (the
// unstressed K is positive definite).
Eigen::VectorXd DieCondensation::interfaceShift(double factor) const {
  const Eigen::SparseMatrix<double>& Gm = interface_map_;
  if (!(factor > 0) || Gm.rows() == 0 || S_.rows() != Gm.rows()) return {};
  const Eigen::VectorXd diagonal = S_.diagonal().cwiseAbs();
  const double floor = 1e-3 * diagonal.maxCoeff();
  if (!(floor > 0) || !diagonal.allFinite()) return {};
  return factor * diagonal.cwiseMax(floor);
}

void DieCondensation::setTangent(const Eigen::SparseMatrix<double>& K,
                                 const Eigen::VectorXd& shift) {
  K_ = K;
  shift_ = shift;
  if (shift_.size()) addInterfaceSprings();
}

// K' = K + Gm^T D Gm into shifted_. Where K's pattern holds every DOF pair an interface point
// couples (scene A's and B's nodal-integration dies: a point's MLS support lies inside its
// node's smoothed-gradient support), the entries D_i Gm_ia Gm_ib are listed once and added to
// K's values each increment; otherwise (background cells on a coarse cloud) by a sparse sum.
void DieCondensation::addInterfaceSprings() {
  if (springs_in_pattern_) {
    const bool same_pattern =
        shifted_.nonZeros() == K_.nonZeros() && shifted_.outerSize() == K_.outerSize() &&
        std::equal(K_.outerIndexPtr(), K_.outerIndexPtr() + K_.outerSize() + 1,
                   shifted_.outerIndexPtr()) &&
        std::equal(K_.innerIndexPtr(), K_.innerIndexPtr() + K_.nonZeros(),
                   shifted_.innerIndexPtr());
    if (spring_entries_.empty() || !same_pattern) listInterfaceSprings();
  }
  if (!springs_in_pattern_) {  // set by listInterfaceSprings()
    const Eigen::SparseMatrix<double> springs =
        interface_map_.transpose() * shift_.asDiagonal() * interface_map_;
    shifted_ = K_ + springs;
    return;
  }
  std::copy(K_.valuePtr(), K_.valuePtr() + K_.nonZeros(), shifted_.valuePtr());
  double* values = shifted_.valuePtr();
  for (const SpringEntry& e : spring_entries_) values[e.position] += shift_(e.row) * e.coefficient;
}

void DieCondensation::listInterfaceSprings() {
  shifted_ = K_;
  spring_entries_.clear();
  const Eigen::SparseMatrix<double> GmT = interface_map_.transpose();  // column i: row i of Gm
  const int* outer = K_.outerIndexPtr();
  const int* rows = K_.innerIndexPtr();
  for (Eigen::Index i = 0; i < GmT.cols(); ++i)
    for (Eigen::SparseMatrix<double>::InnerIterator b(GmT, i); b; ++b)
      for (Eigen::SparseMatrix<double>::InnerIterator a(GmT, i); a; ++a) {
        const int* end = rows + outer[b.row() + 1];
        const int* row = std::lower_bound(rows + outer[b.row()], end, int(a.row()));
        if (row == end || *row != a.row()) {
          springs_in_pattern_ = false;
          spring_entries_.clear();
          return;
        }
        spring_entries_.push_back({int(row - rows), int(i), a.value() * b.value()});
      }
}

// CHOLMOD while K is positive definite. Under a large compressive (hydrostatic) stress the die's
// own tangent, whose top face is free until the coupler adds the contact stiffness, has the
// physical negative stiffness -p |skew grad u|^2 of the rotational modes and may be indefinite;
// the condensation stays exact with a symmetric indefinite LDL^T of the same K (CHOLMOD, no
// pivoting, its solves checked in compliance() with LU as the fallback), and the coupled system
// S + Kc is positive definite whenever the monolithic one is. Once indefinite, the tangent
// usually stays so (the pressure only grows): LDL^T first then, Cholesky retried every 50
// increments; LDL^T is several times faster than UMFPACK's LU on the die's tangent.
void DieCondensation::factorize(const Eigen::SparseMatrix<double>& K, long increment,
                                const std::string& context) {
  if (indefinite_ && increment % 50 != 0) {
    solver_.factorize(K, Symmetry::SymmetricIndefinite, context + " (indefinite, LDL^T)");
    return;
  }
  try {
    solver_.factorize(K, Symmetry::SymmetricPositiveDefinite, context);
    indefinite_ = false;
  } catch (const NumericalBreakdown&) {
    solver_.factorize(K, Symmetry::SymmetricIndefinite, context + " (indefinite, LDL^T)");
    indefinite_ = true;
  }
}

// C = Gm K'^-1 Gm^T and Y' = K'^-1 Gm^T (with Cholesky C = W^T W, W = L^-1 P Gm^T, and
// Y' = P^T L^-T W), u0 = K'^-1 f. LDL^T has no pivoting: if a tiny pivot spoiled the solves
// (normwise backward error |K y - b| / (|K| |y| + |b|) above 1e-12), K' is factorised by LU
// instead.
Eigen::MatrixXd DieCondensation::compliance(const Eigen::SparseMatrix<double>& K,
                                            const Eigen::VectorXd& f, const std::string& context) {
  const Eigen::SparseMatrix<double> GmT = interface_map_.transpose();
  u0_ = solver_.solve(f);
  Eigen::MatrixXd C = solver_.compliance(GmT, &Y_);
  if (solver_.symmetry() != Symmetry::SymmetricIndefinite) return C;
  const double k = K.norm();
  const double eY = (K * Y_ - GmT).norm() / (k * Y_.norm() + GmT.norm());
  const double eu = (K * u0_ - f).norm() / (k * u0_.norm() + f.norm() + 1e-300);
  if (!(eY <= 1e-12) || !(eu <= 1e-12)) {
    solver_.factorize(K, Symmetry::General, context + " (indefinite, LU)");
    u0_ = solver_.solve(f);
    C = solver_.compliance(GmT, &Y_);
  }
  return C;
}

// K itself, whose top face is free, turns indefinite under the die's pressure (the rotational
// modes' geometric stiffness -p); K' stays positive definite while S + D does and the interior
// (Gm du = 0) is stable, so it is factorised by supernodal Cholesky, backward stable, instead of
// LDL^T without pivoting: no increment of scenes A and B needs LDL^T (history.csv,
// die_indefinite_tangent).
void DieCondensation::condense(const Eigen::VectorXd& f, long increment,
                               const std::string& context) {
  const Eigen::SparseMatrix<double>& K = shift_.size() ? shifted_ : K_;
  factorize(K, increment, context);
  Eigen::MatrixXd C = compliance(K, f, context);
  C = 0.5 * (C + C.transpose()).eval();
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(C);
  if (!lu.isInvertible() || lu.rcond() < 1e-14)
    throw NumericalBreakdown("die: interface compliance Gm K^-1 Gm^T is singular (rcond " +
                             std::to_string(lu.rcond()) + "), " + context);
  Sp_ = lu.inverse();
  Sp_ = 0.5 * (Sp_ + Sp_.transpose()).eval();
  S_ = Sp_;
  if (shift_.size()) S_.diagonal() -= shift_;
  d0_ = interface_map_ * u0_;
}

void DieCondensation::solve(const Eigen::VectorXd& f) {
  u0_ = solver_.solve(f);
  d0_ = interface_map_ * u0_;
}

// dlambda = S (d - d0) with S = S' - D and d0 = K^-1 f mapped: S' (d - d0') - D d, and
// du = u0' + Y' (dlambda + D d) = u0' + Y' S' (d - d0').
void DieCondensation::recover(const Eigen::VectorXd& d, Eigen::VectorXd& du,
                              Eigen::VectorXd& dlambda) const {
  const Eigen::VectorXd interface_force = Sp_ * (d - d0_);
  dlambda = interface_force;
  if (shift_.size()) dlambda -= shift_.cwiseProduct(d);
  du = u0_ + Y_ * interface_force;
}

void DieCondensation::saveState(StateWriter& out) const {
  out.putBool(condensed());
  out.putBool(indefinite_);
  if (!condensed()) return;
  out.put(K_);
  out.put(shift_);
  out.putInt(static_cast<std::int64_t>(solver_.symmetry()));
  out.put(S_);
  out.put(Sp_);
}

void DieCondensation::restoreState(StateReader& in) {
  const bool was_condensed = in.getBool();
  indefinite_ = in.getBool();
  if (!was_condensed) return;
  const Eigen::SparseMatrix<double> K = in.getSparse();
  const Eigen::VectorXd shift = in.getVector();
  const auto symmetry = static_cast<Symmetry>(in.getInt());
  S_ = in.getMatrix();
  Sp_ = in.getMatrix();
  in.check(K.rows() == interface_map_.cols() && S_.rows() == interface_map_.rows(),
           "a die tangent of another size");
  setTangent(K, shift);
  solver_.factorize(shift_.size() ? shifted_ : K_, symmetry, "die stiffness, restored");
  solver_.compliance(interface_map_.transpose(), &Y_);
  u0_ = Eigen::VectorXd::Zero(K_.rows());
  d0_ = Eigen::VectorXd::Zero(interface_map_.rows());
}

}  // namespace flexdie
