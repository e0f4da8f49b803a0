#include "protocol/RunToken.hpp"

#include <cstdio>
#include <random>

namespace flexdie {

std::string drawRunToken() {
  std::random_device entropy;
  std::string token;
  for (int word = 0; word < 4; ++word) {  // 4 x 32 bits
    char hex[9];
    std::snprintf(hex, sizeof hex, "%08x", static_cast<unsigned>(entropy()));
    token += hex;
  }
  return token;
}

}  // namespace flexdie
