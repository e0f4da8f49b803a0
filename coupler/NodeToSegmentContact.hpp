// Node-to-segment penalty contact with Coulomb friction (paper section 3.2, eqs. 11-16), in the
// coupler, on the stacked interface point displacements d = G x of all participants: the search
// (which master point a slave meets, its normal, tangent and gap), the penalties and the contact
// state machine. The force law of a contact point is PenaltyCoulombLaw's.
//
// For a slave point s and its contact point c on a master segment (a, b) at parameter xi (or on
// a rigid tool), with the master's outward normal n and tangent t at c:
//   relative displacement   du_rel = N_c d = d_s - (1 - xi) d_a - xi d_b        (eq. 12, N_c)
//   gap                     g = (x_s - x_c) . n    (g < 0: penetration)
// and the law's force increment fc - E du_rel gives on the points               (eqs. 13-16)
//   Kc = sum N_c^T E N_c  (non-symmetric with slip: UMFPACK),  fc = sum N_c^T fc_c.
// Each pair's length scale, for the tolerance of a touch, is the thickness its surfaces declare
// (the smaller positive Surface::thickness: a sheet's t0), 1 mm between bulk bodies.
// Penalties are relative to the slaves' condensed stiffness, one value per contact pair,
//   beta_t = tangential_penalty_factor * k,  k = median over the pair's slave points of
//   min(k_r, k_z), (k_r, k_z) = the point's two diagonal entries of G S G^T; the smaller is the
//   material's (at a wall or an axis the other holds the essential condition's penalty, some
//   10^4 times stiffer, which would make a wall corner point's contact spring that much stiffer),
// and the normal one per point, beta_n = max(normal_penalty_factor * k, the point's floor). On a
// pair with a thin body (thickness t > 0) a trial whose force increment d lambda_n (per unit
// step, PenaltyCoulombLaw) would leave, over a step of the expected size r_est, a penetration of
// more than kPenaltyBoundShare of the pair's bound phi t (phi = numerics.max_penetration_fraction)
// raises the point's floor and is solved again (as a state change at r = 0 is):
//   r_est max(d lambda_n, 0) / beta_n <= kPenaltyBoundShare phi t,
//   else  beta_n = kPenaltyRaise r_est d lambda_n / (kPenaltyBoundShare phi t).
// In the rate form a step's force increment r d lambda_n leaves a penetration of r d lambda_n /
// beta_n (the gap term closes it in the next step), and d lambda_n tends to the constraint's
// force rate as beta_n grows, so the raise settles. The floor holds while the point is in
// contact (a point whose force grows much faster than its body's stiffness k allows, the die's
// corner pressed into a thin sheet's clamped edge, H2: ~900 N a step on 5.3e5 N/mm, would
// otherwise penetrate 2.2e-3 mm of a 2e-3 mm bound). beta_n may change between and inside
// increments: the force is integrated, not beta_n g, so a new beta_n makes no force jump.
// Normals are smoothed: nodal normals (the mean of the two adjacent segments') interpolated
// along the segment, so a sliding contact point's force turns continuously over a node. The gap
// is still measured from the closest point on the straight segment, g = h (n . n_seg) with h the
// distance along the segment's own normal n_seg, so its rate is along that normal:
//   dg = w . du_rel,  w = (n . n_seg) n_seg  inside a segment,  w = n  at a node (the closest
//   point a segment's end) or on a rigid tool (its exact normal),
// and the tangent is E = beta_n m w^T (+ beta_t t t^T), not symmetric where w differs from n.
// With w = n instead, a slave sliding along a segment whose smoothed normal is tilted by alpha
// from the segment's would close (or open) the gap by sin(alpha) times its slide in the
// linearization, never in the geometry: near the clamped edge of a thin sheet (alpha ~ 14 deg
// between segments kinked by 30 deg) the trial then slides the point instead of pushing it out.
// A slave up to kEndExtension of the end segment's length beyond the master's end projects
// onto that end (the die corner under the clamped sheet edge); beyond that it has no partner.
// State changes (R-minimum r4, r5; docs/architecture.md): a free point that would penetrate limits
// the step where it just touches; an active point whose force would turn tensile limits it where
// the force is zero; a sticking point whose tangential force would leave the friction cone limits
// it where it reaches the cone. A change due at the very start of the increment (r = 0) is made
// at once and the interface system solved again (the participants' S and g do not change inside
// an increment); a point that flips more than twice in one increment is held in contact and
// counted as chatter.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "base/ResidualForceCorrection.hpp"
#include "base/SceneParameters.hpp"
#include "base/StateArchive.hpp"
#include "coupler/InterfaceSystem.hpp"
#include "coupler/PenaltyCoulombLaw.hpp"
#include "coupler/RMinimumControl.hpp"
#include "coupler/RigidToolSurface.hpp"

