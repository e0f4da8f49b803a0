// The coupler's increment loop (docs/architecture.md): lockstep over all participants,
//   BeginIncrement -> Condensed (S_i, g_i, geometry) -> interface solve -> InterfaceIncrement
//   -> Limits -> r_min = min(1, limits, r_out) -> Commit -> Committed -> history row,
// until the scene's end condition. From the second increment on, the Condensed comes with the
// last increment's Committed (the Commit, last CorrectionIncrement or Settle carries the next
// trial load), so an increment costs two round trips, not three. The loop drives each
// participant through a ParticipantLink (base/ParticipantLink.hpp), posting to every one before
// it collects from any: a RemoteParticipant over a channel (three processes over ZeroMQ, threads
// of one process) or a LocalParticipant object of this process alike. No wire format here.
#pragma once

#include <Eigen/Dense>
#include <chrono>
#include <csignal>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "base/ParticipantLink.hpp"
#include "base/RunRecord.hpp"
#include "base/SceneParameters.hpp"
#include "base/StateArchive.hpp"
#include "coupler/CheckpointStore.hpp"
#include "coupler/OutOfBalanceMonitor.hpp"
#include "coupler/OutOfBalanceStepLimit.hpp"
#include "coupler/ParaViewCollection.hpp"
#include "coupler/ProgressLine.hpp"
#include "coupler/RMinimumControl.hpp"
#include "coupler/RunStatistics.hpp"

namespace flexdie {

class HistoryWriter;
class InterfaceForceCorrection;
class InterfaceSolveObserver;
class InterfaceSystem;
struct ContactContribution;
struct InterfaceSolution;
class NodeToSegmentContact;

struct CouplerOptions {
  std::string run_id;
  std::string output_folder;  // absolute
  std::string endpoint;       // for the record
  bool progress = false;      // live progress line on stderr
  std::map<std::string, std::string> command_line;
  std::string scene_text;  // the scene file's bytes (each checkpoint keeps them)
  // A restart (docs/protocol.md, "Checkpoint and restart"): the checkpoint to go on from; the
  // participants restore their files of it before the first increment. When it is another run's
  // (restart_run_folder is not output_folder), a branch: history.csv starts with that run's first
  // k rows and the outputs of the reported values it had reached are copied; its files are only
  // read. `restart_changes`: the branch's changed settings, path -> "old -> new" (run.json).
  std::optional<CheckpointManifest> restart;
  std::string restart_run_folder;
  std::map<std::string, std::string> restart_changes;
};

class Coupler {
 public:
  Coupler(SceneParameters scene, CouplerOptions options);
  ~Coupler();

  // One participant per role of the scene, in any order (kept in the scene's); UserError when a
  // role is missing, repeated or not the scene's.
  void setParticipants(std::vector<std::unique_ptr<ParticipantLink>> participants);
  // Shown every interface solve (null: none); it must outlive run().
  void setObserver(InterfaceSolveObserver* observer) { observer_ = observer; }
  // Runs increments to the end condition; returns the number of committed increments.
  long run();
  // Tells every participant the run stops. A non-empty output_tag (a numerical stop: the
  // participants are alive and hold their last committed state) asks each to write that state
  // under the tag first, and enters it in the ParaView collection.
  void abortAll(const std::string& reason, const std::string& output_tag = "") noexcept;
  // What run.json says (also after a failure, with completed = false; protocol/RunRecordWriter).
  RunRecord record(bool completed, const std::string& end_reason) const;

  long increment() const { return increment_; }
  // Asks the loop to stop after the current increment (from a signal handler: async-safe).
  static void requestStop(int signal_number) { stop_signal_ = signal_number; }
  const std::map<std::string, double>& summary() const { return merged_; }
  // The coupler's part of a checkpoint (coupler.state): what the next increments use of the past
  // (the increment, the last r_min, the equilibrium back-off, the last summary, the targets
  // reached, the contact's and the interface forces' states). A coupler made with
  // CouplerOptions::restart of a checkpoint writes that checkpoint's bytes again.
  void saveState(StateWriter& out) const;

