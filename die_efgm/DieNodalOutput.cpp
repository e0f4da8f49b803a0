#include "die_efgm/DieNodalOutput.hpp"

#include <cmath>
#include <fstream>
#include <vector>

#include "base/Error.hpp"
#include "base/VtkPolyData.hpp"
#include "die_efgm/AxisymmetricVoigt.hpp"

namespace flexdie {

namespace {

// The material point of the node's projection cell nearest to the node (the points of each cell
// listed once).
int nearestPoint(const EfgSolidBody& body, const std::vector<std::vector<int>>& cell_points,
                 int node) {
  const Eigen::Vector2d X = body.cloud().position(node);
  int nearest = -1;
  for (int q : cell_points[size_t(body.cellOfNode(node))])
    if (nearest < 0 ||
        (body.points()[q].X - X).squaredNorm() < (body.points()[nearest].X - X).squaredNorm())
      nearest = q;
  FLEXDIE_ASSERT(nearest >= 0, "die output: no material point in the node's cell");
  return nearest;
}

// sqrt(3/2 s' : s') of a Voigt stress (rr, zz, tt, rz).
double vonMises(const Eigen::Vector4d& s) {
  const double mean = (s(0) + s(1) + s(2)) / 3;
  return std::sqrt(1.5 * ((s(0) - mean) * (s(0) - mean) + (s(1) - mean) * (s(1) - mean) +
                          (s(2) - mean) * (s(2) - mean) + 2 * s(3) * s(3)));
}

void writeCsv(const DieNodalFields& f, const std::string& path) {
  std::ofstream out(path);
  if (!out) throw UserError("die: cannot write " + path);
  out.precision(10);
  out << "node,r0,z0,r,z,u_r,u_z,sigma_rr,sigma_zz,sigma_tt,sigma_rz,equivalent_strain\n";
  for (Eigen::Index node = 0; node < f.reference.cols(); ++node) {
    const Eigen::Vector4d s = f.stress.col(node);
    out << node << ',' << f.reference(0, node) << ',' << f.reference(1, node) << ','
        << f.current(0, node) << ',' << f.current(1, node) << ',' << f.displacement(0, node) << ','
        << f.displacement(1, node) << ',' << s(0) << ',' << s(1) << ',' << s(2) << ',' << s(3)
        << ',' << f.equivalent_strain(node) << '\n';
  }
  if (!out) throw UserError("die: writing " + path + " failed");
}

void writeVtk(const DieNodalFields& f, const std::string& path) {
  Eigen::VectorXd mises(f.stress.cols());
  for (Eigen::Index node = 0; node < f.stress.cols(); ++node)
    mises(node) = vonMises(f.stress.col(node));
  VtkPolyData vtk(f.current, VtkPolyData::Topology::Vertices);
  vtk.addVector("displacement", f.displacement);
  vtk.addScalar("sigma_rr", f.stress.row(0).transpose());
  vtk.addScalar("sigma_zz", f.stress.row(1).transpose());
  vtk.addScalar("sigma_tt", f.stress.row(2).transpose());
  vtk.addScalar("sigma_rz", f.stress.row(3).transpose());
  vtk.addScalar("von_mises", mises);
  vtk.addScalar("equivalent_strain", f.equivalent_strain);
  vtk.write(path);
}

}  // namespace

DieNodalFields dieNodalFields(const EfgSolidBody& body) {
  const NodeCloud& cloud = body.cloud();
  std::vector<std::vector<int>> cell_points(size_t(body.cellsRadial()) * body.cellsAxial());
  for (size_t q = 0; q < body.points().size(); ++q)
    cell_points[body.points()[q].cell].push_back(int(q));
  DieNodalFields f;
  f.reference = cloud.positions();
  f.current.resize(2, cloud.size());
  f.displacement.resize(2, cloud.size());
  f.stress.resize(4, cloud.size());
  f.equivalent_strain.resize(cloud.size());
  for (int node = 0; node < cloud.size(); ++node) {
    const Eigen::Vector2d X = cloud.position(node);
    const Eigen::Vector2d u =
        body.displacementAt(body.shapeFunctions().evaluate(X, false, "die output node"));
    const MaterialPoint& p = body.points()[size_t(nearestPoint(body, cell_points, node))];
    f.current.col(node) = X + u;
    f.displacement.col(node) = u;
    f.stress.col(node) =
        voigt::fromTensor(body.nodalIntegration() ? body.recoveredStress(node).sigma : p.sigma);
    f.equivalent_strain(node) = p.equivalent_strain;
  }
  return f;
}

void writeDieNodalOutput(const EfgSolidBody& body, const std::string& folder,
                         const std::string& tag, bool vtk) {
  const std::string path = folder + "/die_" + tag;
  const DieNodalFields fields = dieNodalFields(body);
  writeCsv(fields, path + ".csv");
  if (vtk) writeVtk(fields, path + ".vtp");
}

}  // namespace flexdie
