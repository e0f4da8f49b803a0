// The interface part of the residual-force correction (paper section 3.3; docs/protocol.md,
// "The residual-force correction"). Each participant's interface carries the forces the coupler
// has given it, F_i = sum over steps of (S_i x_i - g_i) (the force increments of its solved
// steps, in its interface DOFs), while the contact's total force on its points is f_c,i, a
// function of the current geometry and the penalty gaps (eq. 13). Their difference
//   delta_i = G_i^T f_c,i - F_i
// is an out-of-balance force on the participant's interface that only the coupler can see. It
// is added to the participant's condensed right-hand side, divided by the step fraction the
// correction is sized for:  g_i <- g_i + delta_i / r_est  (base/ResidualForceCorrection.hpp).
// A participant therefore keeps its own interface forces F_i (it never replaces them by the
// contact's), and corrects only its own out-of-balance force f_ext + F_i - f_int: a participant
// that is exactly linear, and so in equilibrium with F_i by construction, cannot drift from the
// contact. Only for scenes with contact (a tie's linear springs have exact increments).
#pragma once

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <vector>

namespace flexdie {

class InterfaceForceCorrection {
 public:
  // What a revert of an equilibrium iteration returns to.
  struct State {
    std::vector<Eigen::VectorXd> given;           // F_i [N], n_i each
    std::vector<Eigen::VectorXd> contact_forces;  // f_c,i [N], 2 m_i each
  };

  explicit InterfaceForceCorrection(std::size_t participants);

  // The contact's total forces on participant i's points at the committed state (2 m_i).
  void setContactForces(std::size_t i, const Eigen::VectorXd& point_forces);
  struct Mismatch {
    Eigen::VectorXd delta;  // G_i^T f_c,i - F_i [N]
    double relative = 0;    // |delta_i| / |G_i^T f_c,i| (0 without contact force), for the history
  };
  // delta_i with G_i of the state the participant condensed from.
  Mismatch mismatch(std::size_t i, const Eigen::SparseMatrix<double>& G) const;
  // F_i += force: the interface force increment S_i x_i - g_i of a step (without delta_i's
  // share, which the step adds on top: pass the participant's own g_i).
  void addGiven(std::size_t i, const Eigen::VectorXd& force);

  const State& state() const { return state_; }
  void restore(State state) { state_ = std::move(state); }

 private:
  State state_;
};

}  // namespace flexdie
