// The coupler's handle on one participant, at the level of the protocol's messages
// (docs/protocol.md, "Sequence"). Every exchange is split into post (send the message, or start
// the participant's work) and collect (wait for its answer), so that the coupler posts to every
// participant before it waits for any: the participants compute at the same time.
//
// Per increment k, in this order:
//   postBegin(load of k) -> collectCondensed()   only when k's Condensed did not come ahead
//   postInterfaceIncrement -> collectRecovery()
//   postCommit -> collectCommitted(), or with CommitOrder::equilibrium_iteration
//     collectCorrection(), (postCorrection -> collectCorrection())*, and, unless the last
//     correction's answer carried the Committed and the coupler keeps it, postSettle ->
//     collectCommitted()
// A message that carries `next` (the load of k + 1) is answered with k + 1's Condensed inside
// the Committed; no postBegin follows then. When that Condensed is missing, collectCondensed()
// throws the participant's reason. finish() ends the run, abort() stops it.
//
// Implementations: RemoteParticipant (protocol/, over a Channel to another thread or process)
// and LocalParticipant (coupler/, a CoupledParticipant object of this process on a thread of
// its own). A collect throws UserError "participant 'ROLE' stopped the run: ..." when the
// participant failed (its reason names its role and increment); a remote one throws PeerLost
// when its peer is gone or silent beyond numerics.reply_timeout_s.
#pragma once

#include <string>

#include "base/CouplingMessages.hpp"

namespace flexdie {

// What a link has moved and waited for so far (history.csv, run.json).
struct LinkTraffic {
  double bytes_sent = 0;       // by the coupler
  double bytes_received = 0;   // by the coupler
  double seconds_waiting = 0;  // the coupler's time waiting for the participant's answers [s]
};

class ParticipantLink {
 public:
  virtual ~ParticipantLink() = default;

  virtual const std::string& role() const = 0;
  virtual const std::string& software() const = 0;  // as the participant describes itself
  // It writes checkpoints when an order names a checkpoint_file (docs/protocol.md, "Checkpoint
  // and restart").
  virtual bool savesState() const { return false; }

  // `increment`: the increment k the message belongs to (a `next` load is that of k + 1).
  virtual void postBegin(const IncrementLoad& load) = 0;  // of increment load.increment
  virtual CondensedSystem collectCondensed() = 0;
  virtual void postInterfaceIncrement(long increment, const InterfaceIncrement& answer) = 0;
  virtual Recovery collectRecovery() = 0;
  virtual void postCommit(long increment, const CommitOrder& order) = 0;
  virtual void postCorrection(long increment, const CorrectionIncrement& correction) = 0;
  virtual void postSettle(long increment, const SettleOrder& order) = 0;
  // The answer to a Commit without equilibrium iteration or to a Settle.
  virtual CommittedAnswer collectCommitted() = 0;
  // The answer to a Commit with equilibrium iteration or to a CorrectionIncrement.
  virtual CorrectionAnswer collectCorrection() = 0;

  // The run is over (`increment`: the last committed one).
  virtual void finish(long increment, const std::string& reason) = 0;
  // The run stops. A non-empty output_tag asks for the output of the last committed state under
  // that tag first (a numerical stop). Best effort: never throws.
  virtual void abort(long increment, const std::string& reason,
                     const std::string& output_tag) noexcept = 0;

  virtual LinkTraffic traffic() const = 0;
};

}  // namespace flexdie
