// r6, the out-of-balance step limit (numerics.residual_tolerance; docs/validation-coupled.md,
// "Step control"). The static-explicit step leaves an out-of-balance force second order in the
// step: a step r after one of r_last that left the residual norm R_last leaves about
//   R(r) = R_last (r / r_last)^2,
// so the trial that leaves the tolerance is
//   r6 = r_last sqrt(tol / R_last),
// bounded to [shrink r_last, growth r_last] and to no less than floor times the other limits'
// step: the growth bound keeps a step after a small residual (an equilibrium iteration removed
// it) from jumping; the shrink bound and the floor keep a residual that the step did not make
// (what the residual-force correction left of the one before) from shrinking the step without
// end. The limit looks only back (no increment is redone): the residual of a step is known once
// it is committed. Which steps it observes is the coupler's choice (those a rate limit set).
#pragma once

#include <optional>

#include "coupler/RMinimumControl.hpp"

namespace flexdie {

class OutOfBalanceStepLimit {
 public:
  static constexpr double kGrowth = 1.5;
  static constexpr double kShrink = 0.5;
  static constexpr double kFloor = 0.5;

  // tolerance <= 0: no limit.
  explicit OutOfBalanceStepLimit(double tolerance, double growth = kGrowth, double shrink = kShrink,
                                 double floor = kFloor)
      : tolerance_(tolerance), growth_(growth), shrink_(shrink), floor_(floor) {}

  // The step r_last of the last increment that counts and the largest residual norm it left.
  void observe(double r_last, double residual) {
    r_last_ = r_last;
    residual_ = residual;
  }
  // r6 for the next trial, no shorter than floor x `r_others` (the smallest of the other limits):
  // a residual that does not fall with the step (one the step's linearisation did not make)
  // would otherwise shrink the step without end. None before the first observed step or without
  // a tolerance.
  std::optional<LimitCandidate> limit(double r_others) const;

  double stepObserved() const { return r_last_; }
  double residualObserved() const { return residual_; }

 private:
  double tolerance_;
  double growth_;
  double shrink_;
  double floor_;
  double r_last_ = 0;  // 0: nothing observed yet
  double residual_ = 0;
};

}  // namespace flexdie
