// The whole of a participant executable's main, so that each main.cpp only wires its solver:
//   flexdie-sheet --scene FILE --connect ENDPOINT --run-id ID [--role ROLE] [--timeout S]
// (--help or -h: the usage, one line per option, on stdout and exit code 0). Parses the options,
// loads the scene, checks that the role is one of its participants, makes the participant (which
// reads its own body), connects, serves increments until the coupler finishes, and turns every
// error into a message on stderr ("flexdie-sheet (sheet): error: ...") and a non-zero exit code.
#pragma once

#include <functional>
#include <memory>
#include <string>

#include "base/CoupledParticipant.hpp"
#include "base/SceneParameters.hpp"

namespace flexdie {

// Makes the participant of `role` from the coupler's part of the scene; the participant reads
// its own body from the scene file scene.source_file (e.g. readSheetBlock(scene.source_file,
// role), protocol/SheetBlock.hpp). The role is one of scene.participants.
using ParticipantFactory = std::function<std::unique_ptr<CoupledParticipant>(
    const SceneParameters& scene, const std::string& role)>;

// A non-negative number of seconds given on the command line as --<option> VALUE; a UserError
// naming the option otherwise.
double secondsOption(const std::string& option, const std::string& value);

int runParticipantProcess(int argc, char** argv, const std::string& program,
                          const std::string& default_role, const ParticipantFactory& make);

}  // namespace flexdie
