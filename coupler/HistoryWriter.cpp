#include "coupler/HistoryWriter.hpp"

#include <fstream>

#include "base/Error.hpp"

namespace flexdie {
namespace {
const char* const kQuantities[] = {"stroke", "pressure", "h", "piston_force", "pole_thickness"};
// After r_min, limit, residual_norm (the largest participant's out-of-balance force relative to
// its force scale) and the participants' own (residual_norm.<role>): the physical checks of
// the coupled runs.
const char* const kChecks[] = {"contact_force_z",   "contact.max_penetration", "contact.active",
                               "contact.chatter",   "sheet_volume_change",     "die_volume_change",
                               "die_mean_pressure", "die_min_jacobian",        "seconds.increment"};
// After each participant's seconds.<role>: the coupling itself: contact states and re-solves, the
// interface system's size and 1-norm condition (output.coupling_study), the bytes the coupler
// moved and its time solving and waiting; the equilibrium iteration (the largest residual norm
// of the committed trial step before it, corrections kept, whether all were undone and whether
// because a participant could not apply one, its time); 1 while the die factorises by LDL^T (or
// LU), its tangent found indefinite (DieModel::factorize).
const char* const kCoupling[] = {
    "contact.slipping",        "contact.resolves",        "interface.unknowns",
    "interface.condition",     "bytes.increment",         "seconds.interface_solve",
    "seconds.coupler_waiting", "residual_norm.committed", "equilibrium.corrections",
    "equilibrium.reverted",    "equilibrium.diverged",    "seconds.equilibrium",
    "die_indefinite_tangent"};
}  // namespace

namespace {
// The header and the first `rows` rows of the file at `path`; UserError when it has fewer.
std::string keptRows(const std::string& path, long rows) {
  std::ifstream in(path);
  std::string kept, line;
  for (long k = 0; k <= rows; ++k) {
    if (!std::getline(in, line))
      throw UserError("cannot restart: " + path + " has fewer than the checkpoint's " +
                      std::to_string(rows) + " rows");
    kept += line + '\n';
  }
  return kept;
}
}  // namespace

HistoryWriter::HistoryWriter(const std::string& path, const std::vector<std::string>& roles,
                             long resume_rows, const std::string& resume_from)
    : path_(path) {
  const std::string kept = resume_rows >= 0
                               ? keptRows(resume_from.empty() ? path : resume_from, resume_rows)
                               : std::string();
  file_.open(path, std::ios::trunc);
  if (!file_) throw UserError("cannot write '" + path + "': check the output folder's permissions");
  for (const auto& role : roles) columns_.push_back("residual_norm." + role);
  columns_.insert(columns_.end(), std::begin(kChecks), std::end(kChecks));
  for (const auto& role : roles) columns_.push_back("seconds." + role);
  columns_.insert(columns_.end(), std::begin(kCoupling), std::end(kCoupling));
  // The interface part of the residual-force correction: |G^T f_c - F| / |G^T f_c| of each
  // participant at the increment's start (coupler/InterfaceForceCorrection.hpp).
  for (const auto& role : roles) columns_.push_back("interface_mismatch." + role);
  if (resume_rows >= 0) {
    file_ << kept;
    file_.flush();
    return;
  }
  file_ << "increment,stroke,pressure,h,piston_force,pole_thickness,r_min,limit,residual_norm";
  for (const auto& c : columns_) file_ << ',' << c;
  file_ << '\n';
  file_.flush();
}

void HistoryWriter::write(long increment, const std::map<std::string, double>& summary,
                          double r_min, const std::string& limit) {
  file_.precision(12);
  file_ << increment;
  for (const char* q : kQuantities) {
    file_ << ',';
    if (const auto it = summary.find(q); it != summary.end()) file_ << it->second;
  }
  std::string quoted = limit;
  for (auto& c : quoted)
    if (c == ',' || c == '"') c = ';';
  file_ << ',' << r_min << ',' << quoted << ',';
  if (const auto it = summary.find("residual_norm"); it != summary.end()) file_ << it->second;
  for (const auto& q : columns_) {
    file_ << ',';
    if (const auto it = summary.find(q); it != summary.end()) file_ << it->second;
  }
  file_ << '\n';
  file_.flush();
  if (!file_) throw UserError("writing '" + path_ + "' failed (disk full?)");
}

}  // namespace flexdie
