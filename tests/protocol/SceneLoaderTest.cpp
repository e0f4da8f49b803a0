// The scene loader (the coupler's part of a scene) and the readers of the bodies (sheet, die,
// spring chain): every scene file of the tree parses; bad input is an error naming
// file:line:column; a body of a type the program does not know is skipped by the coupler.
#include "protocol/SceneLoader.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "base/Error.hpp"
#include "die.pb.h"
#include "protocol/DieBlock.hpp"
#include "protocol/SceneReader.hpp"
#include "protocol/SheetBlock.hpp"
#include "protocol/SpringChainBlock.hpp"
#include "sheet.pb.h"
#include "spring_chain.pb.h"
#include "tests/fixtures/TestTree.hpp"

using namespace flexdie;

namespace {

// The first UserError of f, or "".
template <class F>
std::string errorOf(F&& f) {
  try {
    f();
  } catch (const UserError& e) {
    return e.what();
  }
  return "";
}

std::string sceneError(const std::string& text) {
  return errorOf([&] { parseScene(text, "scene.textproto"); });
}

std::string fileText(const std::string& path) {
  std::ifstream in(path);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

const char* const kChain = R"(name: "t"
participant { role: "a" command: "x" [flexdie.stand_in.spring_chain] { } }
loading { control: STROKE trial_increment: 0.1 }
end { increments: 3 }
)";

std::string sceneA() {
  return flexdie::test::sourcePath("cases/al1060_elastic_die.textproto");
}

// Every scene file of the tree loads in the coupler, and each participant's body in its reader.
TEST(SceneLoader, EverySceneFileOfTheTreeParses) {
  int files = 0, bodies = 0;
  for (const char* folder : {"/cases", "/tests/integration/scenes", "/examples"})
    for (const auto& entry :
         std::filesystem::recursive_directory_iterator(flexdie::test::sourceTree() + folder)) {
      if (entry.path().extension() != ".textproto" ||
          entry.path().filename() == "mistyped_field.textproto")  // its error is the test
        continue;
      const std::string file = entry.path().string();
      SCOPED_TRACE(file);
      SceneParameters scene;
      ASSERT_NO_THROW(scene = loadScene(file));
      const auto parsed = scene_reader::readSceneFile(file);
      for (const auto& p : parsed->message.participant()) {
        if (p.HasExtension(sheet::sheet)) {
          EXPECT_NO_THROW(readSheetBlock(file, p.role()));
        }
        if (p.HasExtension(die::die)) {
          EXPECT_NO_THROW(readDieBlock(file, p.role()));
        }
        if (p.HasExtension(stand_in::spring_chain)) {
          EXPECT_NO_THROW(readSpringChainBlock(file, p.role()));
        }
        bodies += p.HasExtension(sheet::sheet) + p.HasExtension(die::die) +
                  p.HasExtension(stand_in::spring_chain);
      }
      ++files;
    }
  EXPECT_GE(files, 20);
  EXPECT_GE(bodies, 35);
}

// A body read from a scene parsed once (the fuzz harness reads all three bodies so) is the one
// read from the file or the text: the same parse and the same reader, so the same numbers to the
// last bit, and the same error.
TEST(SceneLoader, ABodyFromTheParsedSceneIsTheBodyFromTheFile) {
  const auto parsed = scene_reader::readSceneFile(sceneA());
  const SheetParameters sheet = readSheetBlock(*parsed, "sheet");
  const SheetParameters sheet_of_file = readSheetBlock(sceneA(), "sheet");
  EXPECT_EQ(sheet.blank_radius, sheet_of_file.blank_radius);
  EXPECT_EQ(sheet.thickness, sheet_of_file.thickness);
  EXPECT_EQ(sheet.elements, sheet_of_file.elements);
  EXPECT_EQ(sheet.bottom_face_contact, sheet_of_file.bottom_face_contact);
  EXPECT_EQ(sheet.top_face_contact, sheet_of_file.top_face_contact);
  const DieParameters die = readDieBlock(*parsed, "die");
  const DieParameters die_of_file = readDieBlock(sceneA(), "die");
  EXPECT_EQ(die.radius, die_of_file.radius);
  EXPECT_EQ(die.height, die_of_file.height);
  EXPECT_EQ(die.nodes_radial, die_of_file.nodes_radial);
  EXPECT_EQ(die.strain_increment_limit, die_of_file.strain_increment_limit);
  EXPECT_EQ(errorOf([&] { readDieBlock(*parsed, "sheet"); }),
            errorOf([&] { readDieBlock(sceneA(), "sheet"); }));
  const auto chain_scene = scene_reader::parseSceneText(kChain, "chain.textproto");
  const SpringChainParameters chain = readSpringChainBlock(*chain_scene, "a");
  EXPECT_EQ(chain.role, "a");
  EXPECT_EQ(chain.nodes, parseSpringChainBlock(kChain, "chain.textproto", "a").nodes);
}

// Reference: the numbers of docs/architecture.md, "Scenes", scene A and B.
TEST(SceneLoader, SceneAHoldsTheNumbersOfScenesMd) {
  const SceneParameters a = loadScene(sceneA());
  ASSERT_EQ(a.participants.size(), 2u);
  EXPECT_EQ(a.participants[0].role, "sheet");
  EXPECT_EQ(a.participants[1].role, "die");
  EXPECT_TRUE(a.participants[0].command.empty());  // the default, {bin}/flexdie-sheet
  const SheetParameters sheet = readSheetBlock(sceneA(), "sheet");
  const DieParameters die = readDieBlock(sceneA(), "die");
  const auto* mr = std::get_if<MooneyRivlinMaterial>(&die.material);
  ASSERT_NE(mr, nullptr);
  EXPECT_EQ(sheet.elements, 33);
  EXPECT_DOUBLE_EQ(sheet.material.E, 69800.0);
  const auto& swift = std::get<SwiftHardeningParameters>(sheet.material.hardening);
  EXPECT_DOUBLE_EQ(swift.K, 163.0);
  EXPECT_DOUBLE_EQ(swift.n, 0.27);
  EXPECT_DOUBLE_EQ(swift.eps0, 0.0055);
  EXPECT_EQ(die.nodes_radial * die.nodes_axial, 456);
  // E = 10, nu = 0.49 as a neo-Hookean solid: C10 = E / (4 (1 + nu)), C01 = 0,
  // K = E / (3 (1 - 2 nu)); the scene file gives them to 10 digits.
  EXPECT_NEAR(mr->C10, 10.0 / (4 * 1.49), 1e-9);
  EXPECT_EQ(mr->C01, 0.0);
  EXPECT_NEAR(mr->bulk_modulus, 10.0 / (3 * 0.02), 1e-6);
  EXPECT_EQ(mr->volumetric, MooneyRivlinMaterial::Volumetric::SimoTaylor);
  EXPECT_DOUBLE_EQ(die.wall_surface_depth, 10.0);
  ASSERT_EQ(a.contacts.size(), 3u);
  EXPECT_EQ(a.contacts[1].slave, "die.wall");
  EXPECT_EQ(a.contacts[2].slave, "sheet.top");  // against the upper die's hole wall
  ASSERT_EQ(a.rigid_tools.size(), 1u);
  EXPECT_EQ(a.rigid_tools[0].name, "upper_die");
  EXPECT_TRUE(sheet.bottom_face_contact);  // named by the contact pairs
  EXPECT_TRUE(sheet.top_face_contact);
  EXPECT_EQ(a.reported_heights, (std::vector<double>{19.5, 30.0}));
  EXPECT_DOUBLE_EQ(*a.end.bulge_height, 30.0);
  EXPECT_EQ(die.tangent_reuse, 8);              // the scene's choice (docs/validation-coupled.md)
  EXPECT_EQ(DieParameters{}.tangent_reuse, 0);  // the paper's scheme is the default
  const std::string scene_b = flexdie::test::sourceTree() + "/cases/ss321_polyurethane.textproto";
  const SceneParameters b = loadScene(scene_b);
  const DieParameters b_die = readDieBlock(scene_b, "die");
  const SheetParameters b_sheet = readSheetBlock(scene_b, "sheet");
  const auto* b_mr = std::get_if<MooneyRivlinMaterial>(&b_die.material);
  ASSERT_NE(b_mr, nullptr);
  EXPECT_DOUBLE_EQ(b_mr->C10, 4.0);
  EXPECT_DOUBLE_EQ(b_mr->bulk_modulus, 2000.0);
  EXPECT_EQ(b_die.nodes_radial * b_die.nodes_axial, 546);
  EXPECT_EQ(b_sheet.elements, 51);
  EXPECT_TRUE(b_sheet.top_face_contact);
  ASSERT_EQ(b.rigid_tools.size(), 1u);
  EXPECT_EQ(b.rigid_tools[0].outward_side, -1);
  EXPECT_DOUBLE_EQ(b.rigid_tools[0].pieces[1].arc->radius, 3.0);
  EXPECT_DOUBLE_EQ(b.contacts[0].friction, 0.1);
}

TEST(SceneLoader, DefaultsComeFromTheParameterStructs) {
  const SceneParameters s = parseScene(kChain, "chain");
  EXPECT_EQ(s.output.folder, "out/t");
  EXPECT_EQ(s.participants.at(0).command, std::vector<std::string>{"x"});
  const SpringChainParameters c = parseSpringChainBlock(kChain, "chain", "a");
  EXPECT_EQ(c.role, "a");
  EXPECT_EQ(c.nodes, SpringChainParameters{}.nodes);
  EXPECT_EQ(c.stiffness, SpringChainParameters{}.stiffness);
}

TEST(SceneLoader, MistypedFieldNameGivesFileLineColumn) {
  const std::string e = sceneError(std::string(kChain) + "numerics { normal_penalty_facter: 3 }\n");
  EXPECT_NE(e.find("scene.textproto:5:"), std::string::npos) << e;
  EXPECT_NE(e.find("normal_penalty_facter"), std::string::npos) << e;
}

// Inside a body whose type the reader knows the parser is as strict as anywhere else.
TEST(SceneLoader, MistypedFieldInsideAKnownBodyGivesFileLineColumn) {
  const std::string text = R"(name: "t"
participant { role: "sheet" [flexdie.sheet.sheet] {
  blank_radius: 50 thicknes: 1 } }
loading { control: STROKE trial_increment: 0.1 }
end { increments: 3 })";
  const std::string e = errorOf([&] { parseSheetBlock(text, "scene.textproto", "sheet"); });
  EXPECT_NE(e.find("scene.textproto:3:"), std::string::npos) << e;
  EXPECT_NE(e.find("thicknes"), std::string::npos) << e;
}

