#include "protocol/WireConversion.hpp"

namespace flexdie {

void toWire(const Eigen::MatrixXd& matrix, wire::DenseMatrix& out) {
  out.set_rows(static_cast<unsigned>(matrix.rows()));
  out.set_cols(static_cast<unsigned>(matrix.cols()));
  auto& values = *out.mutable_values();
  values.Clear();
  values.Reserve(static_cast<int>(matrix.size()));
  for (Eigen::Index i = 0; i < matrix.rows(); ++i)
    for (Eigen::Index j = 0; j < matrix.cols(); ++j) values.Add(matrix(i, j));  // row-major
}

Eigen::MatrixXd fromWire(const wire::DenseMatrix& in) {
  Eigen::MatrixXd m(in.rows(), in.cols());
  for (unsigned i = 0; i < in.rows(); ++i)
    for (unsigned j = 0; j < in.cols(); ++j)
      m(i, j) = in.values(static_cast<int>(i * in.cols() + j));
  return m;
}

void toWire(const Eigen::SparseMatrix<double>& matrix, wire::SparseMatrix& out) {
  out.Clear();
  out.set_rows(static_cast<unsigned>(matrix.rows()));
  out.set_cols(static_cast<unsigned>(matrix.cols()));
  for (int k = 0; k < matrix.outerSize(); ++k)
    for (Eigen::SparseMatrix<double>::InnerIterator it(matrix, k); it; ++it) {
      out.add_row_index(static_cast<unsigned>(it.row()));
      out.add_col_index(static_cast<unsigned>(it.col()));
      out.add_values(it.value());
    }
}

Eigen::SparseMatrix<double> fromWire(const wire::SparseMatrix& in) {
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(in.values_size());
  for (int i = 0; i < in.values_size(); ++i)
    triplets.emplace_back(in.row_index(i), in.col_index(i), in.values(i));
  Eigen::SparseMatrix<double> m(in.rows(), in.cols());
  m.setFromTriplets(triplets.begin(), triplets.end());
  return m;
}

void toWire(const Eigen::MatrixXd& S, wire::DenseMatrix& dense, wire::SparseMatrix& sparse) {
  dense.Clear();
  sparse.Clear();
  if (2 * (S.array() != 0.0).count() > S.size())
    toWire(S, dense);
  else
    toWire(Eigen::SparseMatrix<double>(S.sparseView()), sparse);  // drops exact zeros only
}

Eigen::MatrixXd fromWire(const wire::DenseMatrix& dense, const wire::SparseMatrix& sparse) {
  if (sparse.rows() == 0 && sparse.cols() == 0) return fromWire(dense);
  return Eigen::MatrixXd(fromWire(sparse));
}

void toWire(const InterfaceGeometry& geometry, wire::InterfaceGeometry& out) {
  out.Clear();
  for (Eigen::Index p = 0; p < geometry.points.cols(); ++p) {
    out.add_points(geometry.points(0, p));
    out.add_points(geometry.points(1, p));
  }
  toWire(geometry.G, *out.mutable_g());
  for (const auto& s : geometry.surfaces) {
    auto& w = *out.add_surfaces();
    w.set_name(s.name);
    for (int p : s.points) w.add_points(static_cast<unsigned>(p));
    w.set_outward_side(s.outward_side);
    w.set_thickness(s.thickness);
  }
  for (const auto& name : geometry.dof_names) out.add_dof_names(name);
}

InterfaceGeometry fromWire(const wire::InterfaceGeometry& in) {
  InterfaceGeometry g;
  g.points.resize(2, in.points_size() / 2);
  for (int p = 0; p < in.points_size() / 2; ++p) {
    g.points(0, p) = in.points(2 * p);
    g.points(1, p) = in.points(2 * p + 1);
  }
  g.G = fromWire(in.g());
  for (const auto& w : in.surfaces()) {
    Surface s;
    s.name = w.name();
    s.outward_side = w.outward_side();
    s.thickness = w.thickness();
    s.points.assign(w.points().begin(), w.points().end());
    g.surfaces.push_back(std::move(s));
  }
  g.dof_names.assign(in.dof_names().begin(), in.dof_names().end());
  return g;
}

}  // namespace flexdie
