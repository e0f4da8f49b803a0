#include "coupler/ProgressLine.hpp"

#include <unistd.h>

#include <cstdio>

#include "coupler/RMinimumControl.hpp"

namespace flexdie {

ProgressLine::ProgressLine(bool enabled, std::string scene)
    : enabled_(enabled), terminal_(isatty(2)), scene_(std::move(scene)) {}

void ProgressLine::show(long increment, const std::map<std::string, double>& summary,
                        const StepDecision& decision, double elapsed_s, bool final) {
  if (!enabled_) return;
  if (!terminal_ && !final && elapsed_s - last_shown_s_ < 2.0) return;
  last_shown_s_ = elapsed_s;
  auto value = [&](const char* key) {
    const auto it = summary.find(key);
    return it == summary.end() ? std::string("-") : std::to_string(it->second).substr(0, 8);
  };
  std::fprintf(stderr, "%s[%s] increment %ld  stroke %s  h %s  r_min %.4f  %-34.34s  %.1f s%s",
               terminal_ ? "\r" : "", scene_.c_str(), increment, value("stroke").c_str(),
               value("h").c_str(), decision.r_min, decision.controlling.c_str(), elapsed_s,
               final || !terminal_ ? "\n" : "");
  std::fflush(stderr);
}

void ProgressLine::warn(const std::string& warning) const {
  std::fprintf(stderr, "%sflexdie-coupler: warning: %s\n", enabled_ ? "\n" : "", warning.c_str());
}

}  // namespace flexdie
