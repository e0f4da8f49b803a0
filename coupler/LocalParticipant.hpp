// A participant of this process: the ParticipantLink (base/ParticipantLink.hpp) of the coupler's
// loop directly on a CoupledParticipant object, with no channel and no wire format. Each post
// hands the message to ParticipantResponder (the participant's side of the scheme, shared with
// ParticipantClient) on a thread of its own (WorkerThread) and returns at once, so two local
// participants compute at the same time; each collect waits for that work. A failure stops the
// participant as an Abort over a channel would: the collect throws UserError "participant 'ROLE'
// stopped the run: ROLE at increment K: ...". The object must outlive this link.
#pragma once

#include <chrono>
#include <exception>
#include <functional>
#include <optional>
#include <string>

#include "base/ParticipantLink.hpp"
#include "base/ParticipantResponder.hpp"
#include "coupler/WorkerThread.hpp"

namespace flexdie {

class LocalParticipant final : public ParticipantLink {
 public:
  LocalParticipant(std::string role, CoupledParticipant& participant, std::string output_folder,
                   std::string software);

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
  // No bytes; the coupler's time waiting in the collects.
  LinkTraffic traffic() const override { return {0, 0, coupler_waiting_s_}; }

 private:
  // Starts `job` on the worker; the time since the last job ended counts as the participant's
  // waiting for the coupler (time.transport_s).
  void post(std::function<void()> job);
  // Waits for the job; its failure stops the participant.
  void collect();
  [[noreturn]] void stop(const std::exception_ptr& failure);
  // The answer the last job left in `slot`, taken out of it.
  template <class T>
  T take(std::optional<T>& slot, const char* what);

  std::string role_;
  std::string software_;
  bool saves_state_;
  ParticipantResponder responder_;
  bool stopped_ = false;
  double participant_waiting_s_ = 0;
  std::chrono::steady_clock::time_point idle_since_ = std::chrono::steady_clock::now();
  double coupler_waiting_s_ = 0;
  // The answers of the job in hand, and the failure of a `next` condensation it reported.
  std::optional<CondensedSystem> condensed_;
  std::optional<Recovery> recovery_;
  std::optional<CommittedAnswer> committed_;
  std::optional<CorrectionAnswer> correction_;
  std::exception_ptr next_failure_;
  WorkerThread worker_;  // last: its thread ends before the members its jobs use
};

}  // namespace flexdie
