#include "protocol/ParticipantProcess.hpp"

#include <iostream>
#include <map>

#include "base/Error.hpp"
#include "base/ProcessMemory.hpp"
#include "protocol/ParticipantClient.hpp"
#include "protocol/SceneLoader.hpp"
#include "protocol/ZmqChannel.hpp"

namespace flexdie {
namespace {

std::map<std::string, std::string> parseOptions(int argc, char** argv, const std::string& program) {
  const std::string usage = "usage: " + program +
                            " --scene FILE --connect ENDPOINT [--role ROLE] [--run-id ID]"
                            " [--timeout SECONDS]";
  std::map<std::string, std::string> options;
  for (int i = 1; i < argc; ++i) {
    const std::string key = argv[i];
    if (key == "--help" || key == "-h") throw UserError(usage);
    if (key.rfind("--", 0) != 0 || i + 1 >= argc)
      throw UserError("unexpected argument '" + key + "'; " + usage);
    options[key.substr(2)] = argv[++i];
  }
  for (const auto& [key, value] : options)
    if (key != "scene" && key != "connect" && key != "role" && key != "run-id" && key != "timeout")
      throw UserError("unknown option --" + key + "; " + usage);
  if (!options.count("scene") || !options.count("connect"))
    throw UserError("--scene and --connect are required; " + usage);
  return options;
}

}  // namespace

double secondsOption(const std::string& option, const std::string& value) {
  std::size_t used = 0;
  double seconds = -1;
  try {
    seconds = std::stod(value, &used);
  } catch (const std::exception&) {
  }
  if (used != value.size() || !(seconds >= 0))
    throw UserError("--" + option + " takes a number of seconds >= 0, got '" + value + "'");
  return seconds;
}

int runParticipantProcess(int argc, char** argv, const std::string& program,
                          const std::string& default_role, const ParticipantFactory& make) {
  std::string role = default_role;
  std::unique_ptr<ParticipantClient> client;
  retainFreedMemory();
  try {
    const auto options = parseOptions(argc, argv, program);
    if (options.count("role")) role = options.at("role");
    const SceneParameters scene = loadScene(options.at("scene"));
    const double timeout = options.count("timeout") ? secondsOption("timeout", options.at("timeout")) : 0.0;
    bool listed = false;
    for (const auto& p : scene.participants) listed = listed || p.role == role;
    if (!listed)
      throw UserError("scene '" + scene.source_file + "' has no participant with role '" + role +
                      "'" + (role.empty() ? " (pass --role)" : ""));
    auto participant = make(scene, role);
    ZmqChannel channel(options.at("connect"), role);
    client = std::make_unique<ParticipantClient>(
        channel, options.count("run-id") ? options.at("run-id") : scene.name, timeout);
    client->connect(*participant);
    client->exchange(*participant);
    client->close();
    return 0;
  } catch (const std::exception& e) {
    std::cerr << program << " (" << role << "): error";
    if (client && client->increment() > 0) std::cerr << " at increment " << client->increment();
    std::cerr << ": " << e.what() << std::endl;
    return 1;
  }
}

}  // namespace flexdie
