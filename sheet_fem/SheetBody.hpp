// The discretised sheet: nodes, 2-node Mindlin shell elements, their integration points and the
// updated-Lagrangian state (paper section 3: the configuration at t is the reference of the
// increment t -> t + dt). Assembles the tangent and internal force of eq. (8)/(17), the follower
// pressure load, the step limits r1 r2 r3 of a trial increment (section 3.3), and advances the
// state by an increment: exact strain increments, the rate update of eq. (10) with the drift
// correction, thickness, geometry and directors.
#pragma once

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <vector>

#include "base/CoupledParticipant.hpp"
#include "base/GaussLegendreRule.hpp"
#include "base/SheetParameters.hpp"
#include "base/StateArchive.hpp"
#include "sheet_fem/J2PlaneStressPlasticity.hpp"
#include "sheet_fem/MindlinShellElement.hpp"

namespace flexdie {

struct SheetNode {
  Eigen::Vector2d x0 = Eigen::Vector2d::Zero();  // initial mid-surface point (r, z)
  Eigen::Vector2d x = Eigen::Vector2d::Zero();   // current
  double alpha = 0;      // director angle from +r [rad] (pi/2 for the flat blank)
  double thickness = 0;  // nodal thickness: mean of the adjacent elements' thickness
};

struct SheetElement {
  double thickness = 0;  // current thickness at the centre
  double thickness0 = 0;
  double length0 = 0;                      // initial chord length
  double radius0 = 0;                      // initial centre radius
  std::vector<MaterialPointState> points;  // one per thickness point, bottom to top
};

using Triplets = std::vector<Eigen::Triplet<double>>;

class SheetBody {
 public:
  static constexpr int kDofsPerNode = 3;  // u_r, u_z, beta

  explicit SheetBody(const SheetParameters& parameters);

  int nodeCount() const { return static_cast<int>(nodes_.size()); }
  int elementCount() const { return static_cast<int>(elements_.size()); }
  int dofCount() const { return kDofsPerNode * nodeCount(); }
  const std::vector<SheetNode>& nodes() const { return nodes_; }
  const std::vector<SheetElement>& elements() const { return elements_; }
  const J2PlaneStressPlasticity& material() const { return material_; }
  const SheetParameters& parameters() const { return p_; }
  bool axisymmetric() const { return p_.axisymmetric; }

  ShellElementGeometry geometry(int element) const;
  // Thickness coordinate and weight (times t/2) of thickness point k of an element.
  double zeta(int element, int k) const;
  double zetaWeight(int element, int k) const;

  // Before a trial increment: points on the yield surface are taken as plastic (eq. (10)).
  void classifyPoints();

  // Internal stiffness (B^T D B + initial stress + volume/thinning terms, see elementInternal)
  // and internal force f_int = sum B^T sigma dV.
  void assembleInternal(Triplets* stiffness, Eigen::VectorXd* internal_force) const;
  // Follower pressure per unit p: load stiffness K_p and nodal force f_hat.
  void assemblePressure(Triplets* stiffness, Eigen::VectorXd* unit_force) const;

  // r1 (elastic point reaches yield), r2 (equivalent strain increment), r3 (rotation increment)
  // of the trial increment dq (linearised strains B dq); each the minimum over the body.
  std::vector<StepLimit> stepLimits(const Eigen::VectorXd& dq) const;

  // Advance the committed state by dq (all 3N DOFs); throws NumericalBreakdown naming the
  // element and increment when the result is inadmissible.
  void advance(const Eigen::VectorXd& dq, long increment);

  // The committed state (nodes' positions, directors and thicknesses; elements' thicknesses and
  // material points), exactly (CoupledParticipant::saveState).
  void saveState(StateWriter& out) const;
  void restoreState(StateReader& in);

  // Outputs.
  double maxYieldViolation() const;  // max |f| / sigma_y over plastic points
  int plasticPointCount() const;
  double maxEquivalentPlasticStrain() const;
  double meridionalStrain(int node) const;       // ln(l / l0), mean of adjacent elements
  double circumferentialStrain(int node) const;  // ln(r / r0) (pole: the first element's centre)
  double thicknessStrain(int node) const;        // ln(t / t0)

 private:
  // Internal force of one element and (optionally) its consistent tangent.
  Vector6d elementInternal(int element, Matrix6d* tangent) const;
  void updateNodalThickness();
  void checkAdmissible(long increment) const;
  Eigen::Matrix<double, 6, 1> elementDofs(const Eigen::VectorXd& q, int element) const;

  SheetParameters p_;
  J2PlaneStressPlasticity material_;
  GaussLegendreRule rule_;
  std::vector<SheetNode> nodes_;
  std::vector<SheetElement> elements_;
};

}  // namespace flexdie
