// The die body: an element-free Galerkin discretisation of a rubber cylinder in the updated
// Lagrangian rate form (paper eq. 8, the V2 term, and eq. 17):
//   K du = f,   K = sum_q [ Bbar^T C Bbar + G^T Sigma G ] dv_q  +  alpha sum_p w_p Phi^T Phi,
// integrated over the current configuration of the material points q (background-cell Gauss
// points carried by the motion), with B the axisymmetric strain operator (rows rr, zz, tt, rz):
//   eps_rr = d u_r/dr, eps_zz = d u_z/dz, eps_tt = u_r / r, gamma_rz = d u_r/dz + d u_z/dr,
// C the material rate tangent (a DieMaterialLaw: HypoelasticJaumann or MooneyRivlin), Sigma the
// current Cauchy stress (geometric stiffness, including sigma_tt u_r^2 / r^2), and the alpha term
// the penalty form of the essential conditions (eq. 17).
//
// Kernels are Lagrangian: the MLS shape functions and their reference gradients are computed
// once at the material points' reference positions X; current gradients follow from the
// accumulated deformation gradient, d Phi/dx = F^{-T} d Phi/dX, with F = I + sum_I u_I (x) grad_X
// Phi_I. This is exactly the updated Lagrangian form for a kernel that deforms with the body
// (Chen, Pan, Wu et al. 1996), suited to rubber (no material separation); the support
// neighbourhoods never change, so the run stays valid as long as J > 0 everywhere (checked).
//
// Integration: background-cell Gauss points (below), or stabilized conforming nodal integration
// (StabilizedNodalQuadrature: one point per node with smoothed gradients, each its own
// projection domain, and a sub-cell stabilization, stabilizationModulus / addStabilization).
//
// Locking remedy (MeshfreeParameters::volumetric_projection): the volumetric part of the strain
// increment is projected onto a constant per background cell (B-bar / mean dilatation, Hughes
// 1980; for Mooney-Rivlin the F-bar form F~ = (Jcell / J)^{1/3} F with Jcell the cell's volume
// ratio). One pressure-like constraint per cell against two displacement parameters per node.
#pragma once

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <memory>
#include <string>
#include <vector>

#include "base/DieParameters.hpp"
#include "die_efgm/BackgroundCellQuadrature.hpp"
#include "die_efgm/DieMaterialLaw.hpp"
#include "die_efgm/MlsShapeFunctions.hpp"
#include "die_efgm/NodeCloud.hpp"
#include "die_efgm/StabilizedNodalQuadrature.hpp"

namespace flexdie {

enum class Kinematics { Axisymmetric, PlaneStrain };

// A material point (Gauss point) with its state.
struct MaterialPoint {
  Eigen::Vector2d X;  // reference position
  double weight = 0;  // reference volume weight: 2 pi R dA (axisymmetric) or dA
  int cell = 0;
  ShapeValues shape;  // reference-configuration MLS values and gradients
  Eigen::Matrix3d F = Eigen::Matrix3d::Identity();  // (r, z, theta)
  Eigen::Matrix3d sigma = Eigen::Matrix3d::Zero();  // Cauchy stress
  double equivalent_strain = 0;                     // sum of sqrt(2/3 de' : de')
};

// An essential condition u_c = target on one side, imposed by penalty at side Gauss points
// (frictionless: only the component c is constrained).
struct PenaltyConstraint {
  DomainSide side = DomainSide::Bottom;
  int component = 0;  // 0 = u_r, 1 = u_z
  double alpha = 0;   // per unit reference area [N/mm^3]
  double target = 0;  // [mm]
  std::vector<ShapeValues> shapes;
  std::vector<Eigen::Vector2d> X;
  std::vector<double> weights;  // reference area weights [mm^2]
};

// The largest principal strain increment of a trial increment and where it occurs.
struct StrainIncrementMeasure {
  double largest = 0;
  int point = -1;
  double min_jacobian = 1;
};

class AxisymmetricEfgBody {
 public:
  AxisymmetricEfgBody(const RectangleDomain& domain, int nodes_radial, int nodes_axial,
                      const MeshfreeParameters& meshfree, const CloudPerturbation& perturbation,
                      std::unique_ptr<const DieMaterialLaw> material,
                      Kinematics kinematics = Kinematics::Axisymmetric);
  ~AxisymmetricEfgBody();

  int dofCount() const { return 2 * cloud_->size(); }
  const NodeCloud& cloud() const { return *cloud_; }
  const MlsShapeFunctions& shapeFunctions() const { return *shapes_; }
  const std::vector<MaterialPoint>& points() const { return points_; }
  // The projection domains: background cells (cell index = cz * cellsRadial() + cr over the
  // domain) or, with nodal integration, one per node (index = node, nodes_radial x nodes_axial).
  int cellsRadial() const { return cells_radial_; }
  int cellsAxial() const { return cells_axial_; }
  // The projection domain that holds node `node`'s reference position.
  int cellOfNode(int node) const;
  bool nodalIntegration() const { return meshfree_.integration == DieIntegration::StabilizedNodal; }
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
  std::vector<MaterialPoint>& mutablePoints() { return points_; }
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
  double stiffnessScale() const;
  bool axisymmetric() const { return kinematics_ == Kinematics::Axisymmetric; }

