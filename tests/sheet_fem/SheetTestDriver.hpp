// Test helpers: scenes of the verification cases and a lone-participant driver loop doing what
// the coupler does for a single participant (condense with n = 0, recover with an empty vector,
// r_min = min(1, limits, r_out), commit(r_min), writeOutput when the controlled quantity lands on
// a reported value).
#pragma once

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>
#include "base/ResidualForceCorrection.hpp"

#include "base/SceneParameters.hpp"
#include "base/SheetParameters.hpp"
#include "sheet_fem/SheetModel.hpp"

namespace flexdie::test {

// A sheet body and the coupler's part of its scene (the load's control, the outputs).
struct SheetScene : SceneParameters {
  SheetParameters sheet;
};

inline SheetModel sheetModel(const SheetScene& scene) {
  return SheetModel(scene.sheet, scene);
}

// Scene A's sheet (docs/architecture.md): Al1060, a = 50, t0 = 1, 33 elements, clamped, symmetry
// axis.
inline SheetScene al1060Scene(FollowerPressureControl control, int elements = 33) {
  SheetScene scene;
  scene.name = "al1060_hydraulic_bulge";
  SheetParameters s;
  s.blank_radius = 50;
  s.thickness = 1.0;
  s.mid_surface_z = 40.5;
  s.elements = elements;
  s.thickness_points = 5;
  s.material.E = 69800;
  s.material.nu = 0.3;
  s.material.hardening = SwiftHardeningParameters{163.0, 0.27, 0.0055};
  s.pressure_control = control;
  scene.sheet = s;
  scene.loading.control =
      control == FollowerPressureControl::PoleRise ? LoadControl::PoleRise : LoadControl::Pressure;
  scene.reported_heights = {10, 19.5, 25, 30};
  return scene;
}

// An elastic clamped plate (yield stress 1e9 MPa: never yields).
inline SheetScene elasticPlateScene(double a, double t, int elements,
                                    FollowerPressureControl control) {
  SheetScene scene = al1060Scene(control, elements);
  scene.name = "clamped_plate";
  scene.sheet.blank_radius = a;
  scene.sheet.thickness = t;
  scene.sheet.mid_surface_z = 0;
  scene.sheet.material.hardening = SwiftHardeningParameters{1e9, 0.0, 0.5};
  return scene;
}

struct DriverRun {
  std::vector<Summary> history;             // one per committed increment
  std::vector<Summary> at_targets;          // the summary when each target was landed on
  std::vector<std::string> limiting_kinds;  // which limit set r_min, per increment
  long increments = 0;
  double seconds = 0;
};

// Drive `model` by the trial load `trial` until `quantity` ("h" or "pressure") has landed on
// every value of `targets` (ascending). With a non-empty folder, writeOutput at each target
// (tag "h" + the shortest decimal of the value).
inline DriverRun driveLone(SheetModel& model, const IncrementLoad& trial,
                           const std::string& quantity, const std::vector<double>& targets,
                           const std::string& folder = "", long max_increments = 200000) {
  DriverRun run;
  const auto start = std::chrono::steady_clock::now();
  Summary current;
  current["h"] = model.poleRise();
  current["pressure"] = model.pressure();
  size_t next = 0;
  double last_r_min = 1;  // the last committed r_min: the residual-force correction's step fraction
  while (next < targets.size()) {
    if (run.increments >= max_increments) throw std::runtime_error("driver: too many increments");
    IncrementLoad load = trial;
    load.increment = run.increments + 1;
    load.residual_step_fraction = residualStepFraction(last_r_min);
    const CondensedSystem cs = model.condense(load);
    if (cs.S.rows() != 0) throw std::runtime_error("driver: expects n = 0");
    const Recovery rec = model.recover(Eigen::VectorXd());
    double r = 1;
    std::string kind = "trial";
    for (const StepLimit& l : rec.limits)
      if (l.value < r) r = l.value, kind = l.kind;
    const double dq = rec.quantity_increments.at(quantity);
    if (!(dq > 0)) throw std::runtime_error("driver: " + quantity + " no longer increases");
    const double r_out = (targets[next] - current[quantity]) / dq;
    bool landed = false;
    if (r_out <= r) r = r_out, kind = "r_out", landed = true;
    current = model.commit(r);
    last_r_min = r;
    run.history.push_back(current);
    run.limiting_kinds.push_back(kind);
    ++run.increments;
    if (landed) {
      current[quantity] = targets[next];  // exactly on it (the coupler does the same)
      run.at_targets.push_back(current);
      if (!folder.empty()) {
        char tag[32];
        std::snprintf(tag, sizeof tag, "%g", targets[next]);
        model.writeOutput({std::string("h") + tag, folder});
      }
      ++next;
    }
  }
  run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return run;
}

}  // namespace flexdie::test
