#include "protocol/SheetBlock.hpp"

#include "protocol/SceneReader.hpp"
#include "sheet.pb.h"

namespace flexdie {
namespace {

using namespace scene_reader;

// The material's hardening oneof (proto/sheet.proto): one block per law.
HardeningParameters readHardening(const SceneReader& in, const Node& node) {
  if (in.has(node, "voce")) {
    const Node voce = in.child(node, "voce");
    return VoceHardeningParameters{in.number(voce, "sigma0", kPositive),
                                   in.number(voce, "q", {0, kInf, false, true}),
                                   in.number(voce, "b", kPositive)};
  }
  if (!in.has(node, "swift"))
    in.fail(node.location, node.path + ": missing hardening block, swift { ... } or voce { ... }");
  const Node swift = in.child(node, "swift");
  return SwiftHardeningParameters{in.number(swift, "k", kPositive),
                                  in.number(swift, "n", {0, 1, false, true}),
                                  in.number(swift, "eps0", {0, 1, true, true})};
}

ElastoplasticMaterial readElastoplastic(const SceneReader& in, const Node& node) {
  ElastoplasticMaterial m;
  m.E = in.number(node, "young_modulus", kPositive);
  m.nu = in.number(node, "poisson_ratio", {-1, 0.5, true, true});
  m.hardening = readHardening(in, node);
  return m;
}

SheetParameters readSheet(const SceneReader& in, const Node& node) {
  SheetParameters s;  // defaults live in the struct (base/SheetParameters.hpp)
  s.blank_radius = in.number(node, "blank_radius", kPositive);
  s.thickness = in.number(node, "thickness", {0, s.blank_radius, true, true});
  s.mid_surface_z = in.number(node, "mid_surface_z", kAny);
  s.elements = in.integer(node, "elements", {1, 100000});
  s.thickness_points = in.integer(node, "thickness_points", {5, 15}, s.thickness_points);
  s.material = readElastoplastic(in, in.required(node, "material"));
  s.clamped_edge = in.flag(node, "clamped_edge", s.clamped_edge);
  s.symmetry_axis = in.flag(node, "symmetry_axis", s.symmetry_axis);
  switch (in.enumeration(node, "fluid_pressure", sheet::Sheet::NONE)) {
    case sheet::Sheet::PRESSURE:
      s.pressure_control = FollowerPressureControl::Pressure;
      break;
    case sheet::Sheet::POLE_RISE:
      s.pressure_control = FollowerPressureControl::PoleRise;
      break;
    default:
      s.pressure_control = FollowerPressureControl::None;
  }
  s.strain_increment_limit =
      in.number(node, "strain_increment_limit", {1e-6, 0.1}, s.strain_increment_limit);
  s.rotation_increment_limit_deg =
      in.number(node, "rotation_increment_limit_deg", {1e-3, 10}, s.rotation_increment_limit_deg);
  s.yield_step_floor = in.number(node, "yield_step_floor", {0, 0.1}, s.yield_step_floor);
  return s;
}

}  // namespace

SheetParameters readSheetBlock(const ParsedScene& scene, const std::string& role) {
  const SceneReader in(scene.file);
  SheetParameters s =
      readSheet(in, in.body(scene, role, extensionOf(sheet::Sheet::descriptor(), "sheet")));
  // Nothing is built that the scene does not ask for: a face is an interface surface only when
  // a contact pair names it.
  for (const auto& c : scene.message.contact())
    for (const std::string& side : {c.slave(), c.master()}) {
      if (side == role + ".bottom") s.bottom_face_contact = true;
      if (side == role + ".top") s.top_face_contact = true;
    }
  return s;
}

SheetParameters readSheetBlock(const std::string& scene_file, const std::string& role) {
  return readSheetBlock(*readSceneFile(scene_file), role);
}

SheetParameters parseSheetBlock(const std::string& text, const std::string& source_name,
                                const std::string& role) {
  return readSheetBlock(*parseSceneText(text, source_name), role);
}

}  // namespace flexdie
