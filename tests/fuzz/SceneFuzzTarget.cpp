#include <string>

#include "base/Error.hpp"
#include "protocol/DieBlock.hpp"
#include "protocol/SceneLoader.hpp"
#include "protocol/SceneReader.hpp"
#include "protocol/SheetBlock.hpp"
#include "protocol/SpringChainBlock.hpp"
#include "tests/fuzz/FuzzTargets.hpp"

namespace flexdie {

void fuzzScene(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const std::string source = "fuzz.textproto";
  try {
    (void)parseScene(text, source);
  } catch (const UserError&) {  // a named error: the expected outcome for a bad file
  }
  // Parsed once, as parseSheetBlock(text, ...) and the other body readers would each parse it.
  std::unique_ptr<scene_reader::ParsedScene> parsed;
  try {
    parsed = scene_reader::parseSceneText(text, source);
  } catch (const UserError&) {
    return;
  }
  for (const auto& participant : parsed->message.participant()) {
    const std::string& role = participant.role();
    try {
      (void)readSheetBlock(*parsed, role);
    } catch (const UserError&) {
    }
    try {
      (void)readDieBlock(*parsed, role);
    } catch (const UserError&) {
    }
    try {
      (void)readSpringChainBlock(*parsed, role);
    } catch (const UserError&) {
    }
  }
}

}  // namespace flexdie
