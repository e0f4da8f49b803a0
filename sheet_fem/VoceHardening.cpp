#include "sheet_fem/VoceHardening.hpp"

#include <cmath>
#include <string>

#include "base/Error.hpp"

namespace flexdie {

VoceHardening::VoceHardening(const VoceHardeningParameters& parameters) : p_(parameters) {
  if (!(p_.sigma0 > 0) || !(p_.Q >= 0) || !(p_.b > 0)) {
    throw UserError("Voce hardening needs sigma0 > 0, Q >= 0 and b > 0 (got sigma0 = " +
                    std::to_string(p_.sigma0) + ", Q = " + std::to_string(p_.Q) +
                    ", b = " + std::to_string(p_.b) + ")");
  }
}

double VoceHardening::yieldStress(double epsp) const {
  return p_.sigma0 + p_.Q * (1.0 - std::exp(-p_.b * epsp));
}

double VoceHardening::slope(double epsp) const {
  return p_.Q * p_.b * std::exp(-p_.b * epsp);
}

}  // namespace flexdie
