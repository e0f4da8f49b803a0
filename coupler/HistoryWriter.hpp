// history.csv: one row per committed increment, flushed at once so a crash keeps every row.
// Columns: increment,stroke,pressure,h,piston_force,pole_thickness,r_min,limit, then
// residual_norm, each participant's residual_norm.<role> (in the scene's order), the physical
// checks and the coupling's costs, with seconds.<role> and interface_mismatch.<role> per role; a
// quantity no participant reports is left empty.
#pragma once

#include <fstream>
#include <map>
#include <string>
#include <vector>

namespace flexdie {

class HistoryWriter {
 public:
  // `resume_rows` >= 0 (a restart): the file starts with the header and first resume_rows rows
  // (those of the checkpoint's increments) of `resume_from` (default: `path` itself; a branch:
  // the checkpoint's run's history.csv, only read) and the run appends to it; < 0: a new file.
  HistoryWriter(const std::string& path, const std::vector<std::string>& roles,
                long resume_rows = -1, const std::string& resume_from = "");
  void write(long increment, const std::map<std::string, double>& summary, double r_min,
             const std::string& limit);

 private:
  std::vector<std::string> columns_;  // after residual_norm
  std::ofstream file_;
  std::string path_;
};

}  // namespace flexdie