TEST(SceneLoader, MistypedValueGivesFileLineColumn) {
  const std::string text = R"(name: "t"
participant { role: "a" [flexdie.stand_in.spring_chain] {
  nodes: "many" } }
loading { control: STROKE trial_increment: 0.1 }
end { increments: 3 })";
  const std::string e = errorOf([&] { parseSpringChainBlock(text, "scene.textproto", "a"); });
  EXPECT_NE(e.find("scene.textproto:3:"), std::string::npos) << e;
}

TEST(SceneLoader, MissingRequiredFieldNamesItAndItsBlock) {
  const std::string text = R"(name: "t"
participant { role: "sheet"
  [flexdie.sheet.sheet] {
    blank_radius: 50 mid_surface_z: 0 elements: 4
    material { young_modulus: 1 poisson_ratio: 0.3 swift { k: 1 n: 0.2 eps0: 0.01 } }
  }
}
loading { control: STROKE trial_increment: 0.1 }
end { increments: 3 })";
  EXPECT_EQ(sceneError(text), "");  // the coupler does not read the body
  const std::string e = errorOf([&] { parseSheetBlock(text, "scene.textproto", "sheet"); });
  EXPECT_NE(e.find("scene.textproto:3:"), std::string::npos) << e;
  EXPECT_NE(e.find("missing field sheet.thickness"), std::string::npos) << e;
}