  // alpha = factor * stiffnessScale() / h (h the nominal nodal spacing); returns its id.
  int addPenalty(DomainSide side, int component, double factor);
  PenaltyConstraint& penalty(int id) { return penalties_.at(id); }
  const PenaltyConstraint& penalty(int id) const { return penalties_.at(id); }
  // The force the constraint exerts on the body along its component [N] (full 360 degrees).
  double penaltyReaction(int id) const;

  // Tangent K at the committed state, including the penalties; pattern fixed at construction.
  const Eigen::SparseMatrix<double>& assembleTangent(long increment);
  // sum_q Bbar^T sigma dv at the committed state, plus (nodal integration) the accumulated
  // stabilization force.
  Eigen::VectorXd internalForce() const;
  // sum_p alpha w Phi^T (target + target_increment - u_c) over all constraints.
  Eigen::VectorXd penaltyForce(const std::vector<double>& target_increments) const;
  // Dead traction t (reference configuration) on one side [N], full 360 degrees.
  Eigen::VectorXd sideTraction(DomainSide side, const Eigen::Vector2d& traction) const;

  // Largest principal strain increment (magnitude) over the integration points, or (cell_mean) over
  // the background cells' volume-mean strain increments.
  StrainIncrementMeasure measureIncrement(const Eigen::VectorXd& du, bool cell_mean = false) const;
  // Advance the state by the nodal increment du: u += du, F, stress, equivalent strain.
  void commitIncrement(const Eigen::VectorXd& du, long increment);

  // Physical displacement u^h at a point with the given shape values.
  Eigen::Vector2d displacementAt(const ShapeValues& shape) const;
  // Sparse map from nodal parameters to the physical displacements at the points (2m x 2N).
  Eigen::SparseMatrix<double> displacementMap(const std::vector<ShapeValues>& shapes) const;
  // Small-strain tensor (r, z, theta) at reference point X from the total nodal parameters, with
  // the volumetric part replaced by its mean over the background cell `cell` when the
  // projection is on. Background cells only (asserted).
  Eigen::Matrix3d smallStrainAt(const Eigen::Vector2d& X, int cell) const;

 private:
  int cells_radial_ = 1, cells_axial_ = 1;
  struct Cell;
  struct PointKinematics;
  struct PointState {
    Eigen::Matrix3d F, sigma;
    double equivalent_strain = 0;
  };
  void buildCells();
  void buildPattern();
  void kinematics(const MaterialPoint& point, PointKinematics& k) const;
  void strainOperator(const Cell& cell, int q, const PointKinematics& k, Eigen::MatrixXd& B) const;
  void addGeometricStiffness(const Cell& cell, int q, const PointKinematics& k,
                             Eigen::MatrixXd& both, Eigen::MatrixXd& hoop) const;
  double stabilizationModulus(const MaterialPoint& point) const;
  void addStabilization(const Cell& cell, int q, Eigen::MatrixXd& both) const;
  Eigen::Matrix4d materialTangent(const MaterialPoint& point, double cell_jacobian) const;
  void assembleCells(size_t begin, size_t end, double* values, long increment) const;
  // Into `values`, K's value array: by search in the pattern, or through cell.positions.
  void scatterAdd(const std::vector<int>& dofs, const Eigen::MatrixXd& block, double* values) const;
  void scatterCell(const Cell& cell, const Eigen::MatrixXd& Kcell, double* values) const;
  void advanceCell(const Cell& cell, const Eigen::VectorXd& du, std::vector<PointState>* out,
                   bool cell_mean, StrainIncrementMeasure& measure) const;
  double cellJacobian(const Cell& cell) const;
  double weightOf(const Eigen::Vector2d& X, DomainSide side) const;

  Kinematics kinematics_;
  MeshfreeParameters meshfree_;
  std::unique_ptr<NodeCloud> cloud_;
  std::unique_ptr<MlsShapeFunctions> shapes_;
  std::unique_ptr<const DieMaterialLaw> material_;
  std::vector<MaterialPoint> points_;
  std::vector<Cell> cells_;
  // Per point (nodal integration): sum_s w_s D_s^T D_s of its sub-cells.
  std::vector<Eigen::MatrixXd> stabilization_gram_;
  Eigen::VectorXd stabilization_force_;  // accumulated c K_s du
  std::vector<PenaltyConstraint> penalties_;
  Eigen::SparseMatrix<double> K_;
  std::vector<double> penalty_values_;      // the penalty part of K's values (buildPattern)
  std::vector<double> second_half_values_;  // the second thread's cells (assembleTangent)
  bool pattern_built_ = false;
  Eigen::VectorXd u_;
};

}  // namespace flexdie
