// A participant in another thread or process, reached over a Channel: the ParticipantLink
// (base/ParticipantLink.hpp) of the coupler's loop on the wire protocol (docs/protocol.md). Each
// post sends one message, each collect receives and checks the answer (the Channel checks sizes
// and finiteness against the participant's Hello): an Abort from the participant becomes
// UserError "participant 'ROLE' stopped the run: REASON", an unexpected message a protocol
// error naming the role, the increment and what was expected. Made by ParticipantAdmission.
#pragma once

#include <memory>
#include <string>

#include "base/ParticipantLink.hpp"
#include "protocol/Channel.hpp"

namespace flexdie {

class RemoteParticipant final : public ParticipantLink {
 public:
  // `reply_timeout_s`: the longest wait for an answer (<= 0: as long as the peer lives).
  RemoteParticipant(std::unique_ptr<Channel> channel, std::string role, std::string software,
                    double reply_timeout_s, bool saves_state = false);

  const std::string& role() const override { return role_; }
  const std::string& software() const override { return software_; }
  bool savesState() const override { return saves_state_; }

  void postBegin(const IncrementLoad& load) override;
  CondensedSystem collectCondensed() override;
  void postInterfaceIncrement(long increment, const InterfaceIncrement& answer) override;
  Recovery collectRecovery() override;
  void postCommit(long increment, const CommitOrder& order) override;
  void postCorrection(long increment, const CorrectionIncrement& correction) override;
  void postSettle(long increment, const SettleOrder& order) override;
  CommittedAnswer collectCommitted() override;
  CorrectionAnswer collectCorrection() override;
  void finish(long increment, const std::string& reason) override;
  void abort(long increment, const std::string& reason,
             const std::string& output_tag) noexcept override;
  LinkTraffic traffic() const override;

 private:
  void send(wire::Envelope envelope, long increment);
  // The next message, which must have `body` (`what` names it in the error).
  wire::Envelope expect(wire::Envelope::BodyCase body, const char* what);

  std::unique_ptr<Channel> channel_;
  std::string role_;
  std::string software_;
  double reply_timeout_s_;
  bool saves_state_;              // Hello.saves_state
  long increment_ = 0;            // of the last message sent
  bool committed_asked_ = false;  // the last CorrectionIncrement carried `next`
  bool next_missing_ = false;     // the last Committed lacked the `next` asked for
  bool next_asked_ = false;       // the last Commit or Settle carried `next`
};

}  // namespace flexdie
