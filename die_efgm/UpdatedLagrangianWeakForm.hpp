// The die's weak form in the updated Lagrangian rate form (paper eq. 8, the V2 term, and eq. 17),
// per projection cell:
//   K = sum_q [ Bbar^T C Bbar + G^T Sigma G ] dv_q,   f_int = sum_q Bbar^T sigma dv_q,
// integrated over the current configuration of the material points q, with B the 2D strain
// operator (rows rr, zz, tt, rz):
//   eps_rr = d u_r/dr, eps_zz = d u_z/dz, eps_tt = u_r / r (axisymmetric; 0 in plane strain),
//   gamma_rz = d u_r/dz + d u_z/dr,
// C the material rate tangent (DieMaterialLaw) and Sigma the current Cauchy stress (geometric
// stiffness, including sigma_tt u_r^2 / r^2).
//
// Kernels are Lagrangian: the MLS shape functions and their reference gradients are computed
// once at the points' reference positions X; current gradients follow from the accumulated
// deformation gradient, d Phi/dx = F^{-T} d Phi/dX, with F = I + sum_I u_I (x) grad_X Phi_I:
// exactly the updated Lagrangian form for a kernel that deforms with the body (Chen, Pan, Wu et
// al. 1996), suited to rubber (no material separation); the support neighbourhoods never change,
// so the run stays valid as long as J > 0 everywhere (checked).
//
// Locking remedy (MeshfreeParameters::volumetric_projection): the volumetric part of the strain
// increment is projected onto a constant per cell (B-bar / mean dilatation, Hughes 1980; for a
// hyperelastic law the F-bar form F~ = (Jcell / J)^{1/3} F with Jcell the cell's volume ratio).
// One pressure-like constraint per cell against two displacement parameters per node.
#pragma once

#include <Eigen/Dense>
#include <vector>

#include "die_efgm/DieMaterialLaw.hpp"
#include "die_efgm/MaterialPoint.hpp"
#include "die_efgm/ProjectionCell.hpp"

namespace flexdie {

// The largest principal strain increment of a trial increment and where it occurs.
struct StrainIncrementMeasure {
  double largest = 0;
  int point = -1;
  double min_jacobian = 1;
};

class UpdatedLagrangianWeakForm {
 public:
  UpdatedLagrangianWeakForm(const DieMaterialLaw& law, Kinematics kinematics,
                            bool volumetric_projection);

  // A point at the committed state: current gradients d Phi/dx (2 x n), radius r, volume dv.
  struct PointKinematics {
    Eigen::Matrix2Xd grad;
    double radius = 0;
    double volume = 0;
  };
  // Buffers reused from cell to cell.
  struct Workspace {
    std::vector<PointKinematics> k;
    Eigen::MatrixXd B, Bstack, CB;
    std::vector<Eigen::Matrix3d> Fnew, deps, dspin;  // advanceCell, per point of the cell
    std::vector<double> vq;
    Eigen::VectorXd fcell, bbar;  // addCellForce, over cell.dofs
  };
  // The cell's tangent at the committed state over cell.dofs, in three parts: the material
  // Bbar^T C Bbar dv into Kcell, and per node pair the in-plane geometric part grad^T sigma grad dv
  // (acting alike on u_r and u_z) into `both` and the hoop part sigma_tt Phi Phi / r^2 dv (u_r
  // only) into `hoop`. `increment` names a non-positive Jacobian.
  void cellTangent(const ProjectionCell& cell, const std::vector<MaterialPoint>& points,
                   long increment, Workspace& work, Eigen::MatrixXd& Kcell, Eigen::MatrixXd& both,
                   Eigen::MatrixXd& hoop) const;
  // Kcell += both on u_r and u_z, + hoop on u_r.
  static void addNodePairParts(const Eigen::MatrixXd& both, const Eigen::MatrixXd& hoop,
                               Eigen::MatrixXd& Kcell);
  // f += f_int of the cell at the committed state (its entries at cell.dofs).
  void addCellForce(const ProjectionCell& cell, const std::vector<MaterialPoint>& points,
                    Workspace& work, Eigen::VectorXd& f) const;

  // A point's state after an increment.
  struct AdvancedPoint {
    Eigen::Matrix3d F, sigma;
    double equivalent_strain = 0;
  };
  // The cell's points advanced by the nodal increment du (into (*out)[point index] unless out
  // is null), and the largest principal strain increment into `measure`: of each point, or
  // (cell_mean) of the cell's volume mean.
  void advanceCell(const ProjectionCell& cell, const std::vector<MaterialPoint>& points,
                   const Eigen::VectorXd& du, std::vector<AdvancedPoint>* out, bool cell_mean,
                   Workspace& work, StrainIncrementMeasure& measure) const;

 private:
  void kinematics(const MaterialPoint& point, PointKinematics& k) const;
  void strainOperator(const ProjectionCell& cell, int q, const MaterialPoint& point,
                      const PointKinematics& k, Eigen::MatrixXd& B) const;
  void addGeometricStiffness(const ProjectionCell& cell, int q, const MaterialPoint& point,
                             const PointKinematics& k, Eigen::MatrixXd& both,
                             Eigen::MatrixXd& hoop) const;
  Eigen::Matrix4d materialTangent(const MaterialPoint& point, double cell_jacobian) const;
  double cellJacobian(const ProjectionCell& cell, const std::vector<MaterialPoint>& points) const;
  bool axisymmetric() const { return kinematics_ == Kinematics::Axisymmetric; }

  const DieMaterialLaw& law_;
  Kinematics kinematics_;
  bool volumetric_projection_;
};

}  // namespace flexdie
