// Residual-force correction of the static-explicit scheme (R-minimum, paper section 3.3): the
// out-of-balance force of the committed state (sheet, die) and the gap of an active contact
// point (eq. 13) are corrections, not rates. The coupler scales the whole trial by r_min, so
// each enters divided by r_est, the r_min of the last committed increment clamped to
// [numerics.residual_step_fraction_floor, 1] (by default [0.02, 1]): a step r then removes
// r / r_est of it, about all of it when the step is about the last one's size. One rule for
// every participant and the contact, so that their corrections stay consistent.
#pragma once

#include <algorithm>

namespace flexdie {

// The smallest residual step fraction on the wire (BeginIncrement.residual_step_fraction).
inline constexpr double kResidualStepFractionFloor = 0.02;

// The residual step fraction (BeginIncrement.residual_step_fraction on the wire, r_est in
// docs/protocol.md): the divisor of a correction term in the trial right-hand side. `floor`:
// numerics.residual_step_fraction_floor, at least kResidualStepFractionFloor.
inline double residualStepFraction(double last_r_min, double floor = kResidualStepFractionFloor) {
  return std::clamp(last_r_min, floor, 1.0);
}

}  // namespace flexdie
