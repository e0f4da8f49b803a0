#include "die_efgm/UpdatedLagrangianWeakForm.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "base/Error.hpp"
#include "die_efgm/AxisymmetricVoigt.hpp"

namespace flexdie {

UpdatedLagrangianWeakForm::UpdatedLagrangianWeakForm(const DieMaterialLaw& law,
                                                     Kinematics kinematics,
                                                     bool volumetric_projection)
    : law_(law), kinematics_(kinematics), volumetric_projection_(volumetric_projection) {}

void UpdatedLagrangianWeakForm::kinematics(const MaterialPoint& p, PointKinematics& k) const {
  const Eigen::Matrix2d Finv_t = p.F.topLeftCorner<2, 2>().inverse().transpose();
  const int n = int(p.shape.nodes.size());
  k.grad.resize(2, n);
  for (int a = 0; a < n; ++a)
    k.grad.col(a) = Finv_t * Eigen::Vector2d(p.shape.dphi_dr(a), p.shape.dphi_dz(a));
  k.radius = axisymmetric() ? p.X(0) * p.F(2, 2) : 1.0;
  k.volume = p.weight * p.F.determinant();
}

void UpdatedLagrangianWeakForm::strainOperator(const ProjectionCell& cell, int q,
                                               const MaterialPoint& p, const PointKinematics& k,
                                               Eigen::MatrixXd& B) const {
  B.setZero(4, 2 * cell.nodes.size());
  for (size_t a = 0; a < p.shape.nodes.size(); ++a) {
    const int c = 2 * cell.local[q][a];
    B(0, c) = k.grad(0, a);
    B(1, c + 1) = k.grad(1, a);
    B(3, c) = k.grad(1, a);
    B(3, c + 1) = k.grad(0, a);
    if (axisymmetric()) B(2, c) = p.shape.phi(a) / k.radius;
  }
}

double UpdatedLagrangianWeakForm::cellJacobian(const ProjectionCell& cell,
                                               const std::vector<MaterialPoint>& points) const {
  double volume = 0, reference = 0;
  for (int q : cell.points) {
    volume += points[q].weight * points[q].F.determinant();
    reference += points[q].weight;
  }
  return volume / reference;
}

// C at the point, of its F-bar deformation gradient when the projection is on.
Eigen::Matrix4d UpdatedLagrangianWeakForm::materialTangent(const MaterialPoint& p,
                                                           double cell_jacobian) const {
  Eigen::Matrix3d F = p.F;
  if (volumetric_projection_) F *= std::cbrt(cell_jacobian / F.determinant());
  return law_.spatialTangent(p.sigma, F);
}

// Geometric stiffness of point q: grad(du)^T sigma grad(du) in plane (both components, into
// `both` per node pair) and sigma_tt u_r^2 / r^2 in hoop (into `hoop`, u_r only).
void UpdatedLagrangianWeakForm::addGeometricStiffness(const ProjectionCell& cell, int q,
                                                      const MaterialPoint& p,
                                                      const PointKinematics& k,
                                                      Eigen::MatrixXd& both,
                                                      Eigen::MatrixXd& hoop) const {
  const Eigen::Matrix2d s = k.volume * p.sigma.topLeftCorner<2, 2>();
  const Eigen::Matrix2Xd sg = s * k.grad;
  const double h = axisymmetric() ? k.volume * p.sigma(2, 2) / (k.radius * k.radius) : 0.0;
  const std::vector<int>& local = cell.local[q];
  const Eigen::Index n = Eigen::Index(local.size());
  if (cell.local_is_identity[size_t(q)]) {  // the point's nodes are the cell's (nodal integration)
    both.noalias() += k.grad.transpose() * sg;
    if (h != 0.0) hoop.noalias() += h * (p.shape.phi * p.shape.phi.transpose());
    return;
  }
  const Eigen::MatrixXd gs = k.grad.transpose() * sg;
  for (Eigen::Index b = 0; b < n; ++b)
    for (Eigen::Index a = 0; a < n; ++a) {
      both(local[a], local[b]) += gs(a, b);
      hoop(local[a], local[b]) += h * p.shape.phi(a) * p.shape.phi(b);
    }
}

void UpdatedLagrangianWeakForm::cellTangent(const ProjectionCell& cell,
                                            const std::vector<MaterialPoint>& points,
                                            long increment, Workspace& work, Eigen::MatrixXd& Kcell,
                                            Eigen::MatrixXd& both, Eigen::MatrixXd& hoop) const {
  std::vector<PointKinematics>& k = work.k;
  const int nq = int(cell.points.size()), nd = int(cell.dofs.size());
  k.resize(nq);
  work.Bstack.setZero(4 * nq, nd);
  Eigen::VectorXd bbar = Eigen::VectorXd::Zero(nd);
  double volume = 0;
  for (int q = 0; q < nq; ++q) {
    const MaterialPoint& p = points[cell.points[q]];
    kinematics(p, k[q]);
    if (!(k[q].volume > 0))
      throw NumericalBreakdown("die: non-positive Jacobian at " +
                               materialPointName(cell.points[q], p) + ", increment " +
                               std::to_string(increment));
    strainOperator(cell, q, p, k[q], work.B);
    work.Bstack.middleRows(4 * q, 4) = work.B;
    bbar += k[q].volume * (work.B.row(0) + work.B.row(1) + work.B.row(2)).transpose();
    volume += k[q].volume;
  }
  bbar /= volume;
  const double jacobian = cellJacobian(cell, points);
  work.CB.resize(4 * nq, nd);
  for (int q = 0; q < nq; ++q) {
    auto Bq = work.Bstack.middleRows(4 * q, 4);
    if (volumetric_projection_) {
      const Eigen::RowVectorXd correction =
          (bbar.transpose() - (Bq.row(0) + Bq.row(1) + Bq.row(2))) / 3.0;
      for (int row = 0; row < 3; ++row) Bq.row(row) += correction;
    }
    work.CB.middleRows(4 * q, 4) =
        k[q].volume * materialTangent(points[cell.points[q]], jacobian) * Bq;
  }
  Kcell.noalias() = work.Bstack.transpose() * work.CB;
  const Eigen::Index nc = Eigen::Index(cell.nodes.size());
  both.setZero(nc, nc);
  hoop.setZero(nc, nc);
  for (int q = 0; q < nq; ++q)
    addGeometricStiffness(cell, q, points[cell.points[q]], k[q], both, hoop);
}

void UpdatedLagrangianWeakForm::addNodePairParts(const Eigen::MatrixXd& both,
                                                 const Eigen::MatrixXd& hoop,
                                                 Eigen::MatrixXd& Kcell) {
  for (Eigen::Index b = 0; b < both.cols(); ++b)
    for (Eigen::Index a = 0; a < both.rows(); ++a) {
      Kcell(2 * a, 2 * b) += both(a, b) + hoop(a, b);
      Kcell(2 * a + 1, 2 * b + 1) += both(a, b);
    }
}

// f = sum_q Bbar^T s dv = sum_q [B^T s + (bbar - b) tr(s)/3] dv, bbar the cell mean of b. Per
// node a of the point, B^T s is (g_r s_rr + g_z s_rz + Phi s_tt / r, g_z s_zz + g_r s_rz) and b
// is (g_r + Phi / r, g_z), g the current gradient of Phi_a (strainOperator's rows).
void UpdatedLagrangianWeakForm::addCellForce(const ProjectionCell& cell,
                                             const std::vector<MaterialPoint>& points,
                                             Workspace& work, Eigen::VectorXd& f) const {
  if (work.k.empty()) work.k.resize(1);
  PointKinematics& k = work.k.front();
  const Eigen::Index nd = Eigen::Index(cell.dofs.size());
  work.fcell.setZero(nd);
  if (volumetric_projection_) work.bbar.setZero(nd);
  double volume = 0, pressure_volume = 0;
  for (int q = 0; q < int(cell.points.size()); ++q) {
    const MaterialPoint& p = points[cell.points[q]];
    kinematics(p, k);
    const Eigen::Matrix3d& s = p.sigma;
    const double mean = s.trace() / 3.0;
    const double hoop = axisymmetric() ? 1.0 / k.radius : 0.0;
    for (size_t a = 0; a < p.shape.nodes.size(); ++a) {
      const Eigen::Index c = 2 * cell.local[size_t(q)][a];
      const double gr = k.grad(0, Eigen::Index(a)), gz = k.grad(1, Eigen::Index(a));
      const double t = p.shape.phi(Eigen::Index(a)) * hoop;
      double fr = gr * s(0, 0) + gz * s(0, 1) + t * s(2, 2), fz = gz * s(1, 1) + gr * s(0, 1);
      if (volumetric_projection_) {
        fr -= mean * (gr + t);
        fz -= mean * gz;
        work.bbar(c) += k.volume * (gr + t);
        work.bbar(c + 1) += k.volume * gz;
      }
      work.fcell(c) += k.volume * fr;
      work.fcell(c + 1) += k.volume * fz;
    }
    volume += k.volume;
    pressure_volume += k.volume * mean;
  }
  if (volumetric_projection_) work.fcell += work.bbar * (pressure_volume / volume);
  for (Eigen::Index i = 0; i < nd; ++i) f(cell.dofs[size_t(i)]) += work.fcell(i);
}

// Per point of the cell: dF = sum du_I (x) grad_X Phi_I (+ du_r / R in hoop), the midpoint
// velocity-gradient increment dL = dF F_mid^{-1}; the cell mean of tr(d eps) replaces each
// point's own (B-bar), then the material law advances the stress.
void UpdatedLagrangianWeakForm::advanceCell(const ProjectionCell& cell,
                                            const std::vector<MaterialPoint>& points,
                                            const Eigen::VectorXd& du,
                                            std::vector<AdvancedPoint>* out, bool cell_mean,
                                            Workspace& work,
                                            StrainIncrementMeasure& measure) const {
  const int nq = int(cell.points.size());
  work.Fnew.resize(size_t(nq));
  work.deps.resize(size_t(nq));
  work.dspin.resize(size_t(nq));
  work.vq.resize(size_t(nq));
  std::vector<Eigen::Matrix3d>&Fnew = work.Fnew, &deps = work.deps, &dspin = work.dspin;
  std::vector<double>& vq = work.vq;
  double theta_volume = 0, mid_volume = 0, new_volume = 0, reference = 0;
  for (int q = 0; q < nq; ++q) {
    const MaterialPoint& p = points[cell.points[q]];
    Eigen::Matrix3d dF = Eigen::Matrix3d::Zero();
    double dur = 0;
    for (size_t a = 0; a < p.shape.nodes.size(); ++a) {
      const Eigen::Vector2d dua = du.segment<2>(2 * p.shape.nodes[a]);
      dF.topLeftCorner<2, 2>() += dua * Eigen::RowVector2d(p.shape.dphi_dr(a), p.shape.dphi_dz(a));
      dur += p.shape.phi(a) * dua(0);
    }
    if (axisymmetric()) dF(2, 2) = dur / p.X(0);
    Fnew[q] = p.F + dF;
    const Eigen::Matrix3d Fmid = p.F + 0.5 * dF;
    const Eigen::Matrix3d dL = dF * Fmid.inverse();
    deps[q] = 0.5 * (dL + dL.transpose());
    dspin[q] = 0.5 * (dL - dL.transpose());
    const double vmid = p.weight * Fmid.determinant();
    vq[q] = vmid;
    const double jnew = Fnew[q].determinant();
    measure.min_jacobian = std::min(measure.min_jacobian, jnew);
    theta_volume += vmid * deps[q].trace();
    mid_volume += vmid;
    new_volume += p.weight * jnew;
    reference += p.weight;
  }
  const double theta = theta_volume / mid_volume, cell_jacobian = new_volume / reference;
  Eigen::Matrix3d mean = Eigen::Matrix3d::Zero();
  for (int q = 0; q < nq; ++q) {
    const int index = cell.points[q];
    Eigen::Matrix3d e = deps[q];
    if (volumetric_projection_) e += (theta - e.trace()) / 3.0 * Eigen::Matrix3d::Identity();
    if (cell_mean) {
      mean += vq[q] / mid_volume * e;
    } else if (const double largest = voigt::largestPrincipal(e); largest > measure.largest) {
      measure.largest = largest;
      measure.point = index;
    }
    if (!out) continue;
    AdvancedPoint& p = (*out)[index];
    const Eigen::Matrix3d dev = e - e.trace() / 3.0 * Eigen::Matrix3d::Identity();
    p.equivalent_strain =
        points[index].equivalent_strain + std::sqrt(2.0 / 3.0 * dev.squaredNorm());
    p.F = Fnew[q];
    Eigen::Matrix3d F = Fnew[q];  // F-bar
    if (volumetric_projection_) F *= std::cbrt(cell_jacobian / F.determinant());
    p.sigma = law_.updatedStress(points[index].sigma, e, dspin[q], F);
  }
  if (cell_mean && voigt::largestPrincipal(mean) > measure.largest) {
    measure.largest = voigt::largestPrincipal(mean);
    measure.point = cell.points[nq / 2];  // the cell's central point names it
  }
}

}  // namespace flexdie
