#include "coupler/OutOfBalanceMonitor.hpp"

#include <cstdio>

namespace flexdie {

std::vector<std::string> OutOfBalanceMonitor::observe(
    long increment, const std::string& role, const std::map<std::string, double>& summary) {
  std::vector<std::string> issued;
  const auto it = summary.find("residual_norm");
  if (it == summary.end()) {
    if (missing_.insert(role).second)
      issued.push_back(
          "participant '" + role + "' reports no residual_norm (increment " +
          std::to_string(increment) +
          "): its equilibrium cannot be checked (docs/protocol.md, \"residual_norm\")");
  } else if (!(it->second <= kBound) && exceeded_.insert(role).second) {
    char value[32];
    std::snprintf(value, sizeof value, "%.3g", it->second);
    issued.push_back("participant '" + role + "' reports residual_norm = " + value +
                     " at increment " + std::to_string(increment) + " (above " +
                     std::to_string(int(kBound * 100)) +
                     " %, reported once): its out-of-balance force is that fraction of its force "
                     "scale there. A participant that does not remove its own out-of-balance "
                     "force (docs/protocol.md, \"The residual-force correction\") shows this; "
                     "so do the first steps of a body whose forces are still small, and a state "
                     "near a breakdown");
  }
  for (const auto& w : issued) warnings_.push_back(w);
  return issued;
}

void OutOfBalanceMonitor::saveState(StateWriter& out) const {
  for (const std::set<std::string>* roles : {&missing_, &exceeded_}) {
    out.putInt(static_cast<std::int64_t>(roles->size()));
    for (const std::string& role : *roles) out.put(role);
  }
  out.putInt(static_cast<std::int64_t>(warnings_.size()));
  for (const std::string& warning : warnings_) out.put(warning);
}

void OutOfBalanceMonitor::restoreState(StateReader& in) {
  for (std::set<std::string>* roles : {&missing_, &exceeded_}) {
    roles->clear();
    for (std::int64_t n = in.getInt(), i = 0; i < n; ++i) roles->insert(in.getString());
  }
  warnings_.clear();
  for (std::int64_t n = in.getInt(), i = 0; i < n; ++i) warnings_.push_back(in.getString());
}

}  // namespace flexdie
