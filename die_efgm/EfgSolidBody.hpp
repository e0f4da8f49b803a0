// The die body: an element-free Galerkin solid in the updated Lagrangian rate form (paper eq. 8,
// the V2 term, and eq. 17), axisymmetric or in plane strain (Kinematics):
//   K du = f,   K = sum_q [ Bbar^T C Bbar + G^T Sigma G ] dv_q  +  alpha sum_p w_p Phi^T Phi,
// over the material points q (background-cell Gauss points carried by the motion, or one
// nodal-integration point per node). The body holds the node cloud, the MLS shape functions, the
// material points and their state, and the nodal parameters u_I; the parts of the form live in
// their own files:
//  - the weak form per projection cell, with B-bar / F-bar and the geometric stiffness:
//    UpdatedLagrangianWeakForm;
//  - the sub-cell stabilization of nodal integration: NodalStabilization;
//  - the penalty form of the essential conditions (the alpha term): PenaltyConstraints;
//  - the tangent's fixed sparsity pattern and its threaded assembly: FixedPatternAssembler.
//
// Integration: background-cell Gauss points (BackgroundCellQuadrature), or stabilized conforming
// nodal integration (StabilizedNodalQuadrature: one point per node with smoothed gradients, each
// its own projection domain, and the sub-cell stabilization).
#pragma once

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <memory>
#include <vector>

#include "base/DieParameters.hpp"
#include "die_efgm/DieMaterialLaw.hpp"
#include "die_efgm/FixedPatternAssembler.hpp"
#include "die_efgm/MaterialPoint.hpp"
#include "die_efgm/MlsShapeFunctions.hpp"
#include "die_efgm/NodalStabilization.hpp"
#include "die_efgm/NodeCloud.hpp"
#include "die_efgm/PenaltyConstraints.hpp"
#include "die_efgm/ProjectionCell.hpp"
#include "die_efgm/UpdatedLagrangianWeakForm.hpp"

namespace flexdie {

class EfgSolidBody {
 public:
  EfgSolidBody(const RectangleDomain& domain, int nodes_radial, int nodes_axial,
               const MeshfreeParameters& meshfree, const CloudPerturbation& perturbation,
               std::unique_ptr<const DieMaterialLaw> material,
               Kinematics kinematics = Kinematics::Axisymmetric);
  ~EfgSolidBody();

  int dofCount() const { return 2 * cloud_->size(); }
  const NodeCloud& cloud() const { return *cloud_; }
  const MlsShapeFunctions& shapeFunctions() const { return *shapes_; }
  const std::vector<MaterialPoint>& points() const { return points_; }
  std::vector<MaterialPoint>& mutablePoints() { return points_; }
  // The projection domains: background cells (cell index = cz * cellsRadial() + cr over the
  // domain) or, with nodal integration, one per node (index = node, nodes_radial x nodes_axial).
  int cellsRadial() const { return cells_radial_; }
  int cellsAxial() const { return cells_axial_; }
  // The projection domain that holds node `node`'s reference position.
  int cellOfNode(int node) const;
  bool nodalIntegration() const { return meshfree_.integration == DieIntegration::StabilizedNodal; }
  bool axisymmetric() const { return kinematics_ == Kinematics::Axisymmetric; }
  // Nodal integration: the Cauchy stress at a node recovered from its own and its grid
  // neighbours' points with the weights (1 2 1) x (1 2 1). Nodal integration of a nearly
  // incompressible solid carries a pressure checkerboard at the nodal spacing (one volume
  // constraint per node, the Q1/P0 pattern; docs/validation-die.md). The filter removes that mode
  // at interior and side nodes (about 1/9 of it remains at the four corners) and keeps a linear
  // stress field exact at `at`, the same-weighted mean of the points' reference positions: the
  // node itself inside a regular grid, h/2 inside at a side node (the output writes it at the
  // node). Output only.
  struct RecoveredStress {
    Eigen::Matrix3d sigma;
    Eigen::Vector2d at;
  };
  RecoveredStress recoveredStress(int node) const;
  // The state commitIncrement() advances (nodal parameters, the points' F, sigma and
  // equivalent strain, the stabilization force), to undo an increment exactly.
  struct State {
    Eigen::VectorXd u, stabilization_force;
    std::vector<Eigen::Matrix3d> F, sigma;
    std::vector<double> equivalent_strain;
  };
  State state() const;
  void restore(const State& state);
  // Nodal parameters u_I (not the physical displacements: MLS does not interpolate).
  const Eigen::VectorXd& nodalParameters() const { return u_; }
  // P-wave modulus K + 4G/3 of the die material at small strain [MPa]: the stiffness scale.
  double stiffnessScale() const { return material_->pWaveModulus(); }

