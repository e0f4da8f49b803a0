// The run token (docs/protocol.md, "Run token"): the secret a participant presents in its Hello
// (Hello.run_id) to show that it was started for this run. Drawn at random by the coupler
// unless the user names one (--run-id), so that a participant of another run, a stale one of an
// earlier run, or a stranger probing the port is refused in the handshake.
#pragma once

#include <string>

namespace flexdie {

// 128 bits from std::random_device as 32 lower-case hexadecimal digits.
std::string drawRunToken();

}  // namespace flexdie
