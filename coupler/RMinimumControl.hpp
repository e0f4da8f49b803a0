// R-minimum step control (Yamada & Yoshimura; paper section 3.3): the committed step is
// r_min times the trial increment, r_min = min(1, r1..r5, r_out), where the r_i come from the
// participants and the contact, and r_out makes a reported quantity (e.g. the bulge height h)
// land exactly on its next reported value, or on the end condition.
#pragma once

#include <map>
#include <string>
#include <vector>

namespace flexdie {

struct LimitCandidate {
  double value = 1;
  std::string kind;  // "r1", ...
  std::string who;   // participant role or "coupler"
  std::string where;
};

// A value a quantity must land on: a reported height (with an output tag) or an end condition.
struct Target {
  std::string quantity;  // "h", "stroke"
  double value = 0;
  std::string tag;    // output tag, e.g. "h19.5"; empty for a pure end condition
  bool ends = false;  // reaching it ends the run
  bool reached = false;
};

struct StepDecision {
  double r_min = 1;
  std::string controlling;               // e.g. "r2 (sheet: element 3)"
  std::string controlling_kind;          // e.g. "r2"
  std::vector<std::string> output_tags;  // targets reached by this step
  bool ends = false;
};

class RMinimumControl {
 public:
  explicit RMinimumControl(std::vector<Target> targets) : targets_(std::move(targets)) {}

  // `current`: committed values of the quantities; `increments`: their trial increments (r = 1).
  StepDecision decide(const std::vector<LimitCandidate>& limits,
                      const std::map<std::string, double>& current,
                      const std::map<std::string, double>& increments);
  const std::vector<Target>& targets() const { return targets_; }
  // A restart: which targets the checkpoint's run had reached, in targets() order.
  void setReached(const std::vector<bool>& reached) {
    for (std::size_t t = 0; t < targets_.size() && t < reached.size(); ++t)
      targets_[t].reached = reached[t];
  }

 private:
  std::vector<Target> targets_;
};

// "h" + the shortest decimal of H: 19.5 -> "h19.5", 30 -> "h30".
std::string heightTag(double h);

}  // namespace flexdie
