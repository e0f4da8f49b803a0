#include "sheet_fem/SwiftHardening.hpp"

#include <cmath>
#include <string>

#include "base/Error.hpp"

namespace flexdie {

SwiftHardening::SwiftHardening(const SwiftHardeningParameters& parameters) : p_(parameters) {
  if (!(p_.K > 0) || !(p_.eps0 > 0) || !(p_.n >= 0 && p_.n < 1)) {
    throw UserError(
        "Swift hardening needs K > 0, eps0 > 0 and 0 <= n < 1 (got K = " + std::to_string(p_.K) +
        ", eps0 = " + std::to_string(p_.eps0) + ", n = " + std::to_string(p_.n) + ")");
  }
}

double SwiftHardening::yieldStress(double epsp) const {
  return p_.K * std::pow(p_.eps0 + epsp, p_.n);
}

double SwiftHardening::slope(double epsp) const {
  return p_.n * p_.K * std::pow(p_.eps0 + epsp, p_.n - 1.0);
}

double SwiftHardening::plasticStrainAt(double sigma) const {
  FLEXDIE_ASSERT(p_.n > 0, "the inverse Swift law needs n > 0");
  return std::pow(sigma / p_.K, 1.0 / p_.n) - p_.eps0;
}

}  // namespace flexdie
