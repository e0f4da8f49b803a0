#include "coupler/RunStatistics.hpp"

#include <cmath>
#include <cstdint>

#include "base/Version.hpp"

namespace flexdie {

RunStatistics::RunStatistics(std::size_t participants)
    : start_(std::chrono::steady_clock::now()), phases_(participants) {}

double RunStatistics::elapsed() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

double RunStatistics::takePhases(std::size_t i, const std::map<std::string, double>& summary) {
  double busy = 0;
  for (const auto& [name, value] : summary) {
    if (!isPhase(name)) continue;
    if (name == "time.transport_s") {
      phases_[i]["transport"] = value;  // cumulative
    } else {
      phases_[i][name.substr(5, name.size() - 7)] += value;  // time.<phase>_s
      busy += value;
    }
  }
  return busy;
}

LinkTraffic RunStatistics::totals(const std::vector<std::unique_ptr<ParticipantLink>>& links) {
  LinkTraffic t;
  for (const auto& link : links) {
    const LinkTraffic one = link->traffic();
    t.bytes_sent += one.bytes_sent;
    t.bytes_received += one.bytes_received;
    t.seconds_waiting += one.seconds_waiting;
  }
  return t;
}

RunStatistics::IncrementTraffic RunStatistics::incrementTraffic(const LinkTraffic& totals) {
  IncrementTraffic increment;
  increment.bytes = totals.bytes_sent + totals.bytes_received - bytes_moved_;
  increment.seconds_waiting = totals.seconds_waiting - seconds_waited_;
  bytes_moved_ = totals.bytes_sent + totals.bytes_received;
  seconds_waited_ = totals.seconds_waiting;
  return increment;
}

void RunStatistics::fill(RunRecord& r,
                         const std::vector<std::unique_ptr<ParticipantLink>>& links) const {
  r.controlling_limits = controlling_counts_;
  const LinkTraffic all = totals(links);
  ProcessRecord coupler;
  coupler.role = "coupler";
  coupler.software = std::string("flexdie-coupler ") + kSoftwareVersion;
  coupler.wall_time_s = elapsed();
  coupler.phases_s["interface_solve"] = interface_solve_s_;
  // The whole equilibrium iteration as the coupler saw it (its solves, and waiting for the
  // participants, whose own part is their phase "equilibrium"; it includes their condensation
  // of the next increment, which rides on the last correction).
  coupler.phases_s["equilibrium"] = equilibrium_s_;
  coupler.phases_s["transport"] = all.seconds_waiting;
  coupler.bytes_sent = static_cast<std::uint64_t>(all.bytes_sent);
  coupler.bytes_received = static_cast<std::uint64_t>(all.bytes_received);
  r.processes.push_back(std::move(coupler));
  for (std::size_t i = 0; i < links.size(); ++i) {
    ProcessRecord p;
    p.role = links[i]->role();
    p.software = links[i]->software();
    if (i < phases_.size()) p.phases_s = phases_[i];
    for (const auto& [phase, seconds] : p.phases_s) p.wall_time_s += seconds;
    const LinkTraffic traffic = links[i]->traffic();
    p.bytes_sent = static_cast<std::uint64_t>(traffic.bytes_received);
    p.bytes_received = static_cast<std::uint64_t>(traffic.bytes_sent);
    r.processes.push_back(std::move(p));
  }
}

void RunStatistics::saveState(StateWriter& out) const {
  std::map<std::string, double> counts;
  for (const auto& [kind, n] : controlling_counts_) counts[kind] = double(n);
  out.put(counts);
}

void RunStatistics::restoreState(StateReader& in) {
  controlling_counts_.clear();
  for (const auto& [kind, n] : in.getMap()) controlling_counts_[kind] = std::lround(n);
}

}  // namespace flexdie
