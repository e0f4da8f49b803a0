#include "protocol/RunRecordWriter.hpp"

#include <google/protobuf/util/json_util.h>

#include <fstream>

#include "protocol/SceneLoader.hpp"
#include "protocol/Version.hpp"
#include "run_record.pb.h"

namespace flexdie {
namespace {

void toRecord(const ProcessRecord& process, record::ProcessRecord& out) {
  out.set_role(process.role);
  out.set_software(process.software);
  out.set_wall_time_s(process.wall_time_s);
  for (const auto& [k, v] : process.phases_s) (*out.mutable_phases_s())[k] = v;
  out.set_bytes_sent(process.bytes_sent);
  out.set_bytes_received(process.bytes_received);
}

}  // namespace

void writeRunRecord(const RunRecord& run, const std::string& path) {
  record::RunRecord r;
  r.set_scene(run.scene);
  r.set_scene_file(run.scene_file);
  r.set_scene_text(sceneText(run.scene_file));
  r.set_run_id(run.run_id);
  r.set_software_version(kSoftwareVersion);
  r.set_protocol_version(kProtocolVersion);
  for (const auto& [k, v] : run.options) (*r.mutable_options())[k] = v;
  r.set_endpoint(run.endpoint);
  r.set_increments(run.increments);
  r.set_end_reason(run.end_reason);
  r.set_completed(run.completed);
  for (const auto& [k, v] : run.controlling_limits) (*r.mutable_controlling_limits())[k] = v;
  for (const auto& [k, v] : run.final_summary) (*r.mutable_final_summary())[k] = v;
  for (const auto& w : run.warnings) r.add_warnings(w);
  for (const auto& process : run.processes) toRecord(process, *r.add_processes());
  if (run.restart) {
    r.mutable_restart()->set_from(run.restart->from);
    r.mutable_restart()->set_increment(run.restart->increment);
    for (const auto& [k, v] : run.restart->changed)
      (*r.mutable_restart()->mutable_changed())[k] = v;
  }
  std::string json;
  google::protobuf::util::JsonPrintOptions print;
  print.add_whitespace = true;
  print.always_print_primitive_fields = true;
  print.preserve_proto_field_names = true;
  (void)google::protobuf::util::MessageToJsonString(r, &json, print);
  std::ofstream(path) << json;
}

}  // namespace flexdie
