#pragma once

#include "base/Version.hpp"

namespace flexdie {

// Wire protocol version (docs/protocol.md). Every Envelope carries it; a peer with another
// version is rejected in the handshake, before any data.
inline constexpr unsigned kProtocolVersion = 7;

}  // namespace flexdie