  // alpha = factor * stiffnessScale() / h (h the nominal nodal spacing); returns its id.
  int addPenalty(DomainSide side, int component, double factor);
  PenaltyConstraint& penalty(int id) { return penalties_[id]; }
  const PenaltyConstraint& penalty(int id) const { return penalties_[id]; }
  // The force the constraint exerts on the body along its component [N] (full 360 degrees).
  double penaltyReaction(int id) const { return penalties_.reaction(id, u_); }

  // Tangent K at the committed state, including the penalties; pattern fixed at construction.
  const Eigen::SparseMatrix<double>& assembleTangent(long increment);
  // sum_q Bbar^T sigma dv at the committed state, plus (nodal integration) the accumulated
  // stabilization force.
  Eigen::VectorXd internalForce() const;
  // sum_p alpha w Phi^T (target + target_increment - u_c) over all constraints.
  Eigen::VectorXd penaltyForce(const std::vector<double>& target_increments) const {
    return penalties_.force(target_increments, u_);
  }
  // Dead traction t (reference configuration) on one side [N], full 360 degrees.
  Eigen::VectorXd sideTraction(DomainSide side, const Eigen::Vector2d& traction) const;

  // Largest principal strain increment (magnitude) over the integration points, or (cell_mean) over
  // the background cells' volume-mean strain increments.
  StrainIncrementMeasure measureIncrement(const Eigen::VectorXd& du, bool cell_mean = false) const;
  // Advance the state by the nodal increment du: u += du, F, stress, equivalent strain.
  void commitIncrement(const Eigen::VectorXd& du, long increment);

  // Physical displacement u^h at a point with the given shape values.
  Eigen::Vector2d displacementAt(const ShapeValues& shape) const { return approximate(shape, u_); }
  // Sparse map from nodal parameters to the physical displacements at the points (2m x 2N).
  Eigen::SparseMatrix<double> displacementMap(const std::vector<ShapeValues>& shapes) const;
  // Small-strain tensor (r, z, theta) at reference point X from the total nodal parameters, with
  // the volumetric part replaced by its mean over the background cell `cell` when the
  // projection is on. Background cells only (asserted).
  Eigen::Matrix3d smallStrainAt(const Eigen::Vector2d& X, int cell) const;

 private:
  void addPoints(const RectangleDomain& domain, int nodes_radial, int nodes_axial);
  void buildPattern();
  void assembleCells(size_t begin, size_t end, double* values, long increment) const;
  Eigen::Matrix3d smallStrain(const ShapeValues& shape, const Eigen::Vector2d& X) const;

  Kinematics kinematics_;
  MeshfreeParameters meshfree_;
  std::unique_ptr<const DieMaterialLaw> material_;
  std::unique_ptr<NodeCloud> cloud_;
  std::unique_ptr<MlsShapeFunctions> shapes_;
  UpdatedLagrangianWeakForm weak_form_;
  PenaltyConstraints penalties_;
  NodalStabilization stabilization_;
  int cells_radial_ = 1, cells_axial_ = 1;
  std::vector<MaterialPoint> points_;
  std::vector<ProjectionCell> cells_;
  FixedPatternAssembler assembler_;
  std::vector<double> penalty_values_;  // the penalty part of K's values (buildPattern)
  bool pattern_built_ = false;
  Eigen::VectorXd u_;
};

}  // namespace flexdie
