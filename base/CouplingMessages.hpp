// The coupler's messages to one participant and the participant's answers, in plain C++: the
// protocol's messages (docs/protocol.md, "Messages") without the wire. The coupler's loop sends
// and receives these through a ParticipantLink (base/ParticipantLink.hpp); protocol/ converts
// them to and from proto/coupling.proto. The trial load is IncrementLoad and the answers to it
// and to an InterfaceIncrement are CondensedSystem and Recovery (base/CoupledParticipant.hpp).
#pragma once

#include <Eigen/Dense>
#include <optional>
#include <string>
#include <vector>

#include "base/CoupledParticipant.hpp"
#include "base/StateFile.hpp"

namespace flexdie {

// The coupler's answer of the trial increment (InterfaceIncrement): the participant recovers its
// interior from dx; it does not commit yet.
struct InterfaceIncrement {
  Eigen::VectorXd dx;            // n: interface DOF increments of the trial (r = 1)
  Eigen::VectorXd point_forces;  // 2 m, or empty: contact force increments fc - Kc G x [N]
};

// Commit: advance by r_min times the trial increment. Answered by a CommittedAnswer, or with
// equilibrium_iteration by the first CorrectionAnswer.
struct CommitOrder {
  double r_min = 1;                      // in (0, 1]
  std::string controlling_limit;         // what set r_min, e.g. "r2 (die: node 95)"
  std::vector<std::string> output_tags;  // outputs to write after committing (none when iterating)
  Eigen::VectorXd contact_forces;        // 2 m total contact forces [N]; empty: no contact
  bool equilibrium_iteration = false;
  std::optional<IncrementLoad> next;  // the run goes on: condense increment k + 1 at once
  // Non-empty (only without equilibrium_iteration): write the committed state to this file
  // before condensing `next` (docs/protocol.md, "Checkpoint and restart").
  std::string checkpoint_file;
};

// One equilibrium correction, applied in full. `last`: no correction follows, the answer carries
// the residual norm only (and, with `next`, the Committed of the increment as it stands).
struct CorrectionIncrement {
  Eigen::VectorXd dx;              // n: the interface correction x_c
  Eigen::VectorXd contact_forces;  // 2 m total contact forces after it [N]; empty: no contact
  bool last = false;
  std::optional<IncrementLoad> next;  // only with last
  std::string checkpoint_file;        // only with next: as CommitOrder's, of the corrected state
};

// The end of an equilibrium iteration. Answered by a CommittedAnswer.
struct SettleOrder {
  bool revert = false;             // back to the state right after the Commit
  Eigen::VectorXd contact_forces;  // 2 m total contact forces [N]; empty: no contact
  std::vector<std::string> output_tags;
  std::optional<IncrementLoad> next;
  std::string checkpoint_file;  // as CommitOrder's; replaces a file the last correction wrote
};

// Committed: the summary of the committed state, with the participant's time.* keys, and the
// Condensed of increment k + 1 when the order carried `next`. Without it although asked for, the
// participant could not condense increment k + 1: it stops, and ParticipantLink::
// collectCondensed() throws its reason (after the coupler has written increment k's row).
struct CommittedAnswer {
  Summary summary;
  std::optional<CondensedSystem> next;
  std::optional<StateFileInfo> checkpoint;  // the state file the order asked for, written
};

// Correction: the out-of-balance force of the current state, condensed (g, geometry and a new S
// when the participant sends one). Answering a `last` CorrectionIncrement it carries the residual
// norm only: g and geometry are empty.
struct CorrectionAnswer {
  CorrectionSystem system;
  // Non-empty: the last correction could not be applied (why); the participant is back at its
  // state after the Commit.
  std::string diverged;
  // Answering a `last` CorrectionIncrement with `next`: the Committed of the increment as it
  // stands. Absent then only with `diverged`.
  std::optional<CommittedAnswer> committed;

  bool residualOnly() const { return system.g.size() == 0 && system.geometry.points.cols() == 0; }
};

}  // namespace flexdie
