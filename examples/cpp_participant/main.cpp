// example-spring-chain: a participant written outside flexdie, against its installed package.
// It is the stand-in of docs/protocol.md ("The stand-in participant (spring chain)"): a chain of
// springs N_j = k (e_j + c e_j^3) along x, node 0 driven by the stroke or fixed, the last
// `interface_nodes` nodes on the interface. Its block in the scene is the spring_chain whose
// role is --role; in the scene, `command: "/path/to/example-spring-chain"` lets
// `flexdie-coupler --launch` start it.
//
// A participant implements the four calls of flexdie::CoupledParticipant (base/
// CoupledParticipant.hpp); flexdie::runParticipantProcess does everything else: the options,
// the scene, the connection, the messages, the errors.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "base/CoupledParticipant.hpp"
#include "base/Error.hpp"
#include "protocol/ParticipantProcess.hpp"
#include "protocol/SpringChainBlock.hpp"

namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

class SpringChain : public flexdie::CoupledParticipant {
 public:
  explicit SpringChain(const flexdie::SpringChainParameters& p)
      : p_(p), u_(VectorXd::Zero(p.nodes)), du_(VectorXd::Zero(p.nodes)) {}

  // Interface points: interface node 0, the midpoint of nodes 0 and 1, node 1, ..., the last
  // interface node, at (X + u, 0). Point p lies between nodes a and b (a = b for a node point).
  flexdie::InterfaceGeometry interfaceGeometry() const override {
    const int nb = p_.interface_nodes, first = p_.nodes - nb, m = 2 * nb - 1;
    flexdie::InterfaceGeometry g;
    g.points.resize(2, m);
    std::vector<Eigen::Triplet<double>> G;  // r row of point p: 0.5 on a and 0.5 on b
    flexdie::Surface end{"end", {}, +1};
    for (int p = 0; p < m; ++p) {
      const int a = first + p / 2, b = first + (p + 1) / 2;
      g.points.col(p) << 0.5 * (position(a) + position(b)), 0.0;
      G.emplace_back(2 * p, a - first, 0.5);
      G.emplace_back(2 * p, b - first, 0.5);  // summed with the first when a = b
      end.points.push_back(p);
    }
    g.G.resize(2 * m, nb);
    g.G.setFromTriplets(G.begin(), G.end());
    g.surfaces.push_back(end);
    for (int i = first; i < p_.nodes; ++i)
      g.dof_names.push_back("node " + std::to_string(i) + " u");
    return g;
  }

  // The tangent K at the committed state, the trial load f = -K[:, 0] du_0, and K condensed onto
  // the interface DOFs B (the last nb nodes) past the internal ones I (nodes 1 .. N-1-nb).
  flexdie::CondensedSystem condense(const flexdie::IncrementLoad& load) override {
    K_ = MatrixXd::Zero(p_.nodes, p_.nodes);
    for (int j = 0; j + 1 < p_.nodes; ++j) {
      const double e = elongation(u_, j);
      const double k = p_.stiffness * (1 + 3 * p_.cubic * e * e);
      K_.block<2, 2>(j, j) += k * (Eigen::Matrix2d() << 1, -1, -1, 1).finished();
    }
    du0_ = p_.driven ? load.stroke_increment : 0.0;
    f_ = -K_.col(0) * du0_;
    const int nb = p_.interface_nodes, ni = p_.nodes - 1 - nb, b = 1 + ni;
    Kii_.compute(K_.block(1, 1, ni, ni));
    flexdie::CondensedSystem c;
    c.S = K_.block(b, b, nb, nb) - K_.block(b, 1, nb, ni) * Kii_.solve(K_.block(1, b, ni, nb));
    c.g = f_.segment(b, nb) - K_.block(b, 1, nb, ni) * Kii_.solve(f_.segment(1, ni));
    c.geometry = interfaceGeometry();
    return c;
  }

  // The interface increment dx from the coupler: the internal increments, and the step limit
  // "r2" of the spring whose elongation increment is largest.
  flexdie::Recovery recover(const VectorXd& dx) override {
    const int nb = p_.interface_nodes, ni = p_.nodes - 1 - nb, b = 1 + ni;
    du_[0] = du0_;
    du_.segment(b, nb) = dx;
    du_.segment(1, ni) = Kii_.solve(f_.segment(1, ni) - K_.block(1, b, ni, nb) * dx);

    flexdie::Recovery r;
    double largest = 0;
    for (int j = 0; j + 1 < p_.nodes; ++j)
      largest = std::max(largest, std::abs(elongation(du_, j)));
    if (largest > 0) {
      int j = 0;  // the lowest spring within 1e-9 of the largest (ties are round-off)
      while (std::abs(elongation(du_, j)) < largest * (1 - 1e-9)) ++j;
      const double mid = 0.5 * (position(j) + position(j + 1));
      r.limits.push_back({p_.elongation_increment_limit / largest, "r2",
                          "spring " + std::to_string(j), Eigen::Vector2d(mid, 0.0)});
    }
    if (p_.driven) r.quantity_increments["stroke"] = du0_;
    return r;
  }

  // The coupler's step fraction r_min of the trial increment; the summary goes to history.csv.
  flexdie::Summary commit(double r_min) override {
    u_ += r_min * du_;
    flexdie::Summary s{{"tip_displacement", u_[p_.nodes - 1]}};
    if (p_.driven) s["stroke"] = u_[0];
    return s;
  }

  // <folder>/<role>_<tag>.csv: node, X, u.
  void writeOutput(const flexdie::OutputRequest& request) override {
    const std::string path = request.folder + "/" + p_.role + "_" + request.tag + ".csv";
    std::FILE* out = std::fopen(path.c_str(), "w");
    if (!out) throw flexdie::UserError("cannot write '" + path + "'");
    std::fprintf(out, "node,x,u\n");
    for (int i = 0; i < p_.nodes; ++i) std::fprintf(out, "%d,%.17g,%.17g\n", i, X(i), u_[i]);
    std::fclose(out);
  }

 private:
  double X(int i) const { return p_.x0 + i * p_.spacing; }
  double position(int i) const { return X(i) + u_[i]; }
  double elongation(const VectorXd& u, int j) const {
    return (u[j + 1] - u[j]) * (p_.spacing > 0 ? 1.0 : -1.0);
  }

  flexdie::SpringChainParameters p_;
  VectorXd u_, du_;  // committed displacements, trial increment
  MatrixXd K_;       // tangent of the increment
  VectorXd f_;       // trial load
  double du0_ = 0;   // trial increment of node 0
  Eigen::LDLT<MatrixXd> Kii_;
};

}  // namespace

int main(int argc, char** argv) {
  return flexdie::runParticipantProcess(
      argc, argv, "example-spring-chain", "",
      [](const flexdie::SceneParameters& scene,
         const std::string& role) -> std::unique_ptr<flexdie::CoupledParticipant> {
        // Its body, [flexdie.stand_in.spring_chain] { ... } in the participant's block.
        return std::make_unique<SpringChain>(
            flexdie::readSpringChainBlock(scene.source_file, role));
      });
}
