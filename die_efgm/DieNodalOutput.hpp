// The die's output at a reported state, per node: <folder>/die_<tag>.csv with the node, its
// reference (r0, z0) and current (r, z) position, the physical displacement u^h(X_I) (not the
// nodal parameter), sigma_rr, sigma_zz, sigma_tt, sigma_rz and the equivalent strain; and on
// request the same fields (with the von Mises stress) in <folder>/die_<tag>.vtp. The stress and
// the equivalent strain are those of the material point of the node's projection cell nearest to
// the node; with nodal integration that is the node's own point, and the stress is the
// recovered one (EfgSolidBody::recoveredStress).
#pragma once

#include <Eigen/Dense>
#include <string>

#include "die_efgm/EfgSolidBody.hpp"

namespace flexdie {

// The fields of the output, one column (or entry) per node.
struct DieNodalFields {
  Eigen::Matrix2Xd reference, current, displacement;
  Eigen::Matrix4Xd stress;  // Voigt (rr, zz, tt, rz) [MPa]
  Eigen::VectorXd equivalent_strain;
};

DieNodalFields dieNodalFields(const EfgSolidBody& body);

// Writes die_<tag>.csv, and die_<tag>.vtp when `vtk`; a file that cannot be written is a
// UserError naming it.
void writeDieNodalOutput(const EfgSolidBody& body, const std::string& folder,
                         const std::string& tag, bool vtk);

}  // namespace flexdie