// The hardening oneof of proto/sheet.proto: a voce block gives the Voce law's parameters, a
// material without a hardening block names the two it may have.
TEST(SceneLoader, SheetHardeningIsTheBlockGiven) {
  const std::string text = R"(name: "t"
participant { role: "sheet"
  [flexdie.sheet.sheet] {
    blank_radius: 50 thickness: 1 mid_surface_z: 0 elements: 4
    material { young_modulus: 1 poisson_ratio: 0.3 HARDENING }
  }
}
loading { control: STROKE trial_increment: 0.1 }
end { increments: 3 })";
  std::string voce = text;
  voce.replace(voce.find("HARDENING"), 9, "voce { sigma0: 40 q: 60 b: 12 }");
  const SheetParameters sheet = parseSheetBlock(voce, "scene.textproto", "sheet");
  ASSERT_TRUE(std::holds_alternative<VoceHardeningParameters>(sheet.material.hardening));
  const auto& p = std::get<VoceHardeningParameters>(sheet.material.hardening);
  EXPECT_EQ(p.sigma0, 40.0);
  EXPECT_EQ(p.Q, 60.0);
  EXPECT_EQ(p.b, 12.0);
  std::string none = text;
  none.replace(none.find("HARDENING"), 9, "");
  const std::string e = errorOf([&] { parseSheetBlock(none, "scene.textproto", "sheet"); });
  EXPECT_NE(e.find("scene.textproto:5:"), std::string::npos) << e;
  EXPECT_NE(e.find("missing hardening block, swift { ... } or voce { ... }"), std::string::npos)
      << e;
}

