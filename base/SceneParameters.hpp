// Typed parameters of the coupler's part of a scene, with defaults and ranges: the participants'
// roles and commands, rigid tools, contact pairs, ties, the load, the end, reports, outputs and
// numerics. Filled and validated in one place, protocol/SceneLoader.cpp, from a scene file
// (protobuf text format against proto/scene.proto); solver libraries only ever see these structs.
// Each participant's body has its own parameter struct and reader (e.g. base/SheetParameters.hpp
// and protocol/SheetBlock.cpp). Units: mm, N, MPa. Ranges are stated as [min, max]; the loader
// rejects anything outside with file:line:column.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace flexdie {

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

// ---- coupling ------------------------------------------------------------------------------

// A contact pair: slave points of one surface against master segments of another.
struct ContactPairParameters {
  std::string slave;    // "<role>.<surface>", e.g. "die.top"
  std::string master;   // "<role>.<surface>" or "<rigid tool name>"
  double friction = 0;  // Coulomb mu, [0, 2]
};

// The stand-in "contact": linear springs between the i-th points of two surfaces.
struct LinearTieParameters {
  std::string first;  // "<role>.<surface>"
  std::string second;
  double stiffness = 0;  // [N/mm], (0, inf)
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
  double normal_penalty_factor = 300;      // beta_n relative to the condensed stiffness scale
  double tangential_penalty_factor = 300;  // beta_t relative likewise
  double min_step_fraction = 1e-6;         // r_min below this after a state switch: error
  // A contact penetration above this times the pair's thickness (the smaller positive
  // Surface::thickness of its two surfaces, a sheet's t0): error; none for bulk bodies only.
  double max_penetration_fraction = 0.01;
  double handshake_timeout_s = 30;  // waiting for participants to connect [s]
  double reply_timeout_s = 0;       // waiting for one reply; 0 = wait while the peer lives
  // Equilibrium iterations after each commit (Coupler::iterateEquilibrium): the out-of-balance
  // force of the committed state condensed (the sheet's tangent assembled again, the die's
  // factorisation reused), solved on the interface and applied in full; all undone unless the
  // largest residual norm ends below the committed trial's. 0 = none, the paper's scheme (the
  // correction enters the next increment's right-hand side only); docs/validation-coupled.md,
  // "Equilibrium iterations".
  int equilibrium_iterations = 0;
  // r6 (coupler/OutOfBalanceStepLimit): the next trial limited to r_last sqrt(tol / R_last), R the
  // largest residual norm the last step left, so that the next leaves about tol; 0 = no limit.
  double residual_tolerance = 0;
  // The residual-force correction's divisor r_est (base/ResidualForceCorrection.hpp): the last
  // r_min clamped to [residual_step_fraction_floor, 1].
  double residual_step_fraction_floor = 0.02;
  // A sticking contact point that would reach the friction cone within this fraction of the
  // expected step (r_est) slips from the step's start instead of setting r5; 0 = every onset
  // lands exactly (r5).
  double slip_onset_lookahead = 0;
  // The contact tangent with the geometric term of the contact force (the rotation of a
  // deformable master segment and the sliding of the force's point along it).
  bool contact_geometric_stiffness = false;
};

struct OutputParameters {
  std::string folder;  // default "out/<scene name>"
  bool vtk = false;
  bool plots = false;
  bool coupling_study = false;          // condition estimate of the interface matrix in history.csv
  int checkpoint_every_increments = 0;  // 0: checkpoints at the end and on SIGINT/SIGTERM only
  // A checkpoint at the first increment whose commit comes T s (wall time) or more after the
  // last checkpoint (or the run's start); 0: off.
  double checkpoint_every_seconds = 60;
};

// A participant process: its role and the program the launcher starts for it.
struct ParticipantLaunch {
  std::string role;                  // [a-z0-9_]+, unique in the scene
  std::vector<std::string> command;  // argv as written; empty: {bin}/flexdie-<role>
};

struct SceneParameters {
  std::string name;
  std::string description;
  std::string source_file;  // the scene file it was read from
  std::vector<RigidToolParameters> rigid_tools;
  std::vector<ContactPairParameters> contacts;
  std::vector<LinearTieParameters> ties;
  LoadingParameters loading;
  EndCondition end;
  std::vector<double> reported_heights;
  OutputParameters output;
  NumericsParameters numerics;
  std::vector<ParticipantLaunch> participants;  // in the order of the scene file
};

}  // namespace flexdie
