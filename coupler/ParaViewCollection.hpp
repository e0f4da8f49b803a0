// <folder>/<scene>.pvd: the time series of the participants' VTK outputs (<role>_<tag>.vtp), one
// entry per body and output, so that ParaView shows both bodies step by step. Rewritten whole
// after each output, so it is valid whenever the run stops.
#pragma once

#include <string>
#include <vector>

namespace flexdie {

class ParaViewCollection {
 public:
  ParaViewCollection(std::string folder, std::string scene);
  // Adds every <role>_<tag>.vtp that exists, at `time`, and rewrites the .pvd.
  void add(double time, const std::vector<std::string>& roles, const std::string& tag);

  struct Entry {
    double time;
    int part;
    std::string file;
  };
  const std::vector<Entry>& entries() const { return entries_; }
  // A restart: the entries of the checkpointed run whose files the folder holds, and the .pvd
  // rewritten with them.
  void restore(const std::vector<Entry>& entries);

 private:
  void write() const;
  std::string folder_, scene_;
  std::vector<Entry> entries_;
};

}  // namespace flexdie
