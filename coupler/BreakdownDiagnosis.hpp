// What a numerical breakdown's diagnostic says of the last committed state, from the merged
// committed summaries alone (docs/protocol.md, "Summary keys"): the coupler knows no
// participant's physics, so a cause specific to a body comes from that body's own summary.
#pragma once

#include <map>
#include <string>

namespace flexdie {

// The prefix of a participant's diagnosis key: "diagnosis.<words>" = the number that shows it,
// present only in a state where the participant sees that cause.
inline constexpr const char* kDiagnosisPrefix = "diagnosis.";

// "h = ..., stroke = ..., residual_norm = ..., contact.max_penetration = ..." (those present).
std::string committedState(const std::map<std::string, double>& summary);
// " (likely cause: <words>: <value>; ...)" for every diagnosis key present, else empty.
std::string likelyCause(const std::map<std::string, double>& summary);

}  // namespace flexdie