TEST(SceneLoader, OutOfRangeValueIsRejectedAtItsLine) {
  std::string text = kChain;
  text.replace(text.find("{ }"), 3, "{ stiffness: -5 }");
  const std::string e = errorOf([&] { parseSpringChainBlock(text, "scene.textproto", "a"); });
  EXPECT_NE(e.find("scene.textproto:2:72:"), std::string::npos) << e;  // where "stiffness" stands
  EXPECT_NE(e.find("a.stiffness = -5 lies outside (0, inf)"), std::string::npos) << e;
}

TEST(SceneLoader, TangentReuseOutsideItsRangeIsRejected) {
  std::string text = fileText(sceneA());
  text.replace(text.find("tangent_reuse: 8"), 16, "tangent_reuse: 11");
  const std::string e = errorOf([&] { parseDieBlock(text, "scene.textproto", "die"); });
  EXPECT_NE(e.find("die.tangent_reuse = 11 lies outside [0, 10]"), std::string::npos) << e;
}

TEST(SceneLoader, CheckpointEverySecondsIsNonNegative) {
  const std::string e =
      sceneError(std::string(kChain) + "output { checkpoint_every_seconds: -1 }\n");
  EXPECT_NE(e.find("output.checkpoint_every_seconds = -1 lies outside [0, 1e+09]"),
            std::string::npos)
      << e;
  EXPECT_EQ(parseScene(std::string(kChain) + "output { checkpoint_every_seconds: 0.5 }\n", "s")
                .output.checkpoint_every_seconds,
            0.5);
  EXPECT_EQ(parseScene(kChain, "s").output.checkpoint_every_seconds, 60.0);  // the default
}

// The contact options of numerics: the slip-onset lookahead within [0, 1], read with its default
// 0 (every onset landed on, r5); the contact's geometric stiffness off unless set.
TEST(SceneLoader, ContactNumericsAreReadWithTheirRanges) {
  const std::string e =
      sceneError(std::string(kChain) + "numerics { slip_onset_lookahead: 1.5 }\n");
  EXPECT_NE(e.find("numerics.slip_onset_lookahead = 1.5 lies outside [0, 1]"), std::string::npos)
      << e;
  const SceneParameters set =
      parseScene(std::string(kChain) +
                     "numerics { slip_onset_lookahead: 0.25 contact_geometric_stiffness: true }\n",
                 "s");
  EXPECT_EQ(set.numerics.slip_onset_lookahead, 0.25);
  EXPECT_TRUE(set.numerics.contact_geometric_stiffness);
  const SceneParameters plain = parseScene(kChain, "s");
  EXPECT_EQ(plain.numerics.slip_onset_lookahead, 0.0);
  EXPECT_FALSE(plain.numerics.contact_geometric_stiffness);
  EXPECT_EQ(loadScene(flexdie::test::sourceTree() + "/cases/ss321_polyurethane.textproto")
                .numerics.slip_onset_lookahead,
            1.0);  // scene B's choice (docs/validation-coupled.md, "Scene B to h = 35")
}

TEST(SceneLoader, MissingEndConditionIsAnError) {
  const std::string e = sceneError(R"(name: "t"
participant { role: "a" }
loading { control: STROKE trial_increment: 0.1 }
end { })");
  EXPECT_NE(e.find("end: give at least one of"), std::string::npos) << e;
}

TEST(SceneLoader, UnreadableFileIsNamed) {
  const std::string e = errorOf([] { loadScene("/nonexistent/scene.textproto"); });
  EXPECT_NE(e.find("/nonexistent/scene.textproto"), std::string::npos) << e;
  const std::string f = errorOf([] { readSheetBlock("/nonexistent/scene.textproto", "sheet"); });
  EXPECT_NE(f.find("/nonexistent/scene.textproto"), std::string::npos) << f;
}

// ---- participants --------------------------------------------------------------------------

