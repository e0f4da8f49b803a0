// The sheet as a coupled participant (base/CoupledParticipant.hpp): 2-node axisymmetric Mindlin
// shells with von Mises / Swift plasticity (SheetBody), supports, a follower pressure on the
// bottom face under pressure or pole-rise control, the residual-force correction, and the
// condensation onto the contact-capable nodes' DOFs.
//
// Unknowns of one increment (the "reduced system" K y = f): the free nodal DOFs (neither clamped,
// symmetric nor prescribed) and, under pole-rise control, the pressure increment dp as a bordered
// unknown:
//   [ K_int - p K_p   -f_hat ] [dq]   [ R / r_est + dp f_hat (pressure control) - K_qp dq_p ]
//   [ s e_h^T           0    ] [dp] = [ s dh ]                                    (pole rise)
// with R = p f_hat + F_c - f_int the out-of-balance force of the committed state (residual-force
// correction), F_c the interface forces accumulated from the coupler's answers (f_c = S x - g
// per increment; the coupler corrects their lag behind the contact), r_est the last committed
// r_min clamped to [floor, 1] (the coupler scales the whole trial by r_min, so R / r_est removes
// about all of R when r_min repeats), e_h the pole's u_z and s a stiffness scale. Interface DOFs:
// u_r, u_z, rotation of every node when a face can touch (bottom_face_contact / top_face_contact),
// except fixed/prescribed DOFs and, under pole-rise control, the pole's u_z (the control itself;
// its face point then moves in z by the control increment, which G does not carry). Points: the
// face points x -/+ (t/2) d at those nodes, so G carries the lever arm.
#pragma once

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <optional>
#include <string>
#include <vector>

#include "base/CoupledParticipant.hpp"
#include "base/SceneParameters.hpp"
#include "base/SheetParameters.hpp"
#include "sheet_fem/SchurCondensation.hpp"
#include "sheet_fem/SheetBody.hpp"

namespace flexdie {

class SheetModel : public CoupledParticipant {
 public:
  // The sheet body `sheet` (protocol/SheetBlock.hpp reads it from a scene file) in the run of
  // `scene`, of which it uses the load's control (PRESSURE and POLE_RISE switch the fluid
  // pressure on) and output.vtk.
  SheetModel(const SheetParameters& sheet, const SceneParameters& scene);

  InterfaceGeometry interfaceGeometry() const override;
  CondensedSystem condense(const IncrementLoad& load) override;
  Recovery recover(const Eigen::VectorXd& interface_increment) override;
  Summary commit(double r_min) override;
  // The coupler's total contact forces on the interface points at the committed state (2 m,
  // rows as in G): they replace the accumulated interface forces F_c of the residual correction,
  // F_c = sum_p (f_p on u_r, u_z; f_p . lever d_perp on the rotation) -- for every DOF of the
  // node, so also the pole's u_z under pole-rise control, which G does not carry.
  void setContactForces(const Eigen::VectorXd& point_forces) override;
  void writeOutput(const OutputRequest& request) override;
  // Equilibrium iteration with this increment's factorisation: the out-of-balance force R of the
  // current state as the reduced right-hand side (pole held under pole-rise control), condensed;
  // the correction recovered and applied in full like a trial step.
  CorrectionSystem condenseCorrection() override;
  void applyCorrection(const Eigen::VectorXd& interface_correction) override;
  void revertCorrection() override;
  double residualNorm() override {
    outOfBalance();
    return last_residual_norm_;
  }
  Summary currentSummary() const override { return summary(); }
  bool savesState() const override { return true; }
  void saveState(StateWriter& out) const override;
  void restoreState(StateReader& in) override;

  // ---- state and diagnostics ----
  const SheetBody& body() const { return body_; }
  double poleRise() const;  // h: rise of the pole's mid-surface [mm]
  double pressure() const { return pressure_; }
  long committedIncrements() const { return increment_; }
  FollowerPressureControl pressureControl() const { return control_; }

  // The uncondensed system of the last condense() or condenseCorrection() (exactness checks): K y =
  // f with the unknowns listed in `unknown_names`, and the positions of the interface DOFs among
  // them.
  struct ReducedSystem {
    Eigen::SparseMatrix<double> K;
    Eigen::VectorXd f;
    std::vector<int> interface;
    std::vector<std::string> unknown_names;
  };
  const ReducedSystem& lastSystem() const { return system_; }
  // The reduced-system solution of the last recover() or applyCorrection().
  const Eigen::VectorXd& lastSolution() const { return solution_; }

 private:
  void buildDofMap();
  Eigen::VectorXd prescribedIncrements(const IncrementLoad& load) const;
  void assembleTrial(const IncrementLoad& load, Eigen::SparseMatrix<double>& K,
                     Eigen::VectorXd& f_hat, Eigen::VectorXd& rhs);
  void assembleTangent(Eigen::SparseMatrix<double>& K, Eigen::VectorXd& f_hat,
                       Eigen::VectorXd& f_int);
  void buildReducedSystem(const IncrementLoad& load, const Eigen::SparseMatrix<double>& K,
                          const Eigen::VectorXd& f_hat, const Eigen::VectorXd& rhs);
  Summary summary() const;
  Eigen::VectorXd outOfBalance();
  Eigen::VectorXd outOfBalance(const Eigen::VectorXd& f_int, const Eigen::VectorXd& f_hat);
  void updateResidualNorm();  // last_residual_norm_ from residual_f_int_, residual_f_hat_

  SheetParameters p_;
  SheetBody body_;
  FollowerPressureControl control_ = FollowerPressureControl::None;
  bool write_vtk_ = false;  // scene output { vtk: true }
  double pressure_ = 0;
  long increment_ = 0;
  // The interface forces given by the coupler, the sum of the steps' S x - g, on all 3N DOFs: the
  // external force of the sheet's own equilibrium (the coupler corrects their lag behind the
  // contact, InterfaceForceCorrection).
  Eigen::VectorXd interface_force_;
  // The contact's total forces (setContactForces) on all 3N DOFs, for the residual norm only;
  // empty: no contact, interface_force_ is the whole external interface force.
  Eigen::VectorXd contact_force_;
  double last_residual_norm_ = 0;
  Eigen::VectorXd residual_f_int_, residual_f_hat_;  // of the last outOfBalance() evaluation

  // DOF map: unknown index of each nodal DOF, -1 when fixed or prescribed.
  std::vector<int> unknown_of_dof_;
  std::vector<int> dof_of_unknown_;
  std::vector<int> interface_unknowns_;  // unknowns of the contact-capable nodes, node order
  std::vector<int> contact_nodes_;
  int pressure_unknown_ = -1;  // the bordered dp (pole-rise control)

  // The trial increment between condense, recover and commit.
  IncrementLoad load_;
  ReducedSystem system_;
  SchurCondensation schur_;
  Eigen::VectorXd solution_;
  Eigen::VectorXd trial_dq_;  // all 3N DOFs
  double trial_dp_ = 0;
  Eigen::VectorXd trial_interface_force_;  // f_c = S x - g
  bool condensed_ = false, recovered_ = false;
  // The state before the last applyCorrection().
  struct Saved {
    SheetBody body;
    double pressure;
    Eigen::VectorXd interface_force;
    Eigen::VectorXd contact_force;
    double residual_norm;
    Eigen::VectorXd residual_f_int, residual_f_hat;
    Eigen::VectorXd step_dq;
  };
  std::optional<SheetBody> increment_start_;  // the state before the last commit
  Eigen::VectorXd step_dq_;                   // the DOF increment since then (all 3N DOFs)
  std::optional<Saved> before_correction_;
};

}  // namespace flexdie
