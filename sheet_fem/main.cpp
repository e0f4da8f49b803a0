// flexdie-sheet: the sheet participant. Parses options, reads the participant's
// [flexdie.sheet.sheet] body and wires SheetModel to the protocol; the physics is in the
// flexdie_sheet_fem library.
#include "protocol/ParticipantProcess.hpp"
#include "protocol/SheetBlock.hpp"
#include "sheet_fem/SheetModel.hpp"

int main(int argc, char** argv) {
  return flexdie::runParticipantProcess(
      argc, argv, "flexdie-sheet", "sheet",
      [](const flexdie::SceneParameters& scene, const std::string& role) {
        return std::make_unique<flexdie::SheetModel>(
            flexdie::readSheetBlock(scene.source_file, role), scene);
      });
}
