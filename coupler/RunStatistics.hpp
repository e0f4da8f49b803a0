// The run's statistics, for run.json and the history's timing and traffic columns: wall time,
// seconds per phase of the coupler (interface solves, equilibrium iterations, waiting) and of
// each participant (the time.* keys of its committed summaries, docs/protocol.md "Summary keys"),
// how often each kind of limit controlled r_min, and the bytes moved over the links. A restarted
// run carries on the checkpoint's counts of controlling limits (saveState/restoreState), so its
// run.json counts the whole run as the uninterrupted one does; the seconds and bytes are those of
// its own processes, from their start.
#pragma once

#include <chrono>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "base/ParticipantLink.hpp"
#include "base/RunRecord.hpp"
#include "base/StateArchive.hpp"

namespace flexdie {

class RunStatistics {
 public:
  explicit RunStatistics(std::size_t participants);

  double elapsed() const;  // wall time since the start [s]
  // The time.* keys of participant i's committed summary into its phases (time.transport_s is
  // cumulative, the others add up); returns its own work in this increment [s].
  double takePhases(std::size_t i, const std::map<std::string, double>& summary);
  static bool isPhase(const std::string& summary_key) { return summary_key.rfind("time.", 0) == 0; }
  void addInterfaceSolve(double seconds) { interface_solve_s_ += seconds; }
  void addEquilibrium(double seconds) { equilibrium_s_ += seconds; }
  void countControlling(const std::string& kind) { ++controlling_counts_[kind]; }

  // The links' traffic summed, and the part of it since the last call (one increment's).
  static LinkTraffic totals(const std::vector<std::unique_ptr<ParticipantLink>>& links);
  struct IncrementTraffic {
    double bytes = 0;            // sent + received
    double seconds_waiting = 0;  // the coupler's, for answers
  };
  IncrementTraffic incrementTraffic(const LinkTraffic& totals);

  // run.json's counts and processes: the coupler first, then each participant in links' order.
  void fill(RunRecord& record, const std::vector<std::unique_ptr<ParticipantLink>>& links) const;

  // The counts of controlling limits so far (deterministic: a restored coupler writes them again
  // byte for byte).
  void saveState(StateWriter& out) const;
  void restoreState(StateReader& in);

 private:
  std::chrono::steady_clock::time_point start_;
  std::vector<std::map<std::string, double>> phases_;  // per participant, seconds per phase
  std::map<std::string, long> controlling_counts_;
  double interface_solve_s_ = 0;
  double equilibrium_s_ = 0;   // Coupler::iterateEquilibrium, wall time
  double bytes_moved_ = 0;     // bytes sent + received over all links up to the last increment
  double seconds_waited_ = 0;  // time spent waiting for answers up to the last increment [s]
};

}  // namespace flexdie
