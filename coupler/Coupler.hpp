// The coupler's increment loop (ARCHITECTURE.md): lockstep over all participants,
//   BeginIncrement -> Condensed (S_i, g_i, geometry) -> interface solve -> InterfaceIncrement
//   -> Limits -> r_min = min(1, limits, r_out) -> Commit -> Committed -> history row,
// until the scene's end condition. From the second increment on, the Condensed comes with the
// last increment's Committed (protocol version 3: the Commit, last CorrectionIncrement or Settle
// carries the next trial load), so an increment costs two round trips, not three. Transport-agnostic: it talks to Channels, so the same class
// runs three processes (ZeroMQ ipc/tcp), threads of one process (inproc), or anything else.
#pragma once

#include <Eigen/Dense>
#include <chrono>
#include <csignal>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "base/CoupledParticipant.hpp"
#include "base/SceneParameters.hpp"
#include "coupler/OutOfBalanceMonitor.hpp"
#include "coupler/RMinimumControl.hpp"
#include "protocol/Channel.hpp"

namespace flexdie {

class HistoryWriter;
class InterfaceForceCorrection;
class InterfaceSystem;
struct InterfaceSolution;
class NodeToSegmentContact;
class ParaViewCollection;

struct CouplerOptions {
  std::string run_id;
  std::string output_folder;  // absolute
  std::string endpoint;       // for the record
  bool progress = false;      // live progress line on stderr
  std::map<std::string, std::string> command_line;
};

class Coupler {
 public:
  Coupler(SceneParameters scene, CouplerOptions options);
  ~Coupler();

  // Receives one participant's Hello on its channel, checks role and run id, answers Welcome at
  // once (or Abort, and throws). The run starts when every role of the scene is admitted.
  void admit(std::unique_ptr<Channel> channel);
  bool allAdmitted() const { return missingRoles().empty(); }
  std::vector<std::string> missingRoles() const;
  // admit() for each channel, then checks that every role arrived.
  void handshake(std::vector<std::unique_ptr<Channel>> channels);
  // Runs increments to the end condition; returns the number of committed increments.
  long run();
  // Best effort: tell every participant the run stops, with why.
  // Tells every participant the run stops. A non-empty output_tag (a numerical stop: the
  // participants are alive and hold their last committed state) asks each to write that state
  // under the tag first, and enters it in the ParaView collection.
  void abortAll(const std::string& reason, const std::string& output_tag = "") noexcept;
  // Writes run.json (also after a failure, with completed = false).
  void writeRecord(bool completed, const std::string& end_reason) const;

  long increment() const { return increment_; }
  // Asks the loop to stop after the current increment (from a signal handler: async-safe).
  static void requestStop(int signal_number) { stop_signal_ = signal_number; }
  const std::map<std::string, double>& summary() const { return merged_; }

