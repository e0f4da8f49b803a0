#include "protocol/MessageSizeLimit.hpp"

#include <cstdint>

namespace flexdie {

std::size_t messageSizeLimit(const PeerShape& shape) {
  if (!shape.known) return kHandshakeMessageLimit;
  const double n = shape.interface_dofs, m = shape.points;  // exact below 2^53
  const double bytes = 1048576.0 + 64.0 * (n * n + 2.0 * m * n + n + 2.0 * m);
  return bytes < 1.8e19 ? static_cast<std::size_t>(bytes) : SIZE_MAX;
}

}  // namespace flexdie
