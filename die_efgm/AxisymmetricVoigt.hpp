// Voigt notation of the axisymmetric tensors of the die. Tensor indices are (r, z, theta) =
// (0, 1, 2); a symmetric tensor with zero r-theta and z-theta parts is the 4-vector
// [rr, zz, tt, rz]. Strain vectors use the engineering shear gamma_rz = 2 eps_rz, so the Voigt
// product sigma . eps is the work density and a fourth-order c_ijkl maps to C(a, b) =
// c(i_a, j_a, k_b, l_b).
#pragma once

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace flexdie::voigt {

inline constexpr int kRow[4] = {0, 1, 2, 0};
inline constexpr int kCol[4] = {0, 1, 2, 1};

inline Eigen::Vector4d fromTensor(const Eigen::Matrix3d& t) {
  return Eigen::Vector4d(t(0, 0), t(1, 1), t(2, 2), t(0, 1));
}

inline Eigen::Matrix3d toTensor(const Eigen::Vector4d& v) {
  Eigen::Matrix3d t = Eigen::Matrix3d::Zero();
  t(0, 0) = v(0);
  t(1, 1) = v(1);
  t(2, 2) = v(2);
  t(0, 1) = t(1, 0) = v(3);
  return t;
}

// C(a, b) = c(i_a, j_a, k_b, l_b) for a fourth-order tensor given as a callable c(i, j, k, l).
template <class FourthOrder>
Eigen::Matrix4d fromFourthOrder(const FourthOrder& c) {
  Eigen::Matrix4d C;
  for (int a = 0; a < 4; ++a)
    for (int b = 0; b < 4; ++b) C(a, b) = c(kRow[a], kCol[a], kRow[b], kCol[b]);
  return C;
}

// The stress-dependent part of the rate tangent, 1/2 (d_ik s_jl + d_il s_jk + s_ik d_jl +
// s_il d_jk): the Jaumann-to-Truesdell correction (the paper's F in eq. 17).
inline Eigen::Matrix4d stressCorrection(const Eigen::Matrix3d& s) {
  return fromFourthOrder([&s](int i, int j, int k, int l) {
    const double dik = i == k, dil = i == l, djl = j == l, djk = j == k;
    return 0.5 * (dik * s(j, l) + dil * s(j, k) + s(i, k) * djl + s(i, l) * djk);
  });
}

// Largest |eigenvalue| of a symmetric 3x3 tensor. The die's tensors have zero r-theta and
// z-theta parts: then |t_tt| or, of the in-plane block, |m| + sqrt(((t_rr - t_zz)/2)^2 + t_rz^2)
// with m = (t_rr + t_zz)/2.
inline double largestPrincipal(const Eigen::Matrix3d& t) {
  if (t(0, 2) != 0.0 || t(1, 2) != 0.0 || t(2, 0) != 0.0 || t(2, 1) != 0.0) {
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(t, Eigen::EigenvaluesOnly);
    return eigen.eigenvalues().cwiseAbs().maxCoeff();
  }
  const double m = 0.5 * (t(0, 0) + t(1, 1)), h = 0.5 * (t(0, 0) - t(1, 1));
  const double in_plane = std::abs(m) + std::hypot(h, 0.5 * (t(0, 1) + t(1, 0)));
  return std::max(in_plane, std::abs(t(2, 2)));
}

}  // namespace flexdie::voigt
