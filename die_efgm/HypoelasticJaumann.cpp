#include "die_efgm/HypoelasticJaumann.hpp"

#include <string>

#include "base/Error.hpp"
#include "die_efgm/AxisymmetricVoigt.hpp"

namespace flexdie {

HypoelasticJaumann::HypoelasticJaumann(const HypoelasticMaterial& material) {
  if (!(material.E > 0) || !(material.nu > -1.0 && material.nu < 0.5))
    throw UserError("die hypoelastic material needs E > 0 and -1 < nu < 0.5, got E = " +
                    std::to_string(material.E) + ", nu = " + std::to_string(material.nu));
  mu_ = material.E / (2.0 * (1.0 + material.nu));
  lambda_ = material.E * material.nu / ((1.0 + material.nu) * (1.0 - 2.0 * material.nu));
}

Eigen::Matrix3d HypoelasticJaumann::elasticResponse(const Eigen::Matrix3d& strain) const {
  return lambda_ * strain.trace() * Eigen::Matrix3d::Identity() + 2.0 * mu_ * strain;
}

Eigen::Matrix3d HypoelasticJaumann::update(const Eigen::Matrix3d& sigma,
                                           const Eigen::Matrix3d& strain_increment,
                                           const Eigen::Matrix3d& spin_increment) const {
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  const Eigen::Matrix3d Q = (I - 0.5 * spin_increment).inverse() * (I + 0.5 * spin_increment);
  return Q * (sigma + elasticResponse(strain_increment)) * Q.transpose();
}

Eigen::Matrix4d HypoelasticJaumann::elasticTangent() const {
  Eigen::Matrix4d D = Eigen::Matrix4d::Zero();
  D.topLeftCorner<3, 3>().setConstant(lambda_);
  D.topLeftCorner<3, 3>().diagonal().array() += 2.0 * mu_;
  D(3, 3) = mu_;
  return D;
}

Eigen::Matrix4d HypoelasticJaumann::tangent(const Eigen::Matrix3d& sigma) const {
  return elasticTangent() - voigt::stressCorrection(sigma);
}

Eigen::Matrix3d HypoelasticJaumann::updatedStress(const Eigen::Matrix3d& sigma,
                                                  const Eigen::Matrix3d& strain_increment,
                                                  const Eigen::Matrix3d& spin_increment,
                                                  const Eigen::Matrix3d&) const {
  return update(sigma, strain_increment, spin_increment);
}

Eigen::Matrix4d HypoelasticJaumann::spatialTangent(const Eigen::Matrix3d& sigma,
                                                   const Eigen::Matrix3d&) const {
  return tangent(sigma);
}

}  // namespace flexdie
