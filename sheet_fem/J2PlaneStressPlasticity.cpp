#include "sheet_fem/J2PlaneStressPlasticity.hpp"

#include <cmath>
#include <limits>

#include "base/Error.hpp"

namespace flexdie {

namespace {

const Eigen::Matrix3d& misesMatrix() {
  static const Eigen::Matrix3d P =
      (Eigen::Matrix3d() << 1, -0.5, 0, -0.5, 1, 0, 0, 0, 3).finished();
  return P;
}

}  // namespace

J2PlaneStressPlasticity::J2PlaneStressPlasticity(const ElastoplasticMaterial& material,
                                                 double shear_factor)
    : hardening_(makeHardeningLaw(material.hardening)), E_(material.E), nu_(material.nu) {
  if (!(E_ > 0) || !(nu_ > -1 && nu_ < 0.5)) {
    throw UserError("sheet material needs E > 0 and -1 < nu < 0.5 (got E = " + std::to_string(E_) +
                    ", nu = " + std::to_string(nu_) + ")");
  }
  const double c = E_ / (1 - nu_ * nu_);
  C_ << c, c * nu_, 0, c * nu_, c, 0, 0, 0, shear_factor * E_ / (2 * (1 + nu_));
}

double J2PlaneStressPlasticity::equivalentStress(const Eigen::Vector3d& s) {
  return std::sqrt(std::max(0.0, s.dot(misesMatrix() * s)));
}

Eigen::Vector3d J2PlaneStressPlasticity::flowDirection(const Eigen::Vector3d& s) {
  const double sb = equivalentStress(s);
  if (sb <= 0) return Eigen::Vector3d::Zero();
  return misesMatrix() * s / sb;
}

double J2PlaneStressPlasticity::yieldFunction(const MaterialPointState& state) const {
  return equivalentStress(state.stress) - hardening_->yieldStress(state.epsp);
}

bool J2PlaneStressPlasticity::onYieldSurface(const MaterialPointState& state,
                                             double tolerance) const {
  return yieldFunction(state) >= -tolerance * hardening_->yieldStress(state.epsp);
}

Eigen::Matrix3d J2PlaneStressPlasticity::tangent(const MaterialPointState& state) const {
  if (!state.plastic) return C_;
  const Eigen::Vector3d a = flowDirection(state.stress);
  const Eigen::Vector3d Ca = C_ * a;
  return C_ - Ca * Ca.transpose() / (a.dot(Ca) + hardening_->slope(state.epsp));
}

bool J2PlaneStressPlasticity::isLoading(const MaterialPointState& state,
                                        const Eigen::Vector3d& strain_increment) const {
  return flowDirection(state.stress).dot(C_ * strain_increment) > 0;
}

double J2PlaneStressPlasticity::yieldFraction(const MaterialPointState& state,
                                              const Eigen::Vector3d& ds) const {
  const Eigen::Matrix3d& P = misesMatrix();
  const double sy = hardening_->yieldStress(state.epsp);
  const double a = ds.dot(P * ds);
  const double b = 2 * state.stress.dot(P * ds);
  const double c = state.stress.dot(P * state.stress) - sy * sy;
  if (a <= 0) return std::numeric_limits<double>::infinity();
  if (c >= 0) {
    // On (or just beyond) the surface: moving outward it yields at once; moving inward (elastic
    // unloading) it crosses the surface again at the far root.
    if (b >= 0) return 0.0;
    return (-b + std::sqrt(std::max(0.0, b * b - 4 * a * c))) / (2 * a);
  }
  // c < 0 < a: one positive root; the cancellation-free form of (-b + sqrt(b^2 - 4ac)) / 2a.
  const double disc = std::sqrt(b * b - 4 * a * c);
  return b >= 0 ? -2 * c / (b + disc) : (-b + disc) / (2 * a);
}

MaterialPointState J2PlaneStressPlasticity::plasticRateStep(const MaterialPointState& start,
                                                            const Eigen::Vector3d& de) const {
  // eq. (10), forward Euler from the start state.
  const Eigen::Vector3d a = flowDirection(start.stress);
  const Eigen::Vector3d Ca = C_ * a;
  const double denominator = a.dot(Ca) + hardening_->slope(start.epsp);
  const double dlambda = Ca.dot(de) / denominator;
  MaterialPointState out = start;
  if (dlambda <= 0) {  // not loading after all: elastic (never a negative plastic multiplier)
    out.stress += C_ * de;
    out.plastic = false;
    return out;
  }
  out.stress += C_ * de - dlambda * Ca;
  out.epsp += dlambda;
  out.plastic = true;
  return correctDrift(out);
}

MaterialPointUpdate J2PlaneStressPlasticity::update(const MaterialPointState& start,
                                                    const Eigen::Vector3d& de) const {
  MaterialPointUpdate result;
  MaterialPointState s = start;
  if (s.plastic && isLoading(s, de)) {
    result.yield_fraction = 0;
    s = plasticRateStep(s, de);
  } else {
    s.plastic = false;
    const Eigen::Vector3d ds = C_ * de;
    const double r = yieldFraction(s, ds);
    if (r >= 1) {
      s.stress += ds;
    } else {
      // Elastic up to the surface, then plastic for the rest of the increment.
      result.yield_fraction = r;
      s.stress += r * ds;
      s = plasticRateStep(s, (1 - r) * de);
    }
  }
  result.thickness_strain_increment = thicknessStrainIncrement(de, s.stress - start.stress);
  result.state = s;
  return result;
}

MaterialPointState J2PlaneStressPlasticity::correctDrift(const MaterialPointState& state) const {
  MaterialPointState s = state;
  for (int iteration = 0; iteration < 20; ++iteration) {
    const double sy = hardening_->yieldStress(s.epsp);
    const double f = equivalentStress(s.stress) - sy;
    if (std::abs(f) <= 1e-12 * sy) break;
    if (f < 0) {
      // Inside the surface: scale back radially (no change of epsp).
      s.stress *= sy / equivalentStress(s.stress);
      continue;
    }
    const Eigen::Vector3d a = flowDirection(s.stress);
    const Eigen::Vector3d Ca = C_ * a;
    const double dlambda = f / (a.dot(Ca) + hardening_->slope(s.epsp));
    s.stress -= dlambda * Ca;
    s.epsp += dlambda;
  }
  return s;
}

double J2PlaneStressPlasticity::thicknessStrainIncrement(const Eigen::Vector3d& de,
                                                         const Eigen::Vector3d& dsigma) const {
  return -(de(0) + de(1)) + (1 - 2 * nu_) / E_ * (dsigma(0) + dsigma(1));
}

double equivalentStrainIncrement(const Eigen::Vector3d& de) {
  const double q = de(0) * de(0) + de(0) * de(1) + de(1) * de(1) + 0.25 * de(2) * de(2);
  return 2.0 / std::sqrt(3.0) * std::sqrt(std::max(0.0, q));
}

}  // namespace flexdie
