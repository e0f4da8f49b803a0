// flexdie-die: the flexible-die participant. Parses options, reads the participant's
// [flexdie.die.die] body and wires DieModel to the protocol; the physics is in the
// flexdie_die_efgm library.
#include "die_efgm/DieModel.hpp"
#include "protocol/DieBlock.hpp"
#include "protocol/ParticipantProcess.hpp"

int main(int argc, char** argv) {
  return flexdie::runParticipantProcess(
      argc, argv, "flexdie-die", "die",
      [](const flexdie::SceneParameters& scene, const std::string& role) {
        return std::make_unique<flexdie::DieModel>(flexdie::readDieBlock(scene.source_file, role),
                                                   scene);
      });
}
