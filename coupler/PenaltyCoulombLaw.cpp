#include "coupler/PenaltyCoulombLaw.hpp"

#include <algorithm>
#include <cmath>

namespace flexdie {

Eigen::Vector2d PenaltyCoulombLaw::forceDirection(const ContactForceState& c,
                                                  const Eigen::Vector2d& n,
                                                  const Eigen::Vector2d& t) const {
  if (c.state == ContactState::Slip) return n - c.slip_sign * mu_ * t;
  return n;
}

Eigen::Matrix2d PenaltyCoulombLaw::tangent(const ContactForceState& c, const Eigen::Vector2d& n,
                                           const Eigen::Vector2d& t,
                                           const Eigen::Vector2d& w) const {
  Eigen::Matrix2d E = c.beta_n * forceDirection(c, n, t) * w.transpose();
  if (c.state == ContactState::Stick) E += c.beta_t * t * t.transpose();
  return E;
}

Eigen::Vector2d PenaltyCoulombLaw::gapForce(const ContactForceState& c, double gap, double r_est,
                                            const Eigen::Vector2d& n,
                                            const Eigen::Vector2d& t) const {
  return -c.beta_n * gap / r_est * forceDirection(c, n, t);
}

// eqs. (13)-(16).
void PenaltyCoulombLaw::forceIncrements(ContactForceState& c, double gap, double r_est) const {
  c.dlambda_n = -c.beta_n * (c.dgap_n + gap / r_est);
  c.dlambda_t = c.state == ContactState::Stick
                    ? -c.beta_t * c.dgap_t
                    : -c.slip_sign * mu_ * (c.lambda_n + c.dlambda_n) - c.lambda_t;
}

double PenaltyCoulombLaw::separationFraction(const ContactForceState& c) const {
  if (c.lambda_n + c.dlambda_n < 0 && c.lambda_n > 0) return c.lambda_n / -c.dlambda_n;
  return 1;
}

// |lambda_t + r dlambda_t| = mu (lambda_n + r dlambda_n) on the side s of the trial's tangential
// force: r = (s mu lambda_n - lambda_t) / (dlambda_t - s mu dlambda_n).
double PenaltyCoulombLaw::stickSlipFraction(const ContactForceState& c) const {
  if (!(mu_ > 0) || c.state != ContactState::Stick) return 1;
  const double lt = c.lambda_t + c.dlambda_t, ln = c.lambda_n + c.dlambda_n;
  if (std::abs(lt) <= mu_ * ln) return 1;
  const double s = lt > 0 ? 1.0 : -1.0;
  const double r = (s * mu_ * c.lambda_n - c.lambda_t) / (c.dlambda_t - s * mu_ * c.dlambda_n);
  return std::clamp(r, 0.0, 1.0);
}

void PenaltyCoulombLaw::land(ContactForceState& c, double r) const {
  c.lambda_n += r * c.dlambda_n;
  c.lambda_t += r * c.dlambda_t;
  const double scale = std::abs(c.dlambda_n) + std::abs(c.lambda_n);
  if (c.lambda_n <= 1e-9 * scale) {
    c.state = ContactState::Free;  // landed where the force vanishes
    c.lambda_n = c.lambda_t = 0;
  } else if (mu_ > 0 && c.state == ContactState::Stick &&
             std::abs(c.lambda_t) >= mu_ * c.lambda_n * (1 - 1e-9)) {
    c.state = ContactState::Slip;  // landed on the friction cone
    c.slip_sign = c.lambda_t > 0 ? -1 : 1;
  }
  if (c.state == ContactState::Slip) c.lambda_t = -c.slip_sign * mu_ * c.lambda_n;
}

}  // namespace flexdie