namespace flexdie {

// A slave point: its force state (the law's, with the trial increment of the last solve), its
// place in the state machine and the geometry of the current increment (start of it).
struct ContactPoint : ContactForceState {
  std::size_t pair = 0;
  int slave_local = 0;                        // the slave's point index in its participant
  Eigen::Index slave = -1;                    // global point index
  bool touching = false;                      // landed on the master by the last step's r4
  int flips = 0;                              // state switches inside the current increment
  bool candidate = false;                     // projects onto the master
  Eigen::Index master_a = -1, master_b = -1;  // global points of the master segment (-1: rigid)
  double xi = 0, gap = 0;
  Eigen::Vector2d normal = Eigen::Vector2d::Zero(), tangent = Eigen::Vector2d::Zero();
  // w: the gap's rate direction, dg = w . du_rel (the gap's linearization; see the header).
  Eigen::Vector2d gap_rate = Eigen::Vector2d::Zero();
  double beta_n_floor = 0;  // the normal penalty a trial raised it to, held while in contact
};

struct ContactStatistics {
  int active = 0, sticking = 0, slipping = 0, resolves = 0, chatter = 0;
  double max_penetration = 0;            // max(-gap) over active points at the increment start [mm]
  std::vector<double> pair_penetration;  // the same per contact pair [mm]
};

// A contact pair's penetration against its bound (Coupler::checkPenetration).
struct PairPenetration {
  std::string slave, master;
  double penetration = 0;  // max(-gap) over the pair's active points at the increment start [mm]
  double thickness = 0;    // the smaller positive Surface::thickness of the two surfaces [mm]
};

class NodeToSegmentContact {
 public:
  // Each pair's length scale (the tolerance of a touch, 1e-9 of it) is the smaller positive
  // Surface::thickness of its two surfaces (a rigid tool has none), 1 mm for bulk bodies only.
  explicit NodeToSegmentContact(const SceneParameters& scene);

  // Start of an increment: project every slave point, set penalties, make touching points active.
  void prepare(const InterfaceSystem& system);
  ContactContribution contribution(const InterfaceSystem& system) const;
  // After a solve with stacked point displacement increments d: trial forces; switches the
  // states due at r = 0 and returns how many switched (the caller solves again if > 0).
  int evaluate(const Eigen::VectorXd& d);
  std::vector<LimitCandidate> limits() const;
  // `residual_step_fraction`: the divisor of the gap term in the next increment
  // (base/ResidualForceCorrection.hpp: the coupler's r_est).
  void commit(double r_min, double residual_step_fraction);
  // Equilibrium iteration (Coupler): the active points re-projected onto the current interface
  // (states and penalties held, a point off its master's end freed); contribution() then
  // carries each one's whole gap (divisor 1), and commitCorrection(d) applies the solved
  // correction d in full.
  void prepareCorrection(const InterfaceSystem& system);
  void commitCorrection(const Eigen::VectorXd& d);
  // The points' states, to return to when the coupler undoes a correction.
  const std::vector<ContactPoint>& state() const { return points_; }
  // Checkpoint and restart: the points' force states and places in the state machine, and the
  // last r_min; restored before the first prepare(), which takes them after setting up (saved
  // before it, the restored state is written again).
  void saveState(StateWriter& out) const;
  void restoreState(StateReader& in);
  void restore(const std::vector<ContactPoint>& points) {
    points_ = points;
    countStates();
  }
  // Total contact forces on every interface point after the commit (2M), full 360-degree ring.
  Eigen::VectorXd pointForces(Eigen::Index points) const;
  const ContactStatistics& statistics() const { return statistics_; }
  // The pairs with a thin body (a positive thickness), with their penetration at the start of
  // this increment; empty before the first prepare().
  std::vector<PairPenetration> penetrations() const;
  std::map<std::string, double> summary() const;
  const std::vector<ContactPoint>& points() const { return points_; }

