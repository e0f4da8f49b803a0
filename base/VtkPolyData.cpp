#include "base/VtkPolyData.hpp"

#include <fstream>

#include "base/Error.hpp"

namespace flexdie {

VtkPolyData::VtkPolyData(const Eigen::Matrix2Xd& points, Topology topology)
    : points_(points), topology_(topology) {}

void VtkPolyData::addScalar(const std::string& name, const Eigen::VectorXd& values) {
  FLEXDIE_ASSERT(values.size() == points_.cols(), "VTK array " + name + " has the wrong size");
  arrays_.push_back({name, 1, std::vector<double>(values.data(), values.data() + values.size())});
}

void VtkPolyData::addVector(const std::string& name, const Eigen::Matrix2Xd& values) {
  FLEXDIE_ASSERT(values.cols() == points_.cols(), "VTK array " + name + " has the wrong size");
  Array a{name, 3, {}};
  for (Eigen::Index p = 0; p < values.cols(); ++p)
    a.values.insert(a.values.end(), {values(0, p), values(1, p), 0.0});
  arrays_.push_back(std::move(a));
}

void VtkPolyData::write(const std::string& path) const {
  std::ofstream out(path);
  if (!out) throw UserError("cannot write VTK file '" + path + "'");
  out.precision(10);
  const Eigen::Index n = points_.cols();
  const bool line = topology_ == Topology::Polyline;
  out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\" "
         "byte_order=\"LittleEndian\">\n"
      << "<PolyData>\n<Piece NumberOfPoints=\"" << n << "\" NumberOfVerts=\"" << (line ? 0 : n)
      << "\" NumberOfLines=\"" << (line ? 1 : 0)
      << "\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n";
  out << "<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (Eigen::Index p = 0; p < n; ++p) out << points_(0, p) << ' ' << points_(1, p) << " 0\n";
  out << "</DataArray>\n</Points>\n<PointData>\n";
  for (const auto& a : arrays_) {
    out << "<DataArray type=\"Float64\" Name=\"" << a.name << "\" NumberOfComponents=\""
        << a.components << "\" format=\"ascii\">\n";
    for (double v : a.values) out << v << ' ';
    out << "\n</DataArray>\n";
  }
  out << "</PointData>\n";
  out << (line ? "<Lines>\n" : "<Verts>\n")
      << "<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
  for (Eigen::Index p = 0; p < n; ++p) out << p << ' ';
  out << "\n</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  if (line) {
    out << n;
  } else {
    for (Eigen::Index p = 1; p <= n; ++p) out << p << ' ';
  }
  out << "\n</DataArray>\n"
      << (line ? "</Lines>\n" : "</Verts>\n") << "</Piece>\n</PolyData>\n</VTKFile>\n";
  if (!out) throw UserError("writing VTK file '" + path + "' failed (disk full?)");
}

}  // namespace flexdie
