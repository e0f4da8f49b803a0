// Typed parameters of a sheet body, with defaults and ranges: filled and validated by
// protocol/SheetBlock.cpp from a participant's `[flexdie.sheet.sheet] { ... }` block (schema
// proto/sheet.proto); the sheet library only ever sees this struct. Units: mm, N, MPa. Ranges are
// stated as [min, max]; the reader rejects anything outside with file:line:column.
#pragma once

#include <variant>
#include <vector>

namespace flexdie {

// Swift isotropic hardening, sigma_y = K (eps0 + epsp)^n (paper eq. 9).
struct SwiftHardeningParameters {
  double K = 0;     // strength coefficient [MPa], (0, inf)
  double n = 0;     // hardening exponent, [0, 1)
  double eps0 = 0;  // pre-strain, (0, 1)
};

// Voce isotropic hardening, sigma_y = sigma0 + Q (1 - exp(-b epsp)).
struct VoceHardeningParameters {
  double sigma0 = 0;  // initial yield stress [MPa], (0, inf)
  double Q = 0;       // saturation stress increase [MPa], [0, inf)
  double b = 0;       // saturation rate, (0, inf)
};

// The hardening law of the scene: exactly one (sheet_fem/HardeningLaw.hpp, makeHardeningLaw).
using HardeningParameters = std::variant<SwiftHardeningParameters, VoceHardeningParameters>;

struct ElastoplasticMaterial {
  double E = 0;     // Young's modulus [MPa], (0, inf)
  double nu = 0.3;  // Poisson's ratio, (-1, 0.5)
  HardeningParameters hardening;
};

enum class FollowerPressureControl {
  None,      // no fluid pressure
  Pressure,  // the pressure grows by the trial pressure increment
  PoleRise,  // the pole rise grows by the trial control increment, the pressure is an unknown
};

struct SheetParameters {
  // A sheet DOF moved in proportion to the trial stroke increment
  // (IncrementLoad::stroke_increment): d u = value_per_stroke * d stroke.
  struct PrescribedDisplacement {
    int node = 0;                 // 0 = pole (r = 0) ... elements = clamp
    int dof = 1;                  // 0 = u_r, 1 = u_z, 2 = director rotation [rad]
    double value_per_stroke = 1;  // [mm/mm] or [rad/mm]
  };

  double blank_radius = 0;   // [mm], (0, inf)
  double thickness = 0;      // initial thickness t0 [mm], (0, blank_radius)
  double mid_surface_z = 0;  // initial z of the mid-surface [mm]
  int elements = 0;          // 2-node elements, uniform, [1, 100000]
  int thickness_points = 5;  // integration points through the thickness, [5, 15]
  ElastoplasticMaterial material;
  bool clamped_edge = true;   // u_r = u_z = rotation = 0 at r = blank_radius
  bool symmetry_axis = true;  // u_r = rotation = 0 at r = 0
  // Follower fluid pressure on the bottom face (pushes the sheet up, +z initially).
  FollowerPressureControl pressure_control = FollowerPressureControl::None;
  // Contact-capable faces, declared as interface surfaces "<role>.bottom" / "<role>.top" with
  // the thickness t0; the reader (protocol/SheetBlock.cpp) sets each when a contact pair names it.
  bool bottom_face_contact = false;
  bool top_face_contact = false;
  // Step-limit values (R-minimum, paper section 3.3).
  double strain_increment_limit = 0.002;      // r2, [1e-6, 0.1]
  double rotation_increment_limit_deg = 0.5;  // r3 [degree], [1e-3, 10]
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

}  // namespace flexdie