// A third party's body, an extension of Participant that no flexdie program links, is skipped
// by the coupler's loader (and by the readers of the other bodies); the rest stays strict.
TEST(SceneLoader, AThirdPartysBodyLoadsInTheCoupler) {
  const std::string text = R"(name: "t"
participant {
  role: "membrane"
  command: ["{python}", "membrane.py", "--fast"]
  [acme.membrane.membrane] { tension: 3.5 layer { name: "a" ply: [1, 2] } kind: SOFT }
}
participant { role: "a" command: "x" [flexdie.stand_in.spring_chain] { nodes: 4 } }
tie { first: "membrane.edge" second: "a.end" stiffness: 10 }
loading { control: STROKE trial_increment: 0.1 }
end { increments: 3 })";
  const SceneParameters s = parseScene(text, "scene.textproto");
  ASSERT_EQ(s.participants.size(), 2u);
  EXPECT_EQ(s.participants[0].role, "membrane");
  EXPECT_EQ(s.participants[0].command,
            (std::vector<std::string>{"{python}", "membrane.py", "--fast"}));
  EXPECT_EQ(parseSpringChainBlock(text, "scene.textproto", "a").nodes, 4);
  // Strict outside the unknown body.
  std::string bad = text;
  bad.replace(bad.find("stiffness: 10"), 13, "stifness: 10");
  EXPECT_NE(sceneError(bad).find("scene.textproto:8:"), std::string::npos) << sceneError(bad);
}

// A participant without the body its program reads: the error names the role, the block to
// write and file:line:column (of the participant block); a role the scene lacks names the file.
TEST(SceneLoader, AMissingBodyNamesTheRoleAndTheExtension) {
  const std::string text = R"(name: "t"
participant { role: "sheet" [flexdie.sheet.sheet] { blank_radius: 50 } }
participant {
  role: "die"
}
loading { control: STROKE trial_increment: 0.1 }
end { increments: 3 })";
  const std::string e = errorOf([&] { parseDieBlock(text, "scene.textproto", "die"); });
  EXPECT_NE(e.find("scene.textproto:3:"), std::string::npos) << e;
  EXPECT_NE(e.find("participant 'die' has no body [flexdie.die.die] { ... }"), std::string::npos)
      << e;
  const std::string wrong = errorOf([&] { parseDieBlock(text, "scene.textproto", "sheet"); });
  EXPECT_NE(wrong.find("participant 'sheet' has no body [flexdie.die.die] { ... }"),
            std::string::npos)
      << wrong;
  EXPECT_NE(wrong.find("(it holds [flexdie.sheet.sheet])"), std::string::npos) << wrong;
  const std::string absent = errorOf([&] { parseDieBlock(text, "scene.textproto", "pad"); });
  EXPECT_NE(absent.find("scene.textproto: the scene has no participant with role 'pad'"),
            std::string::npos)
      << absent;
}

TEST(SceneLoader, RolesAreRequiredWellFormedAndUnique) {
  const std::string tail =
      "loading { control: STROKE trial_increment: 0.1 }\nend { increments: 3 }\n";
  EXPECT_NE(sceneError("name: \"t\"\n" + tail).find("the scene has no participant"),
            std::string::npos);
  EXPECT_NE(sceneError("name: \"t\"\nparticipant { command: \"x\" }\n" + tail)
                .find("missing field participant[0].role"),
            std::string::npos);
  EXPECT_NE(sceneError("name: \"t\"\nparticipant { role: \"Die\" }\n" + tail)
                .find("scene.textproto:2:15: participant[0].role 'Die' must match [a-z0-9_]+"),
            std::string::npos)
      << sceneError("name: \"t\"\nparticipant { role: \"Die\" }\n" + tail);
  EXPECT_NE(
      sceneError("name: \"t\"\nparticipant { role: \"a\" }\nparticipant { role: \"a\" }\n" + tail)
          .find("scene.textproto:3:15: role 'a' is used twice"),
      std::string::npos);
}

// The sheet's faces are interface surfaces when a contact pair names them by its own role.
TEST(SceneLoader, TheSheetsFacesFollowTheContactPairsOfItsRole) {
  std::string text = fileText(sceneA());
  const SheetParameters as_sheet = parseSheetBlock(text, "a.textproto", "sheet");
  EXPECT_TRUE(as_sheet.bottom_face_contact);
  for (std::string::size_type at = 0; (at = text.find("\"sheet", at)) != std::string::npos;)
    text.replace(at, 6, "\"blank");
  const SheetParameters as_blank = parseSheetBlock(text, "a.textproto", "blank");
  EXPECT_TRUE(as_blank.bottom_face_contact);
  EXPECT_TRUE(as_blank.top_face_contact);  // the pair with the upper die's wall
  // Without that pair the top face is no interface surface.
  const std::string::size_type pair = text.find("contact { slave: \"blank.top\"");
  ASSERT_NE(pair, std::string::npos);
  text.erase(pair, text.find('\n', pair) - pair);
  EXPECT_FALSE(parseSheetBlock(text, "a.textproto", "blank").top_face_contact);
  EXPECT_EQ(as_blank.elements, as_sheet.elements);
}

}  // namespace
