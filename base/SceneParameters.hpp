// Typed parameters of a scene, with defaults and ranges. Filled and validated in one place,
// protocol/SceneLoader.cpp, from a scene file (protobuf text format against proto/scene.proto);
// solver libraries only ever see these structs. Units: mm, N, MPa. Ranges are stated as
// [min, max]; the loader rejects anything outside with file:line:column.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace flexdie {

// ---- materials ---------------------------------------------------------------------------

// Swift isotropic hardening, sigma_y = K (eps0 + epsp)^n (paper eq. 9).
struct SwiftHardeningParameters {
  double K = 0;     // strength coefficient [MPa], (0, inf)
  double n = 0;     // hardening exponent, [0, 1)
  double eps0 = 0;  // pre-strain, (0, 1)
};

struct ElastoplasticMaterial {
  double E = 0;     // Young's modulus [MPa], (0, inf)
  double nu = 0.3;  // Poisson's ratio, (-1, 0.5)
  SwiftHardeningParameters swift;
};

// Hypoelastic, updated Lagrangian rate form with the Jaumann rate.
struct HypoelasticMaterial {
  double E = 0;     // [MPa], (0, inf)
  double nu = 0;    // (-1, 0.5)
};

// Two-term Mooney-Rivlin with a volumetric penalty:
// W = C10 (I1bar - 3) + C01 (I2bar - 3) + kappa/2 (J - 1)^2.
struct MooneyRivlinMaterial {
  double C10 = 0;            // [MPa]
  double C01 = 0;            // [MPa]
  double bulk_modulus = 0;   // kappa [MPa], (0, inf)
  // U(J) = kappa/2 (J - 1)^2 (Quadratic) or kappa/4 (J^2 - 1 - 2 ln J) (SimoTaylor).
  enum class Volumetric { Quadratic, SimoTaylor } volumetric = Volumetric::Quadratic;
};

// ---- bodies ------------------------------------------------------------------------------

enum class FollowerPressureControl {
  None,        // no fluid pressure
  Pressure,    // the pressure grows by the trial pressure increment
  PoleRise,    // the pole rise grows by the trial control increment, the pressure is an unknown
};

struct SheetParameters {
  // A sheet DOF moved in proportion to the trial stroke increment
  // (IncrementLoad::stroke_increment): d u = value_per_stroke * d stroke.
  struct PrescribedDisplacement {
    int node = 0;                 // 0 = pole (r = 0) ... elements = clamp
    int dof = 1;                  // 0 = u_r, 1 = u_z, 2 = director rotation [rad]
    double value_per_stroke = 1;  // [mm/mm] or [rad/mm]
  };

  double blank_radius = 0;       // [mm], (0, inf)
  double thickness = 0;          // initial thickness t0 [mm], (0, blank_radius)
  double mid_surface_z = 0;      // initial z of the mid-surface [mm]
  int elements = 0;              // 2-node elements, uniform, [1, 100000]
  int thickness_points = 5;      // integration points through the thickness, [5, 15]
  ElastoplasticMaterial material;
  bool clamped_edge = true;      // u_r = u_z = rotation = 0 at r = blank_radius
  bool symmetry_axis = true;     // u_r = rotation = 0 at r = 0
  // Follower fluid pressure on the bottom face (pushes the sheet up, +z initially).
  FollowerPressureControl pressure_control = FollowerPressureControl::None;
  // Contact-capable faces, declared as interface surfaces: "bottom" and/or "top".
  bool bottom_face_contact = false;
  bool top_face_contact = false;
  // Step-limit values (R-minimum, paper section 3.3).
  double strain_increment_limit = 0.002;       // r2, [1e-6, 0.1]
  double rotation_increment_limit_deg = 0.5;   // r3 [degree], [1e-3, 10]
  // r1 is reported as at least this fraction of the trial, [0, 0.1]; 0 (default) is the paper's
  // exact landing on the yield surface. The stress update splits a point that yields inside the
  // step exactly anyway; only the tangent is elastic for the rest of the step.
  double yield_step_floor = 0;
  // Further supports: DOFs driven by the stroke (see PrescribedDisplacement).
  std::vector<PrescribedDisplacement> prescribed;
  // false: the plane-strain limit of the same element (radius -> infinity, unit width, no hoop
  // strain); for verification only (e.g. the rigid-rotation test: a rotation in the meridional
  // plane is no rigid motion of an axisymmetric body, since it changes the radii).
  bool axisymmetric = true;
};

