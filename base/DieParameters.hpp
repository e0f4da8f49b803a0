// Typed parameters of a flexible-die body, with defaults and ranges: filled and validated by
// protocol/DieBlock.cpp from a participant's `[flexdie.die.die] { ... }` block (schema
// proto/die.proto); the die library only ever sees this struct. Units: mm, N, MPa. Ranges are
// stated as [min, max]; the reader rejects anything outside with file:line:column.
#pragma once

#include <variant>

namespace flexdie {

// Hypoelastic, updated Lagrangian rate form with the Jaumann rate.
struct HypoelasticMaterial {
  double E = 0;   // [MPa], (0, inf)
  double nu = 0;  // (-1, 0.5)
};

// Two-term Mooney-Rivlin with a volumetric penalty:
// W = C10 (I1bar - 3) + C01 (I2bar - 3) + kappa/2 (J - 1)^2.
struct MooneyRivlinMaterial {
  double C10 = 0;           // [MPa]
  double C01 = 0;           // [MPa]
  double bulk_modulus = 0;  // kappa [MPa], (0, inf)
  // U(J) = kappa/2 (J - 1)^2 (Quadratic) or kappa/4 (J^2 - 1 - 2 ln J) (SimoTaylor).
  enum class Volumetric { Quadratic, SimoTaylor } volumetric = Volumetric::Quadratic;
};

// The die's material law: exactly one (die_efgm/DieMaterialFactory.hpp, makeDieMaterialLaw).
using DieMaterialParameters = std::variant<HypoelasticMaterial, MooneyRivlinMaterial>;

enum class MlsBasis { Linear, Quadratic };
enum class MlsWeight { CubicSpline, QuarticSpline };
enum class DieIntegration { BackgroundCells, StabilizedNodal };

struct MeshfreeParameters {
  MlsBasis basis = MlsBasis::Linear;
  MlsWeight weight = MlsWeight::CubicSpline;
  double dilation = 2.0;  // support radius / local nodal spacing, [1.0, 5.0]
  DieIntegration integration = DieIntegration::BackgroundCells;
  int gauss_order = 3;                   // Gauss points per direction per cell, [1, 6]
  double moment_condition_limit = 1e12;  // stop when cond(A) exceeds this, [1e4, 1e16]
  // Remedy against volumetric locking: the volumetric strain (hypoelastic) or the Jacobian
  // (Mooney-Rivlin, F-bar) is projected onto a constant per background cell (B-bar, mean
  // dilatation). Off only to demonstrate locking.
  bool volumetric_projection = true;
  // Background cells per direction span this many nodal intervals, [1, 4] (the projection
  // domain of the volumetric strain is one cell).
  int cell_intervals = 1;
  // Nodal integration only: the stabilization of the smoothed gradients against the
  // nodal-spacing modes, alpha in c = alpha (G + |p|) (NodalStabilization::modulus),
  // [0, 10]. Background cells ignore it, as nodal integration ignores cell_intervals and
  // DieParameters::strain_increment_cell_mean (each point is its own cell).
  double nodal_stabilization = 1.0;
  // Pressure-adaptive stabilization: alpha(p) = alpha0 + gain clamp((|p| / G - onset) / scale,
  // 0, 1) with alpha0 = nodal_stabilization (NodalStabilization::factor); gain [0, 10], onset
  // [0, 1000], scale [0.1, 1000]. gain 0: alpha = alpha0 at every pressure.
  double nodal_stabilization_pressure_gain = 0.0;
  double nodal_stabilization_pressure_onset = 0.0;
  double nodal_stabilization_pressure_scale = 10.0;
};

struct CloudPerturbation {
  double fraction = 0;  // of the nodal spacing, [0, 0.45]
  unsigned seed = 1;
};

struct DieParameters {
  double radius = 0;     // [mm], (0, inf)
  double height = 0;     // [mm], (0, inf)
  int nodes_radial = 0;  // [2, 10000]
  int nodes_axial = 0;   // [2, 10000]
  DieMaterialParameters material;
  MeshfreeParameters meshfree;
  CloudPerturbation perturbation;
  // Penalty for the essential conditions (eq. 17, alpha term), relative to the die's own
  // stiffness: alpha = factor * M / h per unit boundary area, M = K + 4G/3 the P-wave modulus of
  // the die material, h the nominal nodal spacing (the relative constraint violation is then
  // about 1/factor of the strain), [1, 1e12].
  double boundary_penalty_factor = 1e4;
  bool container_wall = true;  // u_r = 0 at r = radius, frictionless
  // The wall-face nodes less than this depth [mm] below the top corner are interface points
  // ("die.wall", top down), [0, height]; 0: none.
  double wall_surface_depth = 0;
  // Springs D = factor |S_ii| (the last condensed S) on the interface points, added to the
  // factorised tangent and taken off the condensed S again (exact, DieCondensation):
  // they keep it positive definite under the die's pressure, [0, 100]; 0: K itself.
  double interface_shift = 1.0;
  // Increments that reuse the last factorised tangent K' (and its condensed S) before a new one
  // is assembled, [0, 10]; 0: a new tangent every increment (DieModel::condense).
  int tangent_reuse = 0;
  bool piston = true;                     // u_z = stroke at z = 0, frictionless
  bool symmetry_axis = true;              // u_r = 0 at r = 0
  double strain_increment_limit = 0.002;  // r2 of the die
  // r2 from each background cell's volume-mean strain increment (the paper's "for each
  // element") instead of the largest one at any integration point (default, stricter).
  bool strain_increment_cell_mean = false;
};

}  // namespace flexdie
