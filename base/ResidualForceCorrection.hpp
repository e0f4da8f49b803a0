// Residual-force correction of the static-explicit scheme (R-minimum, paper section 3.3): the
// out-of-balance force of the committed state (sheet, die) and the gap of an active contact
// point (eq. 13) are corrections, not rates. The coupler scales the whole trial by r_min, so
// each enters divided by the r_min of the last committed increment, clamped to [0.02, 1]: a step
// of about the last one's size then removes about all of it. One rule for every participant and
// the contact, so that their corrections stay consistent.
#pragma once

#include <algorithm>

namespace flexdie {

// The residual step fraction (BeginIncrement.residual_step_fraction on the wire, r_est in
// docs/protocol.md): the divisor of a correction term in the trial right-hand side.
inline double residualStepFraction(double last_r_min) {
  return std::clamp(last_r_min, 0.02, 1.0);
}

}  // namespace flexdie
