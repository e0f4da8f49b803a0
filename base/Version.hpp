#pragma once

namespace flexdie {

// The software version every process reports (Hello.software, run.json).
inline constexpr const char* kSoftwareVersion = "0.1.0";

}  // namespace flexdie
