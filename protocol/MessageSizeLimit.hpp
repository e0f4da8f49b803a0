// The largest message a peer may send (docs/protocol.md, "Message size"), checked on receipt
// before the bytes are parsed. Before the handshake the peer's interface is unknown and a fixed
// limit holds; after it the limit follows from the n interface DOFs and m points of its Hello.
#pragma once

#include <cstddef>

#include "protocol/MessageCheck.hpp"

namespace flexdie {

// Before the handshake: room for a Hello whose interface has about 60 000 points.
inline constexpr std::size_t kHandshakeMessageLimit = std::size_t(8) << 20;

// After the handshake: 1 MiB + 64 (n^2 + 2 m n + n + 2 m) bytes. The largest message a
// participant sends, a Correction that carries the next increment's Condensed, holds at most two
// n x n matrices S, two (2 m) x n matrices G and a few vectors of n or 2 m doubles; an entry
// costs at most 18 bytes on the wire (a triplet: two varint indices and a double), so 64 bytes
// per entry bound both copies with room for the surfaces' point lists; 1 MiB is for the text
// (names, summary keys, diagnostics). kHandshakeMessageLimit when the shape is not known.
std::size_t messageSizeLimit(const PeerShape& shape);

}  // namespace flexdie
