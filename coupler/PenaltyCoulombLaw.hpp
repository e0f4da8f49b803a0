// The penalty-Coulomb contact law of one contact point (paper section 3.2, eqs. 13-16), in the
// local frame (n, t) of its master at the contact point; the search (which master, n, t, the
// gap) and the state machine (when a point switches) are NodeToSegmentContact's.
//
//   contact force on the slave  f_s = lambda_n n + lambda_t t  (lambda_n >= 0 compressive)
//   stick:  d(lambda_n) = -beta_n (dg_n + g0 / r_est),  d(lambda_t) = -beta_t dg_t
//   slip:   d(lambda_n) as above,  lambda_t + d(lambda_t) = -s mu (lambda_n + d(lambda_n))
// with dg_n, dg_t the relative motion along n and t (eq. 12), g0 the gap at the increment's
// start closed within it (eq. 13's gap-rate term, divided by the residual step fraction r_est
// like every correction, base/ResidualForceCorrection.hpp) and s the slip direction. On the
// point displacements this is the force increment  fc - E du_rel  with          (eqs. 13-16)
//   E_stick = beta_n n w^T + beta_t t t^T,  E_slip = beta_n (n - s mu t) w^T  (non-symmetric),
// w the gap's rate direction (dg_n = w . du_rel; NodeToSegmentContact: w = n but inside a
// segment of a master with smoothed normals),
//   fc = -beta_n g0 / r_est m,  m = n (stick) or n - s mu t (slip).
// Step limits (R-minimum, docs/architecture.md): r4's force part, an active point whose normal
// force the trial would take below zero, lambda_n / -d(lambda_n); r5, a sticking point that the
// trial would take onto the friction cone |lambda_t + r d(lambda_t)| = mu (lambda_n + r
// d(lambda_n)), solved in closed form. Every function is pure but land(), which advances the
// point's force.
#pragma once

#include <Eigen/Dense>

namespace flexdie {

enum class ContactState { Free, Stick, Slip };

// One contact point's force state and its trial increment (r = 1) in the local frame (n, t).
struct ContactForceState {
  ContactState state = ContactState::Free;
  double lambda_n = 0, lambda_t = 0;    // total contact force on the slave along n, t [N]
  int slip_sign = 0;                    // s: +1 slides along +t relative to the master, -1 along -t
  double beta_n = 0, beta_t = 0;        // normal and tangential penalties [N/mm]
  double dgap_n = 0, dgap_t = 0;        // relative motion along n, t of the trial (eq. 12) [mm]
  double dlambda_n = 0, dlambda_t = 0;  // force increments of the trial [N]
};

class PenaltyCoulombLaw {
 public:
  explicit PenaltyCoulombLaw(double friction) : mu_(friction) {}
  double friction() const { return mu_; }
  bool frictional() const { return mu_ > 0; }

  // A point coming into contact sticks where there is friction and slips where there is none.
  ContactState touchState() const { return mu_ > 0 ? ContactState::Stick : ContactState::Slip; }
  // m = n (stick) or n - s mu t (slip): the direction of the normal penalty's force.
  Eigen::Vector2d forceDirection(const ContactForceState& c, const Eigen::Vector2d& n,
                                 const Eigen::Vector2d& t) const;
  // E: the tangent of the force increment against the relative motion (eqs. 14-16), with the
  // gap's rate direction w (dg_n = w . du_rel; w = n where the gap is measured along n).
  Eigen::Matrix2d tangent(const ContactForceState& c, const Eigen::Vector2d& n,
                          const Eigen::Vector2d& t, const Eigen::Vector2d& w) const;
  // True when E is not symmetric (a slipping point with friction).
  bool unsymmetric(const ContactForceState& c) const {
    return c.state == ContactState::Slip && mu_ > 0;
  }
  // fc = -beta_n g0 / r_est m: the force that closes the gap g0 within the increment (eq. 13).
  Eigen::Vector2d gapForce(const ContactForceState& c, double gap, double r_est,
                           const Eigen::Vector2d& n, const Eigen::Vector2d& t) const;
  // d(lambda_n), d(lambda_t) of an active point from its dgap_n, dgap_t and the gap term.
  void forceIncrements(ContactForceState& c, double gap, double r_est) const;
  // r4's force part: lambda_n / -d(lambda_n) when the trial takes a compressive normal force
  // below zero, else 1.
  double separationFraction(const ContactForceState& c) const;
  // r5: the fraction of the trial at which a sticking point reaches the friction cone; 1 if it
  // stays inside within the trial, 0 if it is on or beyond the cone and pushed outward.
  double stickSlipFraction(const ContactForceState& c) const;
  // The point's force advanced by r times its trial increments; it leaves contact where its
  // normal force vanishes and slips where it reaches the friction cone.
  void land(ContactForceState& c, double r) const;

 private:
  double mu_;
};

}  // namespace flexdie
