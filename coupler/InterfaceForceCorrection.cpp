#include "coupler/InterfaceForceCorrection.hpp"

#include "base/Error.hpp"

namespace flexdie {

InterfaceForceCorrection::InterfaceForceCorrection(std::size_t participants) {
  state_.given.resize(participants);
  state_.contact_forces.resize(participants);
}

void InterfaceForceCorrection::setContactForces(std::size_t i, const Eigen::VectorXd& f) {
  state_.contact_forces[i] = f;
}

InterfaceForceCorrection::Mismatch InterfaceForceCorrection::mismatch(
    std::size_t i, const Eigen::SparseMatrix<double>& G) const {
  Mismatch m;
  m.delta = Eigen::VectorXd::Zero(G.cols());
  const Eigen::VectorXd& f = state_.contact_forces[i];
  if (f.size()) {
    FLEXDIE_ASSERT(f.size() == G.rows(), "contact forces and G of different point counts");
    m.delta = G.transpose() * f;
  }
  const double scale = m.delta.norm();
  const Eigen::VectorXd& given = state_.given[i];
  if (given.size()) {
    FLEXDIE_ASSERT(given.size() == G.cols(), "interface forces and G of different DOF counts");
    m.delta -= given;
  }
  m.relative = scale > 0 ? m.delta.norm() / scale : 0.0;
  return m;
}

void InterfaceForceCorrection::addGiven(std::size_t i, const Eigen::VectorXd& force) {
  Eigen::VectorXd& given = state_.given[i];
  if (given.size() == 0) given = Eigen::VectorXd::Zero(force.size());
  given += force;
}

}  // namespace flexdie
