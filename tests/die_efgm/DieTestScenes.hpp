// Scenes and a stand-in coupler shared by the die tests and the die benchmark.
#pragma once

#include "base/CoupledParticipant.hpp"
#include "base/DieParameters.hpp"
#include "base/SceneParameters.hpp"
#include "die_efgm/DieModel.hpp"

namespace flexdie::test {

// A die body and the coupler's part of its scene (the outputs).
struct DieScene : SceneParameters {
  DieParameters die;
};

inline DieModel dieModel(const DieScene& scene) {
  return DieModel(scene.die, scene);
}

// Scene A's die (docs/architecture.md, "Scenes"): r in [0, 50], z in [0, 40], E = 10, nu = 0.49.
inline DieScene sceneADie(int nodes_radial = 24, int nodes_axial = 19) {
  DieScene scene;
  scene.name = "al1060_elastic_die";
  DieParameters die;
  die.radius = 50.0;
  die.height = 40.0;
  die.nodes_radial = nodes_radial;
  die.nodes_axial = nodes_axial;
  die.material = HypoelasticMaterial{10.0, 0.49};
  scene.die = die;
  return scene;
}

// A rigid frictionless plate on the die's top face as the coupler would see it: a penalty of
// `relative_penalty` times the largest diagonal of S on the z displacement of every top point.
// Solves (S + Kp) d = g.
inline Eigen::VectorXd plateAnswer(const CondensedSystem& system, double relative_penalty) {
  Eigen::MatrixXd A = system.S;
  const double k = relative_penalty * system.S.diagonal().maxCoeff();
  for (Eigen::Index i = 1; i < A.rows(); i += 2) A(i, i) += k;
  return A.ldlt().solve(system.g);
}

}  // namespace flexdie::test
