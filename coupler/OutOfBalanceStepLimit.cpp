#include "coupler/OutOfBalanceStepLimit.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace flexdie {

std::optional<LimitCandidate> OutOfBalanceStepLimit::limit(double r_others) const {
  if (!(tolerance_ > 0) || !(r_last_ > 0)) return std::nullopt;
  const double factor = residual_ > 0 && std::isfinite(residual_)
                            ? std::clamp(std::sqrt(tolerance_ / residual_), shrink_, growth_)
                            : (std::isfinite(residual_) ? growth_ : shrink_);
  char where[96];
  std::snprintf(where, sizeof where, "out-of-balance force %.3g after r = %.3g", residual_,
                r_last_);
  return LimitCandidate{std::max(factor * r_last_, floor_ * r_others), "r6", "coupler", where};
}

}  // namespace flexdie
