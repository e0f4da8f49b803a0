// flexdie-coupler: parses options and wires the objects; the work is in Coupler.
//   flexdie-coupler --scene FILE [--launch] [--endpoint ENDPOINT] [--output DIR] [--run-id ID]
//                   [--progress] [--handshake-timeout SECONDS] [--restart [DIR]]
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <thread>

#include "base/Error.hpp"
#include "base/ProcessMemory.hpp"
#include "base/StateFile.hpp"
#include "coupler/CheckpointStore.hpp"
#include "coupler/Coupler.hpp"
#include "coupler/ProcessLauncher.hpp"
#include "protocol/ParticipantAdmission.hpp"
#include "protocol/ParticipantProcess.hpp"
#include "protocol/PrintableText.hpp"
#include "protocol/RunRecordWriter.hpp"
#include "protocol/RunToken.hpp"
#include "protocol/SceneBranch.hpp"
#include "protocol/SceneLoader.hpp"
#include "protocol/ZmqChannel.hpp"

// An installed coupler's data folder (Python modules, tools) relative to its own folder.
#ifndef FLEXDIE_DATADIR_FROM_BIN
#define FLEXDIE_DATADIR_FROM_BIN "../share/flexdie"
#endif

using namespace flexdie;
namespace fs = std::filesystem;

