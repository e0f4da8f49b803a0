#include "coupler/ParaViewCollection.hpp"

#include <filesystem>
#include <fstream>

#include "base/Error.hpp"

namespace flexdie {

ParaViewCollection::ParaViewCollection(std::string folder, std::string scene)
    : folder_(std::move(folder)), scene_(std::move(scene)) {}

void ParaViewCollection::add(double time, const std::vector<std::string>& roles,
                             const std::string& tag) {
  bool added = false;
  for (std::size_t part = 0; part < roles.size(); ++part) {
    const std::string file = roles[part] + "_" + tag + ".vtp";
    if (!std::filesystem::exists(folder_ + "/" + file)) continue;
    entries_.push_back({time, int(part), file});
    added = true;
  }
  if (added) write();
}

void ParaViewCollection::restore(const std::vector<Entry>& entries) {
  entries_.clear();
  for (const Entry& e : entries)
    if (std::filesystem::exists(folder_ + "/" + e.file)) entries_.push_back(e);
  if (!entries_.empty()) write();
}

void ParaViewCollection::write() const {
  const std::string path = folder_ + "/" + scene_ + ".pvd";
  std::ofstream out(path);
  if (!out) throw UserError("cannot write '" + path + "'");
  out.precision(12);
  out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n";
  for (const auto& e : entries_)
    out << "<DataSet timestep=\"" << e.time << "\" part=\"" << e.part << "\" file=\"" << e.file
        << "\"/>\n";
  out << "</Collection>\n</VTKFile>\n";
}

}  // namespace flexdie