 private:
  struct Pair {
    ContactPairParameters parameters;
    std::size_t slave_block = 0;
    const Surface* slave = nullptr;
    std::size_t master_block = 0;
    std::vector<int> master_points;  // local indices (deformable master)
    int master_side = 1;
    const RigidToolSurface* tool = nullptr;
    double thickness = 0;     // the smaller positive thickness of the two surfaces; 0: none
    double length_scale = 1;  // thickness, or 1 mm without one
  };
  void setUp(const InterfaceSystem& system);
  void project(const InterfaceSystem& system, const Eigen::Matrix2Xd& x, ContactPoint& c) const;
  void projectOnSegments(const InterfaceSystem& system, const Eigen::Matrix2Xd& x,
                         ContactPoint& c) const;
  void smoothNormal(const InterfaceSystem& system, const Eigen::Matrix2Xd& x,
                    ContactPoint& c) const;
  std::vector<double> pairPenaltyScales(const InterfaceSystem& system) const;
  // After a trial's force increments: raises c's normal penalty where the header's bound does
  // not hold; true if raised (the trial is solved again).
  bool raisePenalty(ContactPoint& c) const;
  const PenaltyCoulombLaw& law(const ContactPoint& c) const { return laws_[c.pair]; }
  void switchState(ContactPoint& c, ContactState to);
  // A point's state change due at r = 0 (Coupler::solveTrial solves again); true if switched.
  bool switchFree(ContactPoint& c);
  bool switchActive(ContactPoint& c);
  std::string describe(const ContactPoint& c) const;
  void relativeMotion(ContactPoint& c, const Eigen::VectorXd& d) const;
  // numerics.contact_geometric_stiffness: the rotation and sliding terms of c's force on its
  // master segment into the triplets of K.
  void addGeometricStiffness(const ContactPoint& c, const Eigen::Matrix2Xd& x,
                             std::vector<Eigen::Triplet<double>>& t) const;
  void forceIncrements(ContactPoint& c) const {
    law(c).forceIncrements(c, c.gap, residualStepFraction());
  }
  void countStates();

  std::vector<ContactPairParameters> pair_parameters_;
  std::vector<PenaltyCoulombLaw> laws_;  // per pair
  std::vector<RigidToolSurface> tools_;
  std::vector<Pair> pairs_;
  std::vector<ContactPoint> points_;
  double normal_factor_, tangential_factor_;
  double max_penetration_fraction_;
  double slip_onset_lookahead_;
  bool geometric_stiffness_;
  bool set_up_ = false;
  std::optional<std::vector<ContactPoint>> restored_;  // restoreState(), until prepare()
  double residual_step_fraction_ = 1;                  // the gap term's divisor, set at each commit
  bool correcting_ = false;  // between prepareCorrection and commitCorrection
  // The gap term is a correction like the participants' out-of-balance forces
  // (base/ResidualForceCorrection.hpp); in the equilibrium iteration it is applied in full.
  double residualStepFraction() const { return correcting_ ? 1.0 : residual_step_fraction_; }
  ContactStatistics statistics_;
};

}  // namespace flexdie
