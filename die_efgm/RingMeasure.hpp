// The ring measure of the axisymmetric weak form: a reference area (or length) dA at radius r
// stands for the volume (or area) 2 pi r dA of the full 360-degree ring; plane strain takes unit
// thickness, dA itself.
#pragma once

#include <numbers>

namespace flexdie {

inline double ringVolume(double area, double r, bool axisymmetric) {
  return area * (axisymmetric ? 2.0 * std::numbers::pi * r : 1.0);
}

}  // namespace flexdie