enum class MlsBasis { Linear, Quadratic };
enum class MlsWeight { CubicSpline, QuarticSpline };
enum class DieIntegration { BackgroundCells, StabilizedNodal };

struct MeshfreeParameters {
  MlsBasis basis = MlsBasis::Linear;
  MlsWeight weight = MlsWeight::CubicSpline;
  double dilation = 2.0;                   // support radius / local nodal spacing, [1.0, 5.0]
  DieIntegration integration = DieIntegration::BackgroundCells;
  int gauss_order = 3;                     // Gauss points per direction per cell, [1, 6]
  double moment_condition_limit = 1e12;    // stop when cond(A) exceeds this, [1e4, 1e16]
  // Remedy against volumetric locking: the volumetric strain (hypoelastic) or the Jacobian
  // (Mooney-Rivlin, F-bar) is projected onto a constant per background cell (B-bar, mean
  // dilatation). Off only to demonstrate locking.
  bool volumetric_projection = true;
  // Background cells per direction span this many nodal intervals, [1, 4] (the projection
  // domain of the volumetric strain is one cell).
  int cell_intervals = 1;
  // Nodal integration only: the stabilization of the smoothed gradients against the
  // nodal-spacing modes, alpha in c = alpha (G + |p|) (AxisymmetricEfgBody::stabilizationModulus),
  // [0, 10]. Background cells ignore it, as nodal integration ignores cell_intervals and
  // DieParameters::strain_increment_cell_mean (each point is its own cell).
  double nodal_stabilization = 1.0;
};

struct CloudPerturbation {
  double fraction = 0;   // of the nodal spacing, [0, 0.45]
  unsigned seed = 1;
};

struct DieParameters {
  double radius = 0;          // [mm], (0, inf)
  double height = 0;          // [mm], (0, inf)
  int nodes_radial = 0;       // [2, 10000]
  int nodes_axial = 0;        // [2, 10000]
  std::optional<HypoelasticMaterial> hypoelastic;     // exactly one of the two
  std::optional<MooneyRivlinMaterial> mooney_rivlin;
  MeshfreeParameters meshfree;
  CloudPerturbation perturbation;
  // Penalty for the essential conditions (eq. 17, alpha term), relative to the die's own
  // stiffness: alpha = factor * M / h per unit boundary area, M = K + 4G/3 the P-wave modulus of
  // the die material, h the nominal nodal spacing (the relative constraint violation is then
  // about 1/factor of the strain), [1, 1e12].
  double boundary_penalty_factor = 1e4;
  bool container_wall = true;   // u_r = 0 at r = radius, frictionless
  // The wall-face nodes less than this depth [mm] below the top corner are interface points
  // ("die.wall", top down), [0, height]; 0: none.
  double wall_surface_depth = 0;
  // Springs D = factor |S_ii| (the last condensed S) on the interface points, added to the
  // factorised tangent and taken off the condensed S again (exact, DieModel::condenseTangent):
  // they keep it positive definite under the die's pressure, [0, 100]; 0: K itself.
  double interface_shift = 1.0;
  // Increments that reuse the last factorised tangent K' (and its condensed S) before a new one
  // is assembled, [0, 10]; 0: a new tangent every increment (DieModel::condense).
  int tangent_reuse = 0;
  bool piston = true;           // u_z = stroke at z = 0, frictionless
  bool symmetry_axis = true;    // u_r = 0 at r = 0
  double strain_increment_limit = 0.002;   // r2 of the die
  // r2 from each background cell's volume-mean strain increment (the paper's "for each
  // element") instead of the largest one at any integration point (default, stricter).
  bool strain_increment_cell_mean = false;
};

// ---- rigid tools -------------------------------------------------------------------------

// A piece of an analytic rigid surface: a line segment from `start` to `end`, or a circular arc
// about `centre` with `radius` from angle `start_deg` to `end_deg` (counter-clockwise, degrees
// from +r). Pieces are listed in walking order; outward_side has the convention of
// Surface::outward_side (+1: outward normal = walking tangent turned by +90 degrees).
struct RigidSegment {
  double r0 = 0, z0 = 0, r1 = 0, z1 = 0;
};
struct RigidArc {
  double centre_r = 0, centre_z = 0, radius = 0, start_deg = 0, end_deg = 0;
};
struct RigidToolParameters {
  std::string name;
  struct Piece {
    std::optional<RigidSegment> segment;
    std::optional<RigidArc> arc;
  };
  std::vector<Piece> pieces;
  int outward_side = +1;
};