 private:
  // The interface part of the residual-force correction added to the blocks' g.
  struct InterfaceMismatch {
    std::vector<Eigen::VectorXd> own_g;  // each participant's own g (empty without contact)
    std::vector<Eigen::VectorXd> added;  // delta_i / r_est added to it
  };
  struct EquilibriumIteration {
    double residual_before = 0;  // the largest residual norm of the committed trial step
    int accepted = 0;            // corrections kept
    bool reverted = false;       // all undone
    std::string diverged;        // a participant could not apply the last one: why
    double seconds = 0;
  };

  void step(bool& ends);
  // This increment's Condensed of every participant: those that came with the last Committed,
  // or asked for now (BeginIncrement).
  std::vector<CondensedSystem> condensedSystems();
  // The trial's interface solve, with the contact states due at r = 0 switched and solved again
  // until they settle; `used`: the ties' and contact's contribution of the solve returned.
  InterfaceSolution solveTrial(const InterfaceSystem& system, const ContactContribution& ties,
                               ContactContribution& used);
  // InterfaceIncrement to every participant, then their Limits into `limits` and `increments`.
  void recoverTrial(const InterfaceSolution& solution, std::vector<LimitCandidate>& limits,
                    std::map<std::string, double>& increments);
  // r_min from every limit (the participants', the contact's, r_out); NumericalBreakdown below
  // numerics.min_step_fraction. `ends`: the run ends with this increment (tag "final").
  StepDecision decide(std::vector<LimitCandidate> limits,
                      const std::map<std::string, double>& increments, bool& ends);
  // `contact_forces`: each participant's contact totals at the committed state (contactForcesOf).
  void postCommit(const std::vector<Eigen::VectorXd>& contact_forces, const StepDecision& decision,
                  bool iterate, const std::optional<IncrementLoad>& next);
  // The participants' committed summaries into merged_ (and their times into the phases).
  void mergeSummaries(const std::vector<CommittedAnswer>& committed);
  // The coupler's own columns of the increment's history row, and the row.
  void recordIncrement(const StepDecision& decision, const EquilibriumIteration* iteration,
                       double increment_seconds, double solve_seconds,
                       const InterfaceSystem& system, const InterfaceSolution& solution);
  // The next increment's Condensed of every participant into ahead_; a participant that could
  // not condense it stops the run here, after the history row.
  void takeNextCondensed(std::vector<CommittedAnswer>& committed);

