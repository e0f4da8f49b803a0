// Conversions between the plain structs of base/CoupledParticipant.hpp and the wire messages.
#pragma once

#include "base/CoupledParticipant.hpp"
#include "coupling.pb.h"

namespace flexdie {

void toWire(const Eigen::MatrixXd& matrix, wire::DenseMatrix& out);
Eigen::MatrixXd fromWire(const wire::DenseMatrix& in);
void toWire(const Eigen::SparseMatrix<double>& matrix, wire::SparseMatrix& out);
Eigen::SparseMatrix<double> fromWire(const wire::SparseMatrix& in);
// A condensed S on the wire (Condensed, Correction): as triplets in `sparse` when at most half
// of its entries are non-zero (a banded S, e.g. a sheet whose every DOF is an interface DOF),
// else row-major in `dense`; the other one is left empty. Exact either way.
void toWire(const Eigen::MatrixXd& S, wire::DenseMatrix& dense, wire::SparseMatrix& sparse);
// The S of whichever of the two is non-empty; 0 x 0 when both are.
Eigen::MatrixXd fromWire(const wire::DenseMatrix& dense, const wire::SparseMatrix& sparse);
void toWire(const InterfaceGeometry& geometry, wire::InterfaceGeometry& out);
InterfaceGeometry fromWire(const wire::InterfaceGeometry& in);

template <class Repeated>
Eigen::VectorXd toVector(const Repeated& values) {
  Eigen::VectorXd v(values.size());
  for (int i = 0; i < values.size(); ++i) v[i] = values[i];
  return v;
}

template <class Repeated>
void assign(const Eigen::VectorXd& v, Repeated& out) {
  out.Clear();
  out.Reserve(static_cast<int>(v.size()));
  for (Eigen::Index i = 0; i < v.size(); ++i) out.Add(v[i]);
}

}  // namespace flexdie
