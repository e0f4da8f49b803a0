#include "die_efgm/MooneyRivlin.hpp"

#include <cmath>
#include <string>

#include "base/Error.hpp"
#include "die_efgm/AxisymmetricVoigt.hpp"

namespace flexdie {

MooneyRivlin::MooneyRivlin(const MooneyRivlinMaterial& material)
    : c10_(material.C10),
      c01_(material.C01),
      kappa_(material.bulk_modulus),
      volumetric_(material.volumetric) {
  if (!(kappa_ > 0) || !(c10_ + c01_ > 0) || c10_ < 0 || c01_ < 0)
    throw UserError(
        "die Mooney-Rivlin material needs C10, C01 >= 0, C10 + C01 > 0 and a bulk "
        "modulus > 0, got C10 = " +
        std::to_string(c10_) + ", C01 = " + std::to_string(c01_) +
        ", kappa = " + std::to_string(kappa_));
}

double MooneyRivlin::youngsModulus() const {
  const double G = shearModulus();
  return 9.0 * kappa_ * G / (3.0 * kappa_ + G);
}

Eigen::Matrix3d MooneyRivlin::kirchhoffStress(const Eigen::Matrix3d& F) const {
  const double J = F.determinant();
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  const Eigen::Matrix3d bbar = std::pow(J, -2.0 / 3.0) * F * F.transpose();
  const double I1bar = bbar.trace();
  const Eigen::Matrix3d t = 2.0 * ((c10_ + c01_ * I1bar) * bbar - c01_ * bbar * bbar);
  return t - t.trace() / 3.0 * I + volumetricKirchhoff(J) * I;
}

double MooneyRivlin::volumetricKirchhoff(double J) const {
  return volumetric_ == MooneyRivlinMaterial::Volumetric::SimoTaylor ? 0.5 * kappa_ * (J * J - 1.0)
                                                                     : kappa_ * J * (J - 1.0);
}

Eigen::Matrix3d MooneyRivlin::cauchyStress(const Eigen::Matrix3d& F) const {
  return kirchhoffStress(F) / F.determinant();
}

Eigen::Matrix4d MooneyRivlin::tangent(const Eigen::Matrix3d& F) const {
  const double J = F.determinant();
  const Eigen::Matrix3d tau = kirchhoffStress(F);
  const double eps = 1e-6;
  Eigen::Matrix4d C;
  for (int b = 0; b < 4; ++b) {
    const int k = voigt::kRow[b], l = voigt::kCol[b];
    Eigen::Matrix3d E = Eigen::Matrix3d::Zero();
    E(k, l) += 0.5;
    E(l, k) += 0.5;
    const Eigen::Matrix3d dtau =
        (kirchhoffStress(F + eps * E * F) - kirchhoffStress(F - eps * E * F)) / (2.0 * eps);
    // Column b holds c(., ., k, l); the engineering-shear column (k != l) is the same number
    // because the perturbation E is the symmetric unit of eps_kl + eps_lk.
    C.col(b) = voigt::fromTensor(dtau);
  }
  return (C - voigt::stressCorrection(tau)) / J;
}

Eigen::Matrix3d MooneyRivlin::updatedStress(const Eigen::Matrix3d&, const Eigen::Matrix3d&,
                                            const Eigen::Matrix3d&,
                                            const Eigen::Matrix3d& F) const {
  return cauchyStress(F);
}

Eigen::Matrix4d MooneyRivlin::spatialTangent(const Eigen::Matrix3d&,
                                             const Eigen::Matrix3d& F) const {
  return tangent(F);
}

}  // namespace flexdie