// ---- stand-in physics (tests/fixtures) ---------------------------------------------------

// A chain of nonlinear springs, force N = k (e + c e^3) for elongation e (docs/protocol.md,
// "Stand-in"). Node 0 is driven (u = stroke) or fixed; the last `interface_nodes` nodes are the
// interface DOFs.
struct SpringChainParameters {
  std::string role;                 // participant role, e.g. "sheet"
  int nodes = 6;                    // [3, 10000]
  double x0 = 0;                    // x of node 0 [mm]
  double spacing = 1;               // (0, inf) [mm]; negative direction with spacing < 0 allowed
  double stiffness = 100;           // k [N/mm], (0, inf)
  double cubic = 0;                 // c [1/mm^2], [0, inf)
  int interface_nodes = 2;          // [1, nodes - 1]
  bool driven = true;               // node 0: u = stroke (true) or fixed (false)
  double elongation_increment_limit = 0.01;  // stand-in limit "r2" [mm], (0, inf)
};

// ---- coupling ------------------------------------------------------------------------------

// A contact pair: slave points of one surface against master segments of another.
struct ContactPairParameters {
  std::string slave;   // "<role>.<surface>", e.g. "die.top"
  std::string master;  // "<role>.<surface>" or "<rigid tool name>"
  double friction = 0; // Coulomb mu, [0, 2]
};

// The stand-in "contact": linear springs between the i-th points of two surfaces.
struct LinearTieParameters {
  std::string first;   // "<role>.<surface>"
  std::string second;
  double stiffness = 0; // [N/mm], (0, inf)
};

enum class LoadControl { Stroke, Pressure, PoleRise };

struct LoadingParameters {
  LoadControl control = LoadControl::Stroke;
  double trial_increment = 0;  // trial increment of the controlled variable, (0, inf)
};

struct EndCondition {
  std::optional<double> bulge_height;  // stop when h reaches it [mm]
  std::optional<double> stroke;        // stop when the stroke reaches it [mm]
  std::optional<long> increments;      // stop after this many increments
  long max_increments = 200000;        // safety stop: a run needing more is an error
};

struct NumericsParameters {
  double normal_penalty_factor = 300;    // beta_n relative to the condensed stiffness scale
  double tangential_penalty_factor = 300; // beta_t relative likewise
  double min_step_fraction = 1e-6;       // r_min below this after a state switch: error
  double max_penetration_fraction = 0.01; // contact penetration above this x the sheet's t0: error
  double handshake_timeout_s = 30;       // waiting for participants to connect [s]
  double reply_timeout_s = 0;            // waiting for one reply; 0 = wait while the peer lives
  // Equilibrium iterations after each commit (Coupler::iterateEquilibrium): the out-of-balance
  // force of the committed state condensed (the sheet's tangent assembled again, the die's
  // factorisation reused), solved on the interface and applied in full; all undone unless the
  // largest residual norm ends below the committed trial's. 0 = none, the paper's scheme (the
  // correction enters the next increment's right-hand side only; docs/validation-coupled.md,
  // "Equilibrium iterations", for why that stays the default).
  int equilibrium_iterations = 0;
};

struct OutputParameters {
  std::string folder;        // default "out/<scene name>"
  bool vtk = false;
  bool plots = false;
  bool coupling_study = false;  // condition estimate of the interface matrix in history.csv
};

// A participant process: which body it runs and, optionally, the executable to launch for it
// (default: flexdie-sheet for the sheet, flexdie-die for the die).
struct ParticipantLaunch {
  std::string role;
  std::vector<std::string> command;  // empty = default executable of the role
};

struct SceneParameters {
  std::string name;
  std::string description;
  std::string source_file;   // the scene file it was read from
  std::optional<SheetParameters> sheet;
  std::optional<DieParameters> die;
  std::vector<RigidToolParameters> rigid_tools;
  std::vector<SpringChainParameters> spring_chains;
  std::vector<ContactPairParameters> contacts;
  std::vector<LinearTieParameters> ties;
  LoadingParameters loading;
  EndCondition end;
  std::vector<double> reported_heights;
  OutputParameters output;
  NumericsParameters numerics;
  std::vector<ParticipantLaunch> participants;  // derived: one per body that is a process
};

}  // namespace flexdie
