// Typed parameters of the stand-in spring chain (tests/fixtures/SpringChain.hpp): filled and
// validated by protocol/SpringChainBlock.cpp from a participant's
// `[flexdie.stand_in.spring_chain] { ... }` block (schema proto/spring_chain.proto). Units: mm, N.
#pragma once

#include <string>

namespace flexdie {

// A chain of nonlinear springs, force N = k (e + c e^3) for elongation e (docs/protocol.md,
// "Stand-in"). Node 0 is driven (u = stroke) or fixed; the last `interface_nodes` nodes are the
// interface DOFs.
struct SpringChainParameters {
  std::string role;         // participant role, e.g. "sheet"
  int nodes = 6;            // [3, 10000]
  double x0 = 0;            // x of node 0 [mm]
  double spacing = 1;       // (0, inf) [mm]; negative direction with spacing < 0 allowed
  double stiffness = 100;   // k [N/mm], (0, inf)
  double cubic = 0;         // c [1/mm^2], [0, inf)
  int interface_nodes = 2;  // [1, nodes - 1]
  bool driven = true;       // node 0: u = stroke (true) or fixed (false)
  double elongation_increment_limit = 0.01;  // stand-in limit "r2" [mm], (0, inf)
};

}  // namespace flexdie
