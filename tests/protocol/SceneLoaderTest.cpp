// The scene loader: every case file parses; bad input is an error naming file:line:column.
#include "protocol/SceneLoader.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "base/Error.hpp"

using namespace flexdie;

namespace {

std::string errorOf(const std::string& text) {
  try {
    parseScene(text, "scene.textproto");
  } catch (const UserError& e) {
    return e.what();
  }
  return "";
}

const char* const kChain = R"(name: "t"
spring_chain { role: "a" command: "x" }
loading { control: STROKE trial_increment: 0.1 }
end { increments: 3 }
)";

TEST(SceneLoader, EveryCaseFileParses) {
  int files = 0;
  for (const auto& entry :
       std::filesystem::recursive_directory_iterator(std::string(FLEXDIE_SOURCE_DIR) + "/cases"))
    if (entry.path().extension() == ".textproto") {
      SCOPED_TRACE(entry.path().string());
      EXPECT_NO_THROW(loadScene(entry.path().string()));
      ++files;
    }
  EXPECT_GE(files, 4);
}

// Reference: the numbers of ../shared/SCENES.md, scene A and B.
TEST(SceneLoader, SceneAHoldsTheNumbersOfScenesMd) {
  const SceneParameters a =
      loadScene(std::string(FLEXDIE_SOURCE_DIR) + "/cases/al1060_elastic_die.textproto");
  ASSERT_TRUE(a.sheet && a.die && a.die->mooney_rivlin);
  EXPECT_EQ(a.sheet->elements, 33);
  EXPECT_DOUBLE_EQ(a.sheet->material.E, 69800.0);
  EXPECT_DOUBLE_EQ(a.sheet->material.swift.K, 163.0);
  EXPECT_DOUBLE_EQ(a.sheet->material.swift.n, 0.27);
  EXPECT_DOUBLE_EQ(a.sheet->material.swift.eps0, 0.0055);
  EXPECT_EQ(a.die->nodes_radial * a.die->nodes_axial, 456);
  // E = 10, nu = 0.49 as a neo-Hookean solid: C10 = E / (4 (1 + nu)), C01 = 0,
  // K = E / (3 (1 - 2 nu)); the scene file gives them to 10 digits.
  EXPECT_NEAR(a.die->mooney_rivlin->C10, 10.0 / (4 * 1.49), 1e-9);
  EXPECT_EQ(a.die->mooney_rivlin->C01, 0.0);
  EXPECT_NEAR(a.die->mooney_rivlin->bulk_modulus, 10.0 / (3 * 0.02), 1e-6);
  EXPECT_EQ(a.die->mooney_rivlin->volumetric, MooneyRivlinMaterial::Volumetric::SimoTaylor);
  EXPECT_DOUBLE_EQ(a.die->wall_surface_depth, 10.0);
  ASSERT_EQ(a.contacts.size(), 2u);
  EXPECT_EQ(a.contacts[1].slave, "die.wall");
  EXPECT_TRUE(a.sheet->bottom_face_contact);  // named by the contact pair
  EXPECT_FALSE(a.sheet->top_face_contact);    // nothing touches the top face in scene A
  EXPECT_EQ(a.reported_heights, (std::vector<double>{19.5, 30.0}));
  EXPECT_DOUBLE_EQ(*a.end.bulge_height, 30.0);
  EXPECT_EQ(a.die->tangent_reuse, 8);           // the scene's choice (docs/validation-coupled.md)
  EXPECT_EQ(DieParameters{}.tangent_reuse, 0);  // the paper's scheme is the default
  const SceneParameters b =
      loadScene(std::string(FLEXDIE_SOURCE_DIR) + "/cases/ss321_polyurethane.textproto");
  ASSERT_TRUE(b.die && b.die->mooney_rivlin);
  EXPECT_DOUBLE_EQ(b.die->mooney_rivlin->C10, 4.0);
  EXPECT_DOUBLE_EQ(b.die->mooney_rivlin->bulk_modulus, 2000.0);
  EXPECT_EQ(b.die->nodes_radial * b.die->nodes_axial, 546);
  EXPECT_EQ(b.sheet->elements, 51);
  EXPECT_TRUE(b.sheet->top_face_contact);
  ASSERT_EQ(b.rigid_tools.size(), 1u);
  EXPECT_EQ(b.rigid_tools[0].outward_side, -1);
  EXPECT_DOUBLE_EQ(b.rigid_tools[0].pieces[1].arc->radius, 3.0);
  EXPECT_DOUBLE_EQ(b.contacts[0].friction, 0.1);
}

