// The flexible die as a coupled participant (base/CoupledParticipant.hpp): an axisymmetric
// element-free Galerkin rubber cylinder r in [0, radius], z in [0, height] (EfgSolidBody)
// with penalty essential conditions (paper eq. 17, alpha term): symmetry axis u_r = 0, container
// wall u_r = 0 at r = radius (frictionless), piston u_z = stroke at z = 0 (frictionless).
//
// Interface: the top-face boundary points (the top nodes' reference positions, r = 0 .. radius,
// z = height) at their physical positions, and the wall-face nodes less than wall_surface_depth
// below the top corner too (surface "wall"); the interface DOFs are the physical displacement
// increments d = Gm du of those points (Gm the MLS map from nodal parameters), so the G sent to
// the coupler is the identity. The condensation onto them, with its springs D on the interface
// points (K' = K + Gm^T D Gm) and its factorisation fallbacks, is DieCondensation.
// With die { tangent_reuse: k } the k increments after a new tangent keep its factorised K', S
// and D and condense only their own f: a lagged tangent, for which the recovery is exact, whose
// lag the residual-force correction takes up (condense()).
// dlambda is the interface force increment on the die; its sum lambda is kept, so the
// out-of-balance force of the committed state,
//   R = f_penalty(u, targets) + Gm^T lambda - f_int(sigma),
// enters the next increment's right-hand side f = R + (penalty target increments) (residual-force
// correction of the static-explicit drift); |R| / |f_int| is reported as "residual_norm".
#pragma once

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <memory>
#include <optional>

#include "base/CoupledParticipant.hpp"
#include "base/DieParameters.hpp"
#include "base/SceneParameters.hpp"
#include "base/SparseSolver.hpp"
#include "die_efgm/DieCondensation.hpp"
#include "die_efgm/EfgSolidBody.hpp"

namespace flexdie {

class DieModel final : public CoupledParticipant {
 public:
  // The die body `die` (protocol/DieBlock.hpp reads it from a scene file) in the run of `scene`,
  // of which it uses output.vtk.
  DieModel(const DieParameters& die, const SceneParameters& scene);
  ~DieModel() override;

  InterfaceGeometry interfaceGeometry() const override;
  CondensedSystem condense(const IncrementLoad& load) override;
  Recovery recover(const Eigen::VectorXd& interface_increment) override;
  void setContactForces(const Eigen::VectorXd& point_forces) override;
  Summary commit(double r_min) override;
  // Equilibrium iteration with this increment's factorisation: R = the out-of-balance force of
  // the current state, u0 = K'^-1 R, g_c = S' Gm u0; the correction d then as recover()'s
  // dlambda = S' (d - Gm u0) - D d, du = u0 + Y S' (d - Gm u0), applied in full.
  CorrectionSystem condenseCorrection() override;
  void applyCorrection(const Eigen::VectorXd& interface_correction) override;
  void revertCorrection() override;
  double residualNorm() override { return outOfBalanceNorm(); }
  Summary currentSummary() const override { return summary(); }
  bool savesState() const override { return true; }
  void saveState(StateWriter& out) const override;
  void restoreState(StateReader& in) override;
  // <folder>/die_<tag>.csv (and .vtp with output.vtk): the per-node fields (DieNodalOutput).
  void writeOutput(const OutputRequest& request) override;

  // Inspection (tests, benchmarks, diagnostics).
  const EfgSolidBody& body() const { return *body_; }
  double stroke() const { return stroke_; }
  double pistonForce() const;
  double boundaryVolume() const;  // enclosed by the deformed boundary [mm^3]
  double boundaryVolume0() const { return boundary_volume0_; }  // initial
  Summary summary() const;
  // K of the last new tangent.
  const Eigen::SparseMatrix<double>& stiffness() const { return condensation_->tangent(); }
  const Eigen::VectorXd& rightHandSide() const { return f_; }  // f of the last condense(Correction)
  const Eigen::SparseMatrix<double>& interfaceMap() const { return Gm_; }
  // du of the last recover() or applyCorrection().
  const Eigen::VectorXd& trialNodalIncrement() const { return du_; }

 private:
  void setUpBoundaryRing();
  Eigen::VectorXd outOfBalance() const;
  // |R| / max(|f_ext|, |f_int|) of the current state, with the contact's total forces in place
  // of lambda_.
  double outOfBalanceNorm() const;
  CondensedSystem condensedSystem(double assembly_seconds);

  DieParameters parameters_;
  bool write_vtk_ = false;  // scene output { vtk: true }
  std::unique_ptr<EfgSolidBody> body_;
  int axis_ = -1, wall_ = -1, piston_ = -1;  // penalty ids
  // Interface points: the top-face nodes (the first top_points_), then the wall-face nodes less
  // than wall_surface_depth below the top corner, from the top down.
  std::vector<ShapeValues> interface_shapes_;
  Eigen::Matrix2Xd interface_reference_;
  Eigen::Index top_points_ = 0;
  // The boundary points counterclockwise in (r, z), for the enclosed volume.
  std::vector<Eigen::Vector2d> boundary_reference_;
  std::vector<ShapeValues> boundary_shapes_;
  double boundary_volume0_ = 0;
  Eigen::SparseMatrix<double> Gm_;
  // The interface forces given by the coupler, the sum of the steps' S d - g [N], 2m: the external
  // force of the die's own equilibrium (the coupler corrects their lag behind the contact,
  // InterfaceForceCorrection).
  Eigen::VectorXd lambda_;
  // The contact's total forces on the points (setContactForces), for the residual norm and the
  // summary only; empty: no contact.
  Eigen::VectorXd contact_lambda_;
  double stroke_ = 0;
  long increment_ = 0;
  // The trial increment.
  std::unique_ptr<DieCondensation> condensation_;
  Eigen::VectorXd f_, du_, dlambda_;
  double stroke_increment_ = 0;
  bool condensed_ = false, recovered_ = false;
  int tangent_age_ = 0;  // increments since the tangent was last assembled (tangent_reuse)
  // What condense() decided for planned_increment_, from the state before it: condensed again
  // for the same increment without a commit in between (an undone equilibrium iteration after
  // the coupler had it condensed ahead, protocol version 3), the die decides exactly as the
  // first time.
  struct TangentPlan {
    int tangent_age = 0;      // tangent_age_ before it
    bool indefinite = false;  // DieCondensation::indefinite() before it
    bool reuse = false;       // the last tangent again (tangent_reuse)
    Eigen::VectorXd shift;    // D of a new tangent (DieCondensation::interfaceShift)
  };
  long planned_increment_ = 0;
  TangentPlan plan_;
  // Committed-state diagnostics.
  Eigen::VectorXd internal_force_;
  double last_strain_increment_ = 0;
  // The state before the last applyCorrection().
  struct Saved {
    EfgSolidBody::State body;
    Eigen::VectorXd lambda, contact_lambda, internal_force;
  };
  std::optional<Saved> before_correction_;
};

}  // namespace flexdie
