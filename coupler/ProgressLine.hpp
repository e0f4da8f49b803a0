// The live progress line on stderr: increment, stroke, h, r_min, the controlling limit and the
// elapsed time. On a terminal one line rewritten in place; in a log (not a terminal) a line
// every 2 s and the last one.
#pragma once

#include <map>
#include <string>

namespace flexdie {

struct StepDecision;

class ProgressLine {
 public:
  // `enabled` false: show() prints nothing.
  ProgressLine(bool enabled, std::string scene);

  void show(long increment, const std::map<std::string, double>& summary,
            const StepDecision& decision, double elapsed_s, bool final);
  // "flexdie-coupler: warning: ..." on a line of its own (after a live line, on the next).
  void warn(const std::string& warning) const;

 private:
  bool enabled_;
  bool terminal_;
  std::string scene_;
  double last_shown_s_ = -1e9;  // when the last line was printed (not a terminal)
};

}  // namespace flexdie
