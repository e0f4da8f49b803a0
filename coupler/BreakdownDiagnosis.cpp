#include "coupler/BreakdownDiagnosis.hpp"

namespace flexdie {

std::string committedState(const std::map<std::string, double>& summary) {
  std::string state;
  for (const char* key : {"h", "stroke", "residual_norm", "contact.max_penetration"})
    if (const auto it = summary.find(key); it != summary.end())
      state += std::string(state.empty() ? "" : ", ") + key + " = " + std::to_string(it->second);
  return state;
}

std::string likelyCause(const std::map<std::string, double>& summary) {
  const std::string prefix = kDiagnosisPrefix;
  std::string causes;
  for (auto it = summary.lower_bound(prefix); it != summary.end(); ++it) {
    if (it->first.rfind(prefix, 0) != 0) break;
    causes += std::string(causes.empty() ? "" : "; ") + it->first.substr(prefix.size()) + ": " +
              std::to_string(it->second);
  }
  return causes.empty() ? "" : " (likely cause: " + causes + ")";
}

}  // namespace flexdie
