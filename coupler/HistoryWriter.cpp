#include "coupler/HistoryWriter.hpp"

#include "base/Error.hpp"

namespace flexdie {
namespace {
const char* const kQuantities[] = {"stroke", "pressure", "h", "piston_force", "pole_thickness"};
// After r_min, limit, residual_norm (the largest participant's out-of-balance force relative to
// its external force): the physical checks of the coupled runs.
const char* const kChecks[] = {
    "residual_norm.sheet", "residual_norm.die", "contact_force_z", "contact.max_penetration",
    "contact.active", "contact.chatter", "sheet_volume_change", "die_volume_change",
    "die_mean_pressure", "die_min_jacobian", "seconds.increment", "seconds.sheet", "seconds.die",
    // The coupling itself: contact states and re-solves, the interface system's size and 1-norm
    // condition (output.coupling_study), the bytes the coupler moved and its time solving and
    // waiting.
    "contact.slipping", "contact.resolves", "interface.unknowns", "interface.condition",
    "bytes.increment", "seconds.interface_solve", "seconds.coupler_waiting",
    // The equilibrium iteration: the largest residual norm of the committed trial step before
    // it, corrections kept, whether all were undone and whether because a participant could not
    // apply one (diverged), its time.
    "residual_norm.committed", "equilibrium.corrections", "equilibrium.reverted",
    "equilibrium.diverged", "seconds.equilibrium",
    // 1 while the die factorises by LDL^T (or LU): its tangent, springs included, was found
    // indefinite (Cholesky is retried every 50 increments, DieModel::factorize).
    "die_indefinite_tangent",
    // The interface part of the residual-force correction: |G^T f_c - F| / |G^T f_c| of each
    // participant at the increment's start (coupler/InterfaceForceCorrection.hpp).
    "interface_mismatch.sheet", "interface_mismatch.die"};
}

HistoryWriter::HistoryWriter(const std::string& path) : file_(path), path_(path) {
  if (!file_) throw UserError("cannot write '" + path + "': check the output folder's permissions");
  file_ << "increment,stroke,pressure,h,piston_force,pole_thickness,r_min,limit,residual_norm";
  for (const char* q : kChecks) file_ << ',' << q;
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
  for (const char* q : kChecks) {
    file_ << ',';
    if (const auto it = summary.find(q); it != summary.end()) file_ << it->second;
  }
  file_ << '\n';
  file_.flush();
  if (!file_) throw UserError("writing '" + path_ + "' failed (disk full?)");
}

}  // namespace flexdie
