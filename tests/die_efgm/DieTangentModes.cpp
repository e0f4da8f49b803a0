// die_tangent_modes: the lowest eigenpairs of the die's tangent K at a checkpointed state, for
// studying where a run stalls (docs/validation-coupled.md, "The die's corner"). A diagnostic,
// not a test.
//
//   build/bin/die_tangent_modes SCENE [DIE_STATE] [--alpha A] [--held-top S] [--modes N]
//
// SCENE: the run's scene file (its die block); DIE_STATE: a checkpoint's die.state (none: the
// undeformed die). --alpha: the nodal stabilization factor instead of the scene's. --held-top S:
// springs of S times K's mean diagonal on the top face's normal motion (the contact held). Per
// mode: its eigenvalue, the node where it is largest, and the share of |v|^2 within 2.5 node
// spacings of that node (1: a local mode).
#include <Eigen/Dense>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>

#include "base/Error.hpp"
#include "base/StateArchive.hpp"
#include "base/StateFile.hpp"
#include "die_efgm/DieModel.hpp"
#include "protocol/DieBlock.hpp"
#include "protocol/SceneLoader.hpp"

using namespace flexdie;

namespace {

struct Options {
  std::string scene, state;
  double alpha = -1, held_top = 0;
  int modes = 8;
};

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> double {
      if (i + 1 >= argc) throw UserError(a + " needs a value");
      return std::atof(argv[++i]);
    };
    if (a == "--alpha")
      o.alpha = value();
    else if (a == "--held-top")
      o.held_top = value();
    else if (a == "--modes")
      o.modes = int(value());
    else if (o.scene.empty())
      o.scene = a;
    else
      o.state = a;
  }
  if (o.scene.empty())
    throw UserError(
        "usage: die_tangent_modes SCENE [DIE_STATE] [--alpha A] [--held-top S] "
        "[--modes N]");
  return o;
}

// K += S mean(diag K) w w^T per top-face point, w = its normal's row of the interface map.
void holdTopFace(const DieModel& model, double factor, Eigen::MatrixXd& K) {
  const InterfaceGeometry g = model.interfaceGeometry();
  const Eigen::MatrixXd G = Eigen::MatrixXd(model.interfaceMap());
  const double scale = factor * K.diagonal().mean();
  for (const Surface& s : g.surfaces) {
    if (s.name != "top") continue;
    const int m = int(s.points.size());
    for (int k = 0; k < m; ++k) {
      const int a = s.points[std::max(k - 1, 0)], b = s.points[std::min(k + 1, m - 1)];
      const Eigen::Vector2d t = (g.points.col(b) - g.points.col(a)).normalized();
      const int p = s.points[k];
      const Eigen::RowVectorXd w = -t.y() * G.row(2 * p) + t.x() * G.row(2 * p + 1);
      K += scale * w.transpose() * w;
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const Options o = parse(argc, argv);
    const SceneParameters scene = loadScene(o.scene);
    DieParameters die = readDieBlock(o.scene, "die");
    if (o.alpha >= 0) die.meshfree.nodal_stabilization = o.alpha;
    DieModel model(die, scene);
    if (!o.state.empty()) {
      StateReader in(readStateFile(o.state), "die", o.state);
      model.restoreState(in);
    }
    // assembleTangent is the body's own (non-const) cache; this program owns the model.
    auto& body = const_cast<EfgSolidBody&>(model.body());
    Eigen::MatrixXd K = Eigen::MatrixXd(body.assembleTangent(1));
    if (o.held_top > 0) holdTopFace(model, o.held_top, K);
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(0.5 * (K + K.transpose()));
    const NodeCloud& cloud = body.cloud();
    const int n = cloud.size();
    double p_max = 0;
    for (const MaterialPoint& p : body.points()) p_max = std::max(p_max, -p.sigma.trace() / 3);
    const double spacing = die.radius / (die.nodes_radial - 1);
    std::printf("%d DOFs, mean diagonal %.3e, largest mean pressure %.3f MPa\n", 2 * n,
                K.diagonal().mean(), p_max);
    for (int k = 0; k < std::min(o.modes, int(eigen.eigenvalues().size())); ++k) {
      const Eigen::VectorXd v = eigen.eigenvectors().col(k);
      int peak = 0;
      for (int i = 1; i < n; ++i)
        if (v.segment<2>(2 * i).squaredNorm() > v.segment<2>(2 * peak).squaredNorm()) peak = i;
      double near = 0;
      for (int i = 0; i < n; ++i)
        if ((cloud.position(i) - cloud.position(peak)).norm() < 2.5 * spacing)
          near += v.segment<2>(2 * i).squaredNorm();
      std::printf("mode %2d  lambda %+.4e  largest at node %d (r0 %.2f, z0 %.2f)  local %.2f\n", k,
                  eigen.eigenvalues()(k), peak, cloud.position(peak).x(), cloud.position(peak).y(),
                  near);
    }
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "die_tangent_modes: " << e.what() << "\n";
    return 1;
  }
}
