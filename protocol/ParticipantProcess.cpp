#include "protocol/ParticipantProcess.hpp"

#include <iostream>
#include <map>
#include <optional>

#include "base/Error.hpp"
#include "base/ProcessMemory.hpp"
#include "protocol/ParticipantClient.hpp"
#include "protocol/SceneLoader.hpp"
#include "protocol/ZmqChannel.hpp"

namespace flexdie {
namespace {

std::string synopsisOf(const std::string& program) {
  return "usage: " + program + " --scene FILE --connect ENDPOINT --run-id ID\n" +
         std::string(8 + program.size(), ' ') + "[--role ROLE] [--timeout SECONDS]";
}

std::string usageOf(const std::string& program, const std::string& default_role) {
  const std::string role = default_role.empty() ? "required" : "default: " + default_role;
  return synopsisOf(program) +
         "\n"
         "  --scene FILE        the scene (text format of flexdie.scene.Scene,\n"
         "                      proto/scene.proto)\n"
         "  --connect ENDPOINT  the coupler's ZeroMQ endpoint, e.g.\n"
         "                      ipc://out/NAME/coupler.ipc or tcp://HOST:5555\n"
         "  --role ROLE         this participant's role in the scene (" +
         role +
         ")\n"
         "  --run-id ID         the run token sent in Hello, which the coupler prints\n"
         "                      (required)\n"
         "  --timeout SECONDS   longest wait for each message from the coupler; 0\n"
         "                      (default): wait as long as the coupler's connection\n"
         "                      stands; the Welcome is awaited up to the scene's\n"
         "                      numerics.handshake_timeout_s\n"
         "  -h, --help          print this text and exit\n"
         "flexdie-coupler --launch passes --connect, --scene, --role and --run-id.";
}

// The options as key -> value; empty when --help or -h asked for the usage.
std::optional<std::map<std::string, std::string>> parseOptions(int argc, char** argv,
                                                               const std::string& program) {
  std::string hint = "\n";  // appended, not "\n" + ...: GCC 12 warns there (-Wrestrict)
  hint += synopsisOf(program) + "\n(" + program + " --help explains each option)";
  std::map<std::string, std::string> options;
  for (int i = 1; i < argc; ++i) {
    const std::string key = argv[i];
    if (key == "--help" || key == "-h") return std::nullopt;
    if (key.rfind("--", 0) != 0) throw UserError("unexpected argument '" + key + "'" + hint);
    if (key != "--scene" && key != "--connect" && key != "--role" && key != "--run-id" &&
        key != "--timeout")
      throw UserError("unknown option " + key + hint);
    if (i + 1 >= argc) throw UserError(key + " needs a value" + hint);
    options[key.substr(2)] = argv[++i];
  }
  if (!options.count("scene") || !options.count("connect") || !options.count("run-id"))
    throw UserError(
        "--scene, --connect and --run-id are required (the coupler prints its run id "
        "when it starts; --launch passes it)" +
        hint);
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
    const auto parsed = parseOptions(argc, argv, program);
    if (!parsed) {
      std::cout << usageOf(program, default_role) << std::endl;
      return 0;
    }
    const auto& options = *parsed;
    if (options.count("role")) role = options.at("role");
    const SceneParameters scene = loadScene(options.at("scene"));
    const double timeout =
        options.count("timeout") ? secondsOption("timeout", options.at("timeout")) : 0.0;
    bool listed = false;
    for (const auto& p : scene.participants) listed = listed || p.role == role;
    if (!listed)
      throw UserError("scene '" + scene.source_file + "' has no participant with role '" + role +
                      "'" + (role.empty() ? " (pass --role)" : ""));
    auto participant = make(scene, role);
    ZmqChannel channel(options.at("connect"), role);
    client = std::make_unique<ParticipantClient>(channel, options.at("run-id"), timeout,
                                                 scene.numerics.handshake_timeout_s);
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