  // `next` (the run goes on): the last CorrectionIncrement or the Settle carries the next
  // increment's load. Fills `committed` when the last Corrections carried the Committed and no
  // Settle was sent; else the Committed answers follow.
  EquilibriumIteration iterateEquilibrium(const InterfaceSystem& system,
                                          const std::vector<std::string>& output_tags,
                                          const std::optional<IncrementLoad>& next,
                                          std::vector<CommittedAnswer>& committed);
  // `committed`: the Corrections must carry the Committed (answering a CorrectionIncrement
  // with next); they are appended there.
  double collectCorrections(std::vector<CondensedSystem>& blocks, std::string& diverged,
                            std::vector<CommittedAnswer>* committed);
  // The correction's interface solve, committed into the contact and the given forces; the
  // contact's totals after it (contactForcesOf) into `contact_forces`.
  InterfaceSolution solveCorrection(const InterfaceSystem& correction,
                                    const std::vector<Eigen::VectorXd>& own_g,
                                    ContactContribution& used,
                                    std::vector<Eigen::VectorXd>& contact_forces);
  // `last`: no correction follows; the participants answer with their residual norm only (and,
  // when `next` is given, with the Committed and the next increment's Condensed).
  void postCorrections(const std::vector<Eigen::VectorXd>& contact_forces,
                       const InterfaceSolution& solution, bool last,
                       const std::optional<IncrementLoad>& next);
  void postSettle(const InterfaceSystem& system, bool revert,
                  const std::vector<std::string>& output_tags,
                  const std::optional<IncrementLoad>& next);
  // The interface part of the residual-force correction (InterfaceForceCorrection): adds each
  // participant's mismatch delta_i / residual_step_fraction to its g. `record`: keep
  // |delta_i| / |G_i^T f_c,i| for the history.
  InterfaceMismatch addInterfaceMismatch(std::vector<CondensedSystem>& blocks,
                                         double residual_step_fraction, bool record);
  // F_i += r (S_i x_i - own g_i) for every participant (nothing without contact).
  void addGivenForces(const InterfaceSystem& system, const InterfaceSolution& solution,
                      const std::vector<Eigen::VectorXd>& own_g, double r);
  // The contact's total forces of every participant into the InterfaceForceCorrection.
  void takeContactForces(const std::vector<Eigen::VectorXd>& contact_forces);
  // r_est of the next trial (base/ResidualForceCorrection.hpp): last_r_min_ clamped to
  // [numerics.residual_step_fraction_floor, 1].
  double residualStepFraction() const;
  // The trial load of `increment`, with the residual step fraction residualStepFraction().
  IncrementLoad trialLoad(long increment) const;
  std::vector<std::string> peerRoles() const;  // in peers_ order
  // The contact's total forces on each participant's points, in peers_ order (each empty without
  // contact).
  std::vector<Eigen::VectorXd> contactForcesOf(const InterfaceSystem& system) const;
  double paraviewTime() const;
  void checkPenetration() const;  // NumericalBreakdown beyond max_penetration_fraction t0
  // Checkpoint and restart: the file participant i writes at this increment's end ("" when no
  // checkpoint is due), the coupler's own state, and the manifest once every file is written.
  std::string checkpointFile(std::size_t i) const;
  void writeCheckpoint(const std::vector<CommittedAnswer>& committed);
  void restoreState(StateReader& in);
  // A restart: which of this scene's targets the checkpoint had reached (a branch may have moved
  // the unreached ones), whether the run had ended; UserError for a moved target the checkpoint
  // is already past.
  void restoreTargets(const std::vector<Target>& saved);
  // A branch: the outputs of the reported values the checkpoint had reached, copied from the
  // checkpoint's run folder.
  void copyReachedOutputs() const;

  SceneParameters scene_;
  CouplerOptions options_;
  std::vector<std::unique_ptr<ParticipantLink>> peers_;  // in the scene's participant order
  std::vector<CondensedSystem> ahead_;  // the next increment's, sent with the Committed
  InterfaceSolveObserver* observer_ = nullptr;
  std::unique_ptr<HistoryWriter> history_;
  std::unique_ptr<NodeToSegmentContact> contact_;
  std::unique_ptr<InterfaceForceCorrection> interface_forces_;  // with contact only
  std::map<std::string, double> interface_mismatch_;  // per role, at the increment's start
  double last_r_min_ = 1;                             // of the last committed increment
  std::unique_ptr<ParaViewCollection> paraview_;
  std::vector<ParaViewCollection::Entry> restored_paraview_;  // of the checkpoint, a restart
  std::map<std::string, double> merged_;
  OutOfBalanceMonitor out_of_balance_;
  RunStatistics statistics_;
  ProgressLine progress_;
  long increment_ = 0;
  RMinimumControl control_;
  OutOfBalanceStepLimit residual_limit_;  // r6
  CheckpointStore checkpoints_;
  bool checkpoint_due_ = false;  // this increment ends with a checkpoint
  // When the last checkpoint was written (output.checkpoint_every_seconds), or the coupler made.
  std::chrono::steady_clock::time_point last_checkpoint_ = std::chrono::steady_clock::now();
  bool ended_ = false;  // the end condition is reached (a restart from the last one)
  // Equilibrium iteration back-off (Coupler::step).
  static constexpr long kMaxEquilibriumBackoff = 64;
  int failed_iterations_ = 0;  // undone iterations in a row
  long iterate_from_ = 0;      // the next increment that may iterate
  static inline volatile std::sig_atomic_t stop_signal_ = 0;
};

}  // namespace flexdie