namespace {

const char* const kSynopsis =
    "usage: flexdie-coupler --scene FILE [--launch] [--endpoint ENDPOINT] [--output DIR]\n"
    "                       [--run-id ID] [--progress] [--handshake-timeout SECONDS]\n"
    "                       [--restart [DIR]]";
const char* const kOptions =
    "  --scene FILE                 the scene (text format of flexdie.scene.Scene,\n"
    "                               proto/scene.proto)\n"
    "  --launch                     start the scene's participants on this machine (each with\n"
    "                               --connect, --scene, --role, --run-id) and reap them\n"
    "  --endpoint ENDPOINT          where to listen (default: ipc://DIR/coupler.ipc);\n"
    "                               tcp://:5555 listens on 127.0.0.1, tcp://0.0.0.0:5555 on\n"
    "                               every interface (participants on other hosts)\n"
    "  --output DIR                 the output folder (default: the scene's output.folder,\n"
    "                               out/NAME)\n"
    "  --run-id ID                  the run token the participants must send (default: 128\n"
    "                               random bits, printed on stderr; --launch passes it)\n"
    "  --progress                   a live progress line on stderr\n"
    "  --handshake-timeout SECONDS  longest wait for all participants to connect (default: the\n"
    "                               scene's numerics.handshake_timeout_s, 30)\n"
    "  --restart [DIR]              go on from the last good checkpoint of the run whose output\n"
    "                               folder is DIR, or from the checkpoint DIR/checkpoint/<k>;\n"
    "                               the output goes to DIR; without DIR: the run's own folder\n"
    "                               (--output or the scene's). With --output NEW (an empty or\n"
    "                               new folder): a branch into NEW, whose scene may change the\n"
    "                               checkpoint's numerical settings (numerics, step limits,\n"
    "                               end, reports, output); DIR's files are only read\n"
    "  -h, --help                   print this text and exit\n"
    "In a participant's command, {bin} is this program's folder, {scene} the scene file's\n"
    "folder and {python} /usr/bin/python3; no command: {bin}/flexdie-ROLE.";
const std::string kHint =
    std::string("\n") + kSynopsis + "\n(flexdie-coupler --help explains each option)";

// The options as key -> value; empty when --help or -h asked for the usage.
std::optional<std::map<std::string, std::string>> parseOptions(int argc, char** argv) {
  std::map<std::string, std::string> options;
  for (int i = 1; i < argc; ++i) {
    const std::string key = argv[i];
    if (key == "--help" || key == "-h") return std::nullopt;
    if (key == "--launch" || key == "--progress") {
      options[key.substr(2)] = "true";
    } else if (key == "--restart" &&
               (i + 1 >= argc || std::string(argv[i + 1]).rfind("--", 0) == 0)) {
      options["restart"] = "";  // the run's own output folder (--output or the scene's)
    } else if (key == "--scene" || key == "--endpoint" || key == "--output" || key == "--run-id" ||
               key == "--handshake-timeout" || key == "--restart") {
      if (i + 1 >= argc) throw UserError(key + " needs a value" + kHint);
      options[key.substr(2)] = argv[++i];
    } else {
      throw UserError("unknown argument '" + key + "'" + kHint);
    }
  }
  if (!options.count("scene")) throw UserError("--scene is required" + kHint);
  return options;
}

// Where a run's output goes and, with --restart, whose checkpoint it goes on from: --restart DIR
// names a run's output folder or one of its checkpoints (DIR/checkpoint/<k>, holding a
// manifest); without DIR, the run's own folder. The output is --output, else that run's folder,
// else the scene's output.folder. A restart into another folder than the checkpoint's run is a
// branch.
struct RestartSource {
  std::string output;             // absolute
  std::string run;                // the checkpoint's run folder (absolute); with --restart only
  std::optional<long> increment;  // DIR named a checkpoint
  bool branch = false;
};

RestartSource restartSource(const std::map<std::string, std::string>& options,
                            const SceneParameters& scene) {
  auto absolute = [](const std::string& path) {
    return fs::weakly_canonical(fs::absolute(path)).string();
  };
  RestartSource source;
  const bool restart = options.count("restart") > 0;
  const std::string dir = restart ? options.at("restart") : "";
  if (!dir.empty()) {
    source.run = absolute(dir);
    if (fs::exists(fs::path(dir) / "manifest")) {
      const fs::path checkpoint = source.run;
      const std::string k = checkpoint.filename().string();
      if (checkpoint.parent_path().filename() != "checkpoint" || k.empty() ||
          !std::all_of(k.begin(), k.end(), ::isdigit))
        throw UserError("--restart " + dir + ": a checkpoint folder is RUN/checkpoint/<k>" + kHint);
      source.increment = std::stol(k);
      source.run = checkpoint.parent_path().parent_path().string();
    }
  }
  if (options.count("output"))
    source.output = absolute(options.at("output"));
  else
    source.output = dir.empty() ? absolute(scene.output.folder) : source.run;
  if (restart && dir.empty()) source.run = source.output;
  source.branch = restart && source.run != source.output;
  return source;
}

std::string substitute(std::string text, const std::string& bin, const std::string& scene_folder) {
  const std::pair<std::string, std::string> keys[] = {
      {"{bin}", bin}, {"{scene}", scene_folder}, {"{python}", "/usr/bin/python3"}};
  for (const auto& [key, value] : keys)
    for (auto at = text.find(key); at != std::string::npos; at = text.find(key))
      text.replace(at, key.size(), value);
  return text;
}

// The participant's argv (proto/participant.proto, Participant.command): {bin}/flexdie-<role>
// without a command; {bin}, {scene} and {python} replaced; a program path with a '/' that is not
// absolute taken relative to the scene file's folder (a bare name is looked up in PATH).
std::vector<std::string> commandOf(const ParticipantLaunch& p, const std::string& bin,
                                   const std::string& scene_file) {
  const fs::path scene_folder = fs::absolute(scene_file).parent_path().lexically_normal();
  std::vector<std::string> argv;
  if (p.command.empty()) argv.push_back(bin + "/flexdie-" + p.role);
  for (const auto& a : p.command) argv.push_back(substitute(a, bin, scene_folder.string()));
  const fs::path program = argv.front();
  if (program.is_relative() && argv.front().find('/') != std::string::npos)
    argv.front() = (scene_folder / program).lexically_normal().string();
  return argv;
}

std::string defaultEndpoint(const std::string& folder) {
  const std::string path = folder + "/coupler.ipc";
  if (path.size() < 100) return "ipc://" + path;
  return "ipc:///tmp/flexdie-" + std::to_string(getpid()) + ".ipc";
}

// Where the Python modules (PYTHONPATH of launched participants) and tools are, found from the
// coupler's own folder: an installed coupler (PREFIX/bin) has both in PREFIX/share/flexdie; one
// in a build tree (BUILD/bin) has the tools in BUILD/share/flexdie, laid out the same way, and
// the modules in BUILD/python.
struct DataPaths {
  fs::path python;
  fs::path report;  // tools/flexdie_report.py
};

DataPaths dataPaths(const fs::path& bin) {
  const fs::path data = bin / FLEXDIE_DATADIR_FROM_BIN;
  DataPaths paths{bin.parent_path() / "python", data / "tools" / "flexdie_report.py"};
  if (fs::exists(data / "python" / "coupling_pb2.py")) paths.python = data / "python";
  return paths;
}

// PNG plots and report.md (tools/flexdie_report.py, matplotlib) of what the folder holds, also
// after a run that stopped early (report.md then says why); a failure here loses no data.
void writeReport(const std::string& folder, const fs::path& report) {
  const std::string command =
      "/usr/bin/python3 '" + report.lexically_normal().string() + "' '" + folder + "'";
  if (std::system(command.c_str()) != 0)
    std::cerr << "flexdie-coupler: warning: the report (" << command << ") failed; the run's "
              << "data in " << folder << " is complete" << std::endl;
}

// What a user needs to start the participants by hand: the endpoint and the run token.
void announce(const SceneParameters& scene, const std::string& scene_file,
              const std::string& endpoint, const std::string& run_id) {
  std::string roles;
  for (const auto& p : scene.participants) roles += (roles.empty() ? "" : ", ") + p.role;
  std::cerr << "flexdie-coupler: waiting for the participants (" << roles << ") at " << endpoint
            << "; start each with --connect " << endpoint << " --scene " << scene_file
            << " --role ROLE --run-id " << run_id << std::endl;
}

}  // namespace