TEST(SceneLoader, DefaultsComeFromTheParameterStructs) {
  const SceneParameters s = parseScene(kChain, "chain");
  EXPECT_EQ(s.spring_chains.at(0).nodes, SpringChainParameters{}.nodes);
  EXPECT_EQ(s.output.folder, "out/t");
  EXPECT_EQ(s.participants.at(0).command, std::vector<std::string>{"x"});
}

TEST(SceneLoader, MistypedFieldNameGivesFileLineColumn) {
  const std::string e = errorOf(std::string(kChain) + "numerics { normal_penalty_facter: 3 }\n");
  EXPECT_NE(e.find("scene.textproto:5:"), std::string::npos) << e;
  EXPECT_NE(e.find("normal_penalty_facter"), std::string::npos) << e;
}

TEST(SceneLoader, MistypedValueGivesFileLineColumn) {
  const std::string e = errorOf(R"(name: "t"
spring_chain { role: "a" command: "x"
  nodes: "many" }
loading { control: STROKE trial_increment: 0.1 }
end { increments: 3 })");
  EXPECT_NE(e.find("scene.textproto:3:"), std::string::npos) << e;
}

TEST(SceneLoader, MissingRequiredFieldNamesItAndItsBlock) {
  const std::string e = errorOf(R"(name: "t"
sheet {
  blank_radius: 50 mid_surface_z: 0 elements: 4
  material { young_modulus: 1 poisson_ratio: 0.3 swift { k: 1 n: 0.2 eps0: 0.01 } }
}
loading { control: STROKE trial_increment: 0.1 }
end { increments: 3 })");
  EXPECT_NE(e.find("scene.textproto:2:"), std::string::npos) << e;
  EXPECT_NE(e.find("missing field sheet.thickness"), std::string::npos) << e;
}

TEST(SceneLoader, OutOfRangeValueIsRejectedAtItsLine) {
  std::string text = kChain;
  text.replace(text.find("command"), 0, "stiffness: -5\n  ");
  const std::string e = errorOf(text);
  EXPECT_NE(e.find("scene.textproto:2:26:"), std::string::npos) << e;  // where "stiffness" stands
  EXPECT_NE(e.find("spring_chain[0].stiffness = -5 lies outside (0, inf)"), std::string::npos) << e;
}

TEST(SceneLoader, TangentReuseOutsideItsRangeIsRejected) {
  std::ifstream in(std::string(FLEXDIE_SOURCE_DIR) + "/cases/al1060_elastic_die.textproto");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  text.replace(text.find("tangent_reuse: 8"), 16, "tangent_reuse: 11");
  const std::string e = errorOf(text);
  EXPECT_NE(e.find("die.tangent_reuse = 11 lies outside [0, 10]"), std::string::npos) << e;
}

TEST(SceneLoader, MissingEndConditionIsAnError) {
  const std::string e = errorOf(R"(name: "t"
spring_chain { role: "a" command: "x" }
loading { control: STROKE trial_increment: 0.1 }
end { })");
  EXPECT_NE(e.find("end: give at least one of"), std::string::npos) << e;
}

TEST(SceneLoader, UnreadableFileIsNamed) {
  try {
    loadScene("/nonexistent/scene.textproto");
    FAIL();
  } catch (const UserError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/scene.textproto"), std::string::npos);
  }
}

}  // namespace
