// What a run did and what it cost, as the coupler accounts for it: the contents of run.json,
// which protocol/RunRecordWriter writes (schema proto/run_record.proto).
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace flexdie {

struct ProcessRecord {
  std::string role;  // "coupler", "sheet", "die", ...
  std::string software;
  double wall_time_s = 0;  // coupler: whole run; participant: sum of its phases
  // Seconds per phase, summed over the run (proto/run_record.proto names them).
  std::map<std::string, double> phases_s;
  std::uint64_t bytes_sent = 0;
  std::uint64_t bytes_received = 0;
};

// A run that went on from a checkpoint: its folder, its increment k and, for a branch, the
// settings that differ from the checkpoint's scene (path -> "old -> new").
struct RestartRecord {
  std::string from;
  long increment = 0;
  std::map<std::string, std::string> changed;
};

struct RunRecord {
  std::string scene;
  std::string scene_file;  // its text is echoed into the record
  std::string run_id;
  std::map<std::string, std::string> options;  // the coupler's command line
  std::string endpoint;
  long increments = 0;
  std::string end_reason;
  bool completed = false;
  std::map<std::string, long> controlling_limits;  // kind -> increments it controlled
  std::vector<ProcessRecord> processes;            // the coupler first
  std::map<std::string, double> final_summary;
  std::vector<std::string> warnings;  // e.g. a participant whose residual_norm ran away
  std::optional<RestartRecord> restart;
};

}  // namespace flexdie
