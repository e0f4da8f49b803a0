// A look at each interface solve of the coupler's loop, the trial's and every equilibrium
// correction's (tests: the partitioned solve against a monolithic one of the same participant
// objects). Called in the coupler's thread while no participant computes.
#pragma once

#include <Eigen/Dense>
#include <vector>

#include "coupler/InterfaceSystem.hpp"

namespace flexdie {

struct InterfaceSolve {
  bool correction = false;  // an equilibrium correction; else the trial
  long increment = 0;
  const InterfaceSystem& system;       // the blocks as solved, g with the interface mismatch
  const ContactContribution& contact;  // ties and contact on the stacked point displacements
  const InterfaceSolution& solution;
  // What the coupler added to each participant's g (InterfaceForceCorrection: delta_i / r_est,
  // in its interface DOFs); empty without contact.
  const std::vector<Eigen::VectorXd>& mismatch;
};

class InterfaceSolveObserver {
 public:
  virtual ~InterfaceSolveObserver() = default;
  // After the solve, before its answers go out: each participant holds the state it condensed
  // the solved system from.
  virtual void solved(const InterfaceSolve& solve) = 0;
  // Once every participant has taken it (answered with its Limits, or its next Correction).
  virtual void answered(const InterfaceSolve& solve) = 0;
};

}  // namespace flexdie
