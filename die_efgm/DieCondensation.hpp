// The die's condensation onto its interface points (docs/architecture.md, "The interface
// currency"). MLS shape functions do not interpolate, so the interface unknowns are the physical
// displacement increments d = Gm du of the points (Gm the MLS map from nodal parameters). With
// one sparse factorisation per tangent of
//   K' = K + Gm^T D Gm   (D >= 0 diagonal springs on the interface points, a shift),
// every right-hand side f is condensed as
//   C = Gm K'^{-1} Gm^T,  u0 = K'^{-1} f,  S' = C^{-1},  S = S' - D,  d0 = Gm u0,  g = S' d0,
// and after the coupler's answer d recovered as
//   dlambda = S' (d - d0) - D d,  du = u0 + Y S' (d - d0),  Y = K'^{-1} Gm^T,
// which is K du = f + Gm^T dlambda, Gm du = d exactly (Woodbury); D = 0 gives the plain
// S = (Gm K^{-1} Gm^T)^{-1}. With K' = P^T L L^T P, C = W^T W and Y = P^T L^{-T} W with
// W = L^{-1} P Gm^T (SparseSolver::compliance): C exactly symmetric, and each recovery a product.
// The die's counterpart of sheet_fem/SchurCondensation, whose interface unknowns are DOFs of K.
//
// Factorisation: supernodal Cholesky while K' is positive definite; LDL^T once it is not (the
// die's compressive stress), Cholesky retried every 50 increments; LU when LDL^T's solves are
// not backward stable (factorize(), condense()).
#pragma once

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <string>
#include <vector>

#include "base/SparseSolver.hpp"
#include "base/StateArchive.hpp"

namespace flexdie {

class DieCondensation {
 public:
  explicit DieCondensation(const Eigen::SparseMatrix<double>& interface_map);

  // D = shift factor * |S_ii| of the last S, floored at 1e-3 of its largest entry; empty (no
  // springs) before the first condensation or for a factor of 0.
  Eigen::VectorXd interfaceShift(double factor) const;
  // A new tangent K and springs D (empty: none): K' = K + Gm^T D Gm.
  void setTangent(const Eigen::SparseMatrix<double>& K, const Eigen::VectorXd& shift);
  // K' factorised and condensed (S', S, Y), with the right-hand side f solved (u0, d0);
  // `increment` paces the Cholesky retries of an indefinite tangent, `context` names it.
  void condense(const Eigen::VectorXd& f, long increment, const std::string& context);
  // Another right-hand side with the factorised K': u0 = K'^-1 f, d0 = Gm u0.
  void solve(const Eigen::VectorXd& f);
  // du and dlambda for the interface displacement increments d.
  void recover(const Eigen::VectorXd& d, Eigen::VectorXd& du, Eigen::VectorXd& dlambda) const;

  bool condensed() const { return S_.rows() == interface_map_.rows(); }
  const Eigen::SparseMatrix<double>& tangent() const { return K_; }  // K of the last setTangent
  const Eigen::MatrixXd& S() const { return S_; }
  Eigen::VectorXd g() const { return Sp_ * d0_; }  // S' d0
  Eigen::Index interfaceSize() const { return d0_.size(); }
  Symmetry symmetry() const { return solver_.symmetry(); }
  // K has needed LDL^T (indefinite); set back when an increment is condensed again.
  bool indefinite() const { return indefinite_; }
  void setIndefinite(bool indefinite) { indefinite_ = indefinite; }
  // The last tangent K, springs D, S, S' and the factorisation's kind (a checkpoint); restored,
  // K' is factorised again by the same method, which is deterministic: the condensation then
  // solves a reused tangent's right-hand sides bitwise as before.
  void saveState(StateWriter& out) const;
  void restoreState(StateReader& in);

 private:
  void factorize(const Eigen::SparseMatrix<double>& K, long increment, const std::string& context);
  void addInterfaceSprings();
  void listInterfaceSprings();
  Eigen::MatrixXd compliance(const Eigen::SparseMatrix<double>& K, const Eigen::VectorXd& f,
                             const std::string& context);

  Eigen::SparseMatrix<double> interface_map_;  // Gm
  SparseSolver solver_;
  Eigen::SparseMatrix<double> K_;
  Eigen::VectorXd u0_, d0_;
  Eigen::MatrixXd Y_, S_, Sp_;           // Y' = K'^-1 Gm^T, S, S' = S + D
  Eigen::VectorXd shift_;                // D, empty: none
  Eigen::SparseMatrix<double> shifted_;  // K' = K + Gm^T D Gm
  struct SpringEntry {
    int position;        // in K's value array
    int row;             // interface DOF i
    double coefficient;  // Gm_ia Gm_ib
  };
  std::vector<SpringEntry> spring_entries_;
  bool springs_in_pattern_ = true;
  bool indefinite_ = false;
};

}  // namespace flexdie