 private:
  struct Peer {
    std::string role;
    std::unique_ptr<Channel> channel;
    std::map<std::string, double> summary;
    std::map<std::string, double> phases;
    std::string software;
  };
  wire::Envelope expect(Peer& peer, int body, const char* what);
  void step(RMinimumControl& control, bool& ends);
  struct EquilibriumIteration {
    double residual_before = 0;  // the largest residual norm of the committed trial step
    int accepted = 0;            // corrections kept
    bool reverted = false;       // all undone
    std::string diverged;        // a participant could not apply the last one: why
    double seconds = 0;
  };
  // `next` (the run goes on): the last CorrectionIncrement or the Settle carries the next
  // increment's load. Fills `committed` when the last Corrections carried the Committed and no
  // Settle was sent; else the Committed answers follow.
  EquilibriumIteration iterateEquilibrium(const InterfaceSystem& system,
                                          const std::vector<std::string>& output_tags,
                                          const wire::BeginIncrement* next,
                                          std::vector<wire::Committed>& committed);
  // `committed`: the Corrections must carry the Committed (answering a CorrectionIncrement
  // with next); they are appended there.
  double receiveCorrections(std::vector<CondensedSystem>& blocks, std::string& diverged,
                            std::vector<wire::Committed>* committed);
  // `last`: no correction follows; the participants answer with their residual norm only (and,
  // when `next` is given, with the Committed and the next increment's Condensed).
  // `own_g`: the participants' own g_c (without the interface mismatch), for their given forces.
  void sendCorrection(const InterfaceSystem& correction, const std::vector<Eigen::VectorXd>& own_g,
                      bool last, const wire::BeginIncrement* next);
  // The interface part of the residual-force correction (InterfaceForceCorrection): adds each
  // participant's mismatch delta_i / r_est to its g; returns the participants' own g (empty
  // without contact). `record`: keep |delta_i| / |G_i^T f_c,i| for the history.
  std::vector<Eigen::VectorXd> addInterfaceMismatch(std::vector<CondensedSystem>& blocks,
                                                    double r_est, bool record);
  // F_i += r (S_i x_i - own g_i) for every participant (nothing without contact).
  void addGivenForces(const InterfaceSystem& system, const InterfaceSolution& solution,
                      const std::vector<Eigen::VectorXd>& own_g, double r);
  // The contact's total forces of every participant into the InterfaceForceCorrection.
  void takeContactForces(const InterfaceSystem& system);
  // The trial load of every increment, with the residual step fraction of the last committed
  // r_min.
  wire::BeginIncrement trialLoad() const;
  std::vector<std::string> peerRoles() const;  // in peers_ order
  // The contact's total forces on a participant's points (empty without contact).
  Eigen::VectorXd contactForcesOf(const InterfaceSystem& system, std::size_t participant) const;
  void progress(const StepDecision& decision, bool final);
  static constexpr double kCrushedJacobian = 0.25;  // die det F below this: crushed locally
  std::string likelyCause() const;     // a cause for an r_min breakdown, if the state shows one
  std::string committedState() const;  // h, stroke, die J and pressure, residual, penetration
  double paraviewTime() const;
  // The coupler's traffic over all its channels so far (run.json, and per increment).
  struct ChannelTotals {
    double bytes_sent = 0, bytes_received = 0, seconds_waiting = 0;
  };
  ChannelTotals channelTotals() const;
  void checkPenetration() const;       // NumericalBreakdown beyond max_penetration_fraction t0

  SceneParameters scene_;
  CouplerOptions options_;
  std::vector<Peer> peers_;       // in the scene's participant order once all are admitted
  std::vector<CondensedSystem> ahead_;  // the next increment's, sent with the Committed
  std::map<std::string, Peer> admitted_;
  std::unique_ptr<HistoryWriter> history_;
  std::unique_ptr<NodeToSegmentContact> contact_;
  std::unique_ptr<InterfaceForceCorrection> interface_forces_;  // with contact only
  std::map<std::string, double> interface_mismatch_;  // per role, at the increment's start
  double last_r_min_ = 1;  // of the last committed increment
  std::unique_ptr<ParaViewCollection> paraview_;
  std::map<std::string, double> merged_;
  std::map<std::string, long> controlling_counts_;
  OutOfBalanceMonitor out_of_balance_;
  double interface_solve_s_ = 0;
  double equilibrium_s_ = 0;   // iterateEquilibrium, wall time
  double bytes_moved_ = 0;     // bytes sent + received over all channels so far
  double seconds_waited_ = 0;  // time spent waiting for messages so far [s]
  double last_progress_s_ = -1e9;  // when the last progress line was printed (not a terminal)
  long increment_ = 0;
  // Equilibrium iteration back-off (Coupler::step).
  static constexpr long kMaxEquilibriumBackoff = 64;
  int failed_iterations_ = 0;  // undone iterations in a row
  long iterate_from_ = 0;      // the next increment that may iterate
  std::chrono::steady_clock::time_point start_;
  static inline volatile std::sig_atomic_t stop_signal_ = 0;
};

}  // namespace flexdie
