#include "coupler/LocalParticipant.hpp"

#include <cstdio>
#include <utility>

#include "base/Error.hpp"

namespace flexdie {
namespace {
double secondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}
}  // namespace

LocalParticipant::LocalParticipant(std::string role, CoupledParticipant& participant,
                                   std::string output_folder, std::string software)
    : role_(role),
      software_(std::move(software)),
      saves_state_(participant.savesState()),
      responder_(std::move(role), participant, std::move(output_folder),
                 [this] { return participant_waiting_s_; }) {}

void LocalParticipant::post(std::function<void()> job) {
  FLEXDIE_ASSERT(!stopped_, "a message to participant '" + role_ + "' after it stopped");
  participant_waiting_s_ += secondsSince(idle_since_);
  worker_.start([this, job = std::move(job)] {
    job();
    idle_since_ = std::chrono::steady_clock::now();
  });
}

void LocalParticipant::collect() {
  const auto start = std::chrono::steady_clock::now();
  try {
    worker_.wait();
  } catch (...) {
    coupler_waiting_s_ += secondsSince(start);
    stop(std::current_exception());
  }
  coupler_waiting_s_ += secondsSince(start);
}

void LocalParticipant::stop(const std::exception_ptr& failure) {
  stopped_ = true;
  try {
    std::rethrow_exception(failure);
  } catch (const std::exception& e) {
    throw UserError("participant '" + role_ + "' stopped the run: " + responder_.stopReason(e));
  }
}

template <class T>
T LocalParticipant::take(std::optional<T>& slot, const char* what) {
  FLEXDIE_ASSERT(slot, "collecting " + std::string(what) + " from participant '" + role_ +
                           "', which was not asked for it");
  T answer = std::move(*slot);
  slot.reset();
  return answer;
}

void LocalParticipant::postBegin(const IncrementLoad& load) {
  post([this, load] { condensed_ = responder_.condense(load); });
}

// After a Committed without the `next` asked for: the failure of that condensation.
CondensedSystem LocalParticipant::collectCondensed() {
  collect();
  if (next_failure_) stop(std::exchange(next_failure_, nullptr));
  return take(condensed_, "a Condensed");
}

void LocalParticipant::postInterfaceIncrement(long, const InterfaceIncrement& answer) {
  post([this, answer] { recovery_ = responder_.recover(answer); });
}

Recovery LocalParticipant::collectRecovery() {
  collect();
  return take(recovery_, "Limits");
}

void LocalParticipant::postCommit(long, const CommitOrder& order) {
  post([this, order] {
    auto answer = responder_.commit(order);
    if (auto* correction = std::get_if<CorrectionAnswer>(&answer)) {
      correction_ = std::move(*correction);
    } else {
      committed_ = std::move(std::get<CommittedAnswer>(answer));
      next_failure_ = responder_.takeNextFailure();
    }
  });
}

void LocalParticipant::postCorrection(long, const CorrectionIncrement& correction) {
  post([this, correction] { correction_ = responder_.correct(correction); });
}

void LocalParticipant::postSettle(long, const SettleOrder& order) {
  post([this, order] {
    committed_ = responder_.settle(order);
    next_failure_ = responder_.takeNextFailure();
  });
}

CommittedAnswer LocalParticipant::collectCommitted() {
  collect();
  return take(committed_, "a Committed");
}

CorrectionAnswer LocalParticipant::collectCorrection() {
  collect();
  return take(correction_, "a Correction");
}

void LocalParticipant::finish(long, const std::string&) {
  collect();
}

// Waits for work still in hand (the coupler stops while this participant computes), then writes
// the last committed state under the tag, as ParticipantClient does on the coupler's Abort.
void LocalParticipant::abort(long, const std::string&, const std::string& output_tag) noexcept {
  bool failed = false;  // the work in hand failed: there is no committed state to write
  try {
    worker_.wait();
  } catch (...) {
    failed = true;
  }
  const bool write = !stopped_ && !failed && !output_tag.empty();
  stopped_ = true;
  if (!write) return;
  try {
    responder_.writeOutput(output_tag);
  } catch (const std::exception& e) {
    std::fprintf(stderr,
                 "participant '%s': writing the output of the last committed state "
                 "under '%s' failed: %s\n",
                 role_.c_str(), output_tag.c_str(), e.what());
  }
}

}  // namespace flexdie
