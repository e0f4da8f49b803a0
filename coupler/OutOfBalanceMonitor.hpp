// The check of the participants' own residual-force correction (docs/protocol.md, "The
// residual-force correction"): the coupler corrects the interface part itself, but the body
// part is each participant's. A participant that reports no residual_norm, or whose
// residual_norm exceeds kBound, is named once (stderr and run.json), so that one that does not
// correct its own out-of-balance force cannot drift silently. A warning, not a stop: the run's
// stops belong to the step control and the numerical breakdown checks.
#pragma once

#include "base/StateArchive.hpp"

#include <map>
#include <set>
#include <string>
#include <vector>

namespace flexdie {

class OutOfBalanceMonitor {
 public:
  // |R| / max(|f_ext|, |f_int|) above this is beyond what a corrected static-explicit step
  // leaves in a body carrying its load (scene A: at most 1.3 %; scene B's sheet exceeds it in
  // about 140 of its 3571 increments, the hydraulic bulge in its first 89, where the forces are
  // still small).
  static constexpr double kBound = 0.05;

  // After a committed increment: `role`'s summary (without the time.* keys). Returns the
  // warnings this call issued (each at most once per role and kind).
  std::vector<std::string> observe(long increment, const std::string& role,
                                   const std::map<std::string, double>& summary);
  const std::vector<std::string>& warnings() const { return warnings_; }

  // The monitor's state (which roles were named, the warnings so far) for a checkpoint: a
  // restarted run names no role twice and its run.json lists the warnings before the restart.
  void saveState(StateWriter& out) const;
  void restoreState(StateReader& in);

 private:
  std::set<std::string> missing_, exceeded_;  // roles warned about
  std::vector<std::string> warnings_;
};

}  // namespace flexdie
