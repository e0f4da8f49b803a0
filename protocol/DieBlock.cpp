#include "protocol/DieBlock.hpp"

#include "die.pb.h"
#include "protocol/SceneReader.hpp"

namespace flexdie {
namespace {

using namespace scene_reader;

// The die's material oneof (proto/die.proto): one block per law.
DieMaterialParameters readMaterial(const SceneReader& in, const Node& node) {
  if (in.has(node, "hypoelastic")) {
    const Node m = in.child(node, "hypoelastic");
    return HypoelasticMaterial{in.number(m, "young_modulus", kPositive),
                               in.number(m, "poisson_ratio", {-1, 0.5, true, true})};
  }
  if (!in.has(node, "mooney_rivlin"))
    in.fail(node.location,
            node.path + ": missing material block, hypoelastic { ... } or mooney_rivlin { ... }");
  const Node m = in.child(node, "mooney_rivlin");
  MooneyRivlinMaterial mr;
  mr.C10 = in.number(m, "c10", {0, kInf});
  mr.C01 = in.number(m, "c01", {0, kInf});
  mr.bulk_modulus = in.number(m, "bulk_modulus", kPositive);
  mr.volumetric = in.enumeration(m, "volumetric", die::MooneyRivlinMaterial::QUADRATIC) ==
                          die::MooneyRivlinMaterial::SIMO_TAYLOR
                      ? MooneyRivlinMaterial::Volumetric::SimoTaylor
                      : MooneyRivlinMaterial::Volumetric::Quadratic;
  if (!(mr.C10 + mr.C01 > 0))
    in.fail(m.location, node.path + ".mooney_rivlin: c10 + c01 must be > 0");
  return mr;
}

DieParameters readDie(const SceneReader& in, const Node& node) {
  DieParameters d;  // defaults live in the struct (base/DieParameters.hpp)
  d.radius = in.number(node, "radius", kPositive);
  d.height = in.number(node, "height", kPositive);
  d.nodes_radial = in.integer(node, "nodes_radial", {2, 10000});
  d.nodes_axial = in.integer(node, "nodes_axial", {2, 10000});
  d.material = readMaterial(in, node);
  if (in.has(node, "meshfree")) {
    const Node m = in.child(node, "meshfree");
    auto& mf = d.meshfree;
    mf.basis = in.enumeration(m, "basis", die::Meshfree::LINEAR) == die::Meshfree::QUADRATIC
                   ? MlsBasis::Quadratic
                   : MlsBasis::Linear;
    mf.weight =
        in.enumeration(m, "weight", die::Meshfree::CUBIC_SPLINE) == die::Meshfree::QUARTIC_SPLINE
            ? MlsWeight::QuarticSpline
            : MlsWeight::CubicSpline;
    mf.dilation = in.number(m, "dilation", {1.0, 5.0}, mf.dilation);
    mf.integration = in.enumeration(m, "integration", die::Meshfree::BACKGROUND_CELLS) ==
                             die::Meshfree::STABILIZED_NODAL
                         ? DieIntegration::StabilizedNodal
                         : DieIntegration::BackgroundCells;
    mf.gauss_order = in.integer(m, "gauss_order", {1, 6}, mf.gauss_order);
    mf.volumetric_projection = in.flag(m, "volumetric_projection", mf.volumetric_projection);
    mf.cell_intervals = in.integer(m, "cell_intervals", {1, 4}, mf.cell_intervals);
    mf.nodal_stabilization = in.number(m, "nodal_stabilization", {0, 10}, mf.nodal_stabilization);
    mf.nodal_stabilization_pressure_gain = in.number(m, "nodal_stabilization_pressure_gain",
                                                     {0, 10}, mf.nodal_stabilization_pressure_gain);
    mf.nodal_stabilization_pressure_onset = in.number(
        m, "nodal_stabilization_pressure_onset", {0, 1000}, mf.nodal_stabilization_pressure_onset);
    mf.nodal_stabilization_pressure_scale =
        in.number(m, "nodal_stabilization_pressure_scale", {0.1, 1000},
                  mf.nodal_stabilization_pressure_scale);
  }
  if (in.has(node, "perturbation")) {
    const Node p = in.child(node, "perturbation");
    d.perturbation.fraction = in.number(p, "fraction", {0, 0.45});
    d.perturbation.seed =
        static_cast<unsigned>(in.number(p, "seed", {0, 4294967295.0}, d.perturbation.seed));
  }
  d.boundary_penalty_factor =
      in.number(node, "boundary_penalty_factor", {1, 1e12}, d.boundary_penalty_factor);
  d.container_wall = in.flag(node, "container_wall", d.container_wall);
  d.wall_surface_depth = in.number(node, "wall_surface_depth", {0, d.height}, d.wall_surface_depth);
  d.interface_shift = in.number(node, "interface_shift", {0, 100}, d.interface_shift);
  d.tangent_reuse = in.integer(node, "tangent_reuse", {0, 10}, d.tangent_reuse);
  d.piston = in.flag(node, "piston", d.piston);
  d.strain_increment_limit =
      in.number(node, "strain_increment_limit", {1e-6, 0.1}, d.strain_increment_limit);
  d.strain_increment_cell_mean =
      in.flag(node, "strain_increment_cell_mean", d.strain_increment_cell_mean);
  return d;
}

}  // namespace

DieParameters readDieBlock(const ParsedScene& scene, const std::string& role) {
  const SceneReader in(scene.file);
  return readDie(in, in.body(scene, role, extensionOf(die::Die::descriptor(), "die")));
}

DieParameters readDieBlock(const std::string& scene_file, const std::string& role) {
  return readDieBlock(*readSceneFile(scene_file), role);
}

DieParameters parseDieBlock(const std::string& text, const std::string& source_name,
                            const std::string& role) {
  return readDieBlock(*parseSceneText(text, source_name), role);
}

}  // namespace flexdie