int main(int argc, char** argv) {
  // Declared outside the try block: a failure must still be able to send Abort through the hub
  // to the surviving participants before the socket closes.
  std::unique_ptr<ZmqRouterHub> hub;
  std::unique_ptr<ParticipantAdmission> admission;
  std::unique_ptr<Coupler> coupler;
  ProcessLauncher launcher;
  std::string report_folder;  // set when the scene asks for plots
  DataPaths data;
  std::string run_folder;                     // the output folder, once known (run.json)
  std::signal(SIGINT, Coupler::requestStop);  // Ctrl-C or kill: stop cleanly, keep the output
  std::signal(SIGTERM, Coupler::requestStop);
  retainFreedMemory();
  try {
    const auto parsed = parseOptions(argc, argv);
    if (!parsed) {
      std::cout << kSynopsis << '\n' << kOptions << std::endl;
      return 0;
    }
    const auto& options = *parsed;
    const SceneParameters scene = loadScene(options.at("scene"));
    const RestartSource source = restartSource(options, scene);
    const std::string folder = source.output;
    if (source.branch && fs::exists(folder) && !fs::is_empty(folder))
      throw UserError("a branch (--restart " + source.run + " --output " + folder +
                      ") writes into a new folder, and " + folder +
                      " is not empty: give an empty or new folder (a run goes on in its own "
                      "folder with --restart " +
                      folder + ")" + kHint);
    fs::create_directories(folder);
    run_folder = folder;
    if (scene.output.plots) report_folder = folder;
    const std::string bin = fs::canonical("/proc/self/exe").parent_path();
    data = dataPaths(bin);
    const double handshake_timeout =
        options.count("handshake-timeout")
            ? secondsOption("handshake-timeout", options.at("handshake-timeout"))
            : scene.numerics.handshake_timeout_s;

    const std::string endpoint =
        options.count("endpoint") ? options.at("endpoint") : defaultEndpoint(folder);
    // Before the endpoint is bound: participants of an earlier run into this folder that still
    // run would connect to it and keep the routing ids of their roles.
    if (options.count("launch"))
      for (const std::string& stopped :
           ProcessLauncher::stopLeftovers(folder + "/participants.pid", endpoint, 5.0))
        std::cerr << "flexdie-coupler: stopped participant " << stopped
                  << ", left running by an earlier run into " << folder << std::endl;
    hub = std::make_unique<ZmqRouterHub>(endpoint);
    CouplerOptions coupler_options;
    coupler_options.run_id = options.count("run-id") ? options.at("run-id") : drawRunToken();
    coupler_options.output_folder = folder;
    coupler_options.endpoint = hub->endpoint();
    coupler_options.progress = options.count("progress") > 0;
    coupler_options.command_line = options;
    coupler_options.scene_text = readStateFile(options.at("scene"));
    std::map<std::string, std::string> restore_files;
    if (options.count("restart")) {
      std::vector<std::string> skipped;
      const CheckpointStore store(source.run, coupler_options.scene_text);
      const CheckpointScene which = source.branch ? CheckpointScene::Any : CheckpointScene::Same;
      const CheckpointManifest manifest =
          source.increment ? store.at(*source.increment, which) : store.latest(skipped, which);
      for (const auto& why : skipped)
        std::cerr << "flexdie-coupler: checkpoint skipped: " << why << std::endl;
      std::string branch;
      if (source.branch) {
        coupler_options.restart_changes = sceneBranchChanges(
            readStateFile(manifest.sceneFile()), manifest.sceneFile(), options.at("scene"));
        branch = " (a branch into " + folder + "; changed:";
        for (const auto& [field, change] : coupler_options.restart_changes)
          branch += " " + field + " " + change + ";";
        branch += coupler_options.restart_changes.empty() ? " nothing)" : ")";
      }
      std::cerr << "flexdie-coupler: restarting from the checkpoint of increment "
                << manifest.increment << " in " << manifest.folder << branch << std::endl;
      if (!source.branch) store.discardAfter(manifest.increment);
      coupler_options.restart_run_folder = source.run;
      for (const auto& p : scene.participants) {
        if (!manifest.files.count(p.role))
          throw UserError("cannot restart: the checkpoint " + manifest.folder +
                          " has no state of participant '" + p.role + "'");
        restore_files[p.role] = manifest.fileOf(p.role);
      }
      coupler_options.restart = manifest;
    }
    coupler = std::make_unique<Coupler>(scene, coupler_options);
    admission = std::make_unique<ParticipantAdmission>(scene, coupler_options.run_id, folder);
    admission->setRestoreFiles(restore_files);

    if (options.count("launch")) {
      setenv("PYTHONPATH", data.python.lexically_normal().c_str(), 1);
      std::ofstream pids(folder + "/participants.pid");
      for (const auto& p : scene.participants) {
        auto argv_p = commandOf(p, bin, options.at("scene"));
        for (const char* a :
             {"--connect", hub->endpoint().c_str(), "--scene", options.at("scene").c_str(),
              "--role", p.role.c_str(), "--run-id", coupler_options.run_id.c_str()})
          argv_p.push_back(a);
        launcher.launch(p.role, argv_p);
        pids << p.role << ' ' << launcher.pids().at(p.role) << std::endl;
      }
      hub->setLivenessProbe(
          [&launcher](const std::string& role) { return launcher.failureOf(role); });
    } else {
      announce(scene, options.at("scene"), hub->endpoint(), coupler_options.run_id);
    }

    // Admit every participant as it connects (checking launched children meanwhile).
    const auto start = std::chrono::steady_clock::now();
    while (!admission->complete()) {
      for (const auto& p : scene.participants)
        if (const std::string why = launcher.failureOf(p.role); !why.empty())
          throw UserError("participant '" + p.role + "' stopped before connecting: " + why);
      if (auto channel = hub->accept(0.2)) {
        const std::string peer = channel->peer();
        if (const std::string dropped = admission->admit(std::move(channel)); !dropped.empty()) {
          std::cerr << "flexdie-coupler: dropped a message from '" << printableText(peer, 64)
                    << "' in the handshake: " << printableText(dropped, 300)
                    << " (the run goes on waiting for its participants)" << std::endl;
          hub->forget(peer);
        }
      }
      const double waited =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      if (!admission->complete() && waited > handshake_timeout) {
        std::string roles;
        for (const auto& role : admission->missingRoles()) roles += " " + role;
        throw UserError("timed out after " + std::to_string(handshake_timeout) +
                        " s waiting for the participants (" + roles + " ) to connect to " +
                        hub->endpoint() + "; start them with --connect " + hub->endpoint() +
                        " --run-id " + coupler_options.run_id);
      }
    }
    hub->closeAdmission();
    coupler->setParticipants(admission->participants());
    const long increments = coupler->run();
    writeRunRecord(coupler->record(true, "end condition reached"), folder + "/run.json");
    for (const auto& failure : launcher.waitAll(10.0))
      throw UserError("after the run, participant " + failure);
    if (!report_folder.empty()) writeReport(report_folder, data.report);
    if (!options.count("progress"))
      std::cerr << "flexdie-coupler: " << scene.name << " finished after " << increments
                << " increments; output in " << folder << std::endl;
    return 0;
  } catch (const std::exception& e) {
    std::string message = e.what();
    if (coupler && coupler->increment() > 0)
      message = "at increment " + std::to_string(coupler->increment()) + ": " + message;
    std::cerr << "\nflexdie-coupler: error " << message << std::endl;
    if (admission) admission->abortAll(e.what());  // admitted while others were still missing
    if (coupler) {
      // A numerical stop leaves the participants alive with their last committed state: they
      // write it (tag "stop") before they exit. The receiver names the increment itself.
      coupler->abortAll(e.what(), dynamic_cast<const NumericalBreakdown*>(&e) ? "stop" : "");
      writeRunRecord(coupler->record(false, printableText(message, 4000)),
                     run_folder + "/run.json");
    }
    launcher.waitAll(3.0);
    launcher.terminateAll(2.0);
    if (!report_folder.empty() && coupler && coupler->increment() > 1)
      writeReport(report_folder, data.report);
    return 1;
  }
}
