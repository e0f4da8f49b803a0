// The contract between a solver and the coupling loop (docs/architecture.md, "The interface
// currency"). A solver library implements CoupledParticipant in plain C++; the protocol library
// (protocol/) moves these structs over the wire, so no solver ever sees ZeroMQ or protobuf.
//
// One increment, static-explicit (paper section 3.3), all rates constant inside it:
//   1. condense(load):  assemble the tangent K and the trial right-hand side f at the committed
//                       state, condense onto the interface DOFs x:  S x = g  (Schur complement).
//   2. recover(dx):     the coupler's answer for the interface DOFs of the *trial* increment;
//                       recover every internal DOF, return the step limits r (value in (0, inf),
//                       1 = the trial increment is admissible as is) and the trial increments of
//                       the reported quantities (e.g. "h", "stroke") so the coupler can land on
//                       reported values (r_out).
//   3. commit(r_min):   advance the state by r_min times the trial increment; return the summary.
//   4. equilibrium iteration (numerics.equilibrium_iterations > 0), after commit:
//      condenseCorrection()  the out-of-balance force R of the current state condensed, S x_c =
//                            g_c, with this increment's S (modified Newton) or a tangent
//                            condensed again at the current state (CorrectionSystem::S);
//      applyCorrection(x_c)  recover the interior and apply the correction in full (the first
//                            one keeps the committed trial's state); then condenseCorrection()
//                            again, ...;
//      revertCorrection()    back to the committed trial's state (the coupler undoes the
//                            whole iteration).
// Units: mm, N, MPa; coordinates (r, z), axisymmetric about z.
#pragma once

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace flexdie {

// An ordered list of interface points that may touch something. Walking along `points`, the
// body's material lies on the right when outward_side = +1, i.e. the outward normal is the
// walking tangent rotated by +90 degrees ((tr, tz) -> (-tz, tr)); outward_side = -1 flips it.
struct Surface {
  std::string name;  // e.g. "bottom", "top"; the coupler refers to it as "<role>.<name>"
  std::vector<int> points;
  int outward_side = +1;
  // The body's reference thickness at this surface [mm] (a sheet's t0), >= 0: the coupler bounds
  // a contact pair's penetration by numerics.max_penetration_fraction of the smaller positive
  // thickness of its two surfaces; 0: a bulk body.
  double thickness = 0;
};

// Interface points in current coordinates and the sparse map G from interface DOF increments to
// point displacement increments: d = G x, with rows 2p (r) and 2p+1 (z) for point p.
struct InterfaceGeometry {
  Eigen::Matrix2Xd points;        // 2 x m, current coordinates [mm]
  Eigen::SparseMatrix<double> G;  // (2 m) x n
  std::vector<Surface> surfaces;
  std::vector<std::string> dof_names;  // n labels, e.g. "node 3 u_r" (diagnostics only)
};

// The trial load of one increment, the same for every participant.
struct IncrementLoad {
  long increment = 0;             // 1-based index of the increment being computed
  double stroke_increment = 0;    // trial piston stroke increment [mm]
  double pressure_increment = 0;  // trial fluid pressure increment [MPa] (pressure-driven scenes)
  double control_increment = 0;   // trial increment of a participant's own control variable
                                  // (e.g. pole rise for a volume/rise-controlled bulge) [mm]
  // The residual-force correction adds R / residual_step_fraction (R: the participant's own
  // out-of-balance force at the committed state) to the trial right-hand side; set by the
  // coupler, in [0.02, 1] (base/ResidualForceCorrection.hpp; the floor 0.02 or the scene's
  // numerics.residual_step_fraction_floor).
  double residual_step_fraction = 1;
};

struct CondensedSystem {
  Eigen::MatrixXd S;             // n x n condensed tangent [N/mm]
  Eigen::VectorXd g;             // n condensed right-hand side of the trial increment [N]
  InterfaceGeometry geometry;    // points at the start of the increment, G, surfaces
  bool symmetric = true;         // S symmetric (CHOLMOD usable when everything else is)
  double assembly_seconds = -1;  // time spent assembling K and f inside condense() (the rest is
                                 // condensation); < 0: not measured (run.json then has only
                                 // the total, "condense")
};

// One step limit r: the fraction of the trial increment at which something just happens.
struct StepLimit {
  double value = 1.0;  // > 0; the coupler takes r_min = min(1, all values)
  std::string kind;    // "r1", "r2", "r3", ... (see docs/protocol.md)
  std::string where;   // human-readable place, e.g. "element 12, layer 3"
  Eigen::Vector2d location = Eigen::Vector2d::Zero();  // (r, z) of that place [mm]
};

struct Recovery {
  std::vector<StepLimit> limits;
  // Trial increments (for r = 1) of reported quantities, e.g. {"h", 0.031}, {"stroke", 0.05}.
  std::map<std::string, double> quantity_increments;
};

// The equilibrium iteration's system S x_c = g: g, and S when the participant condensed a new
// tangent (else the S of this increment's condense() holds).
struct CorrectionSystem {
  Eigen::VectorXd g;                 // n [N]
  std::optional<Eigen::MatrixXd> S;  // a tangent condensed again at the current state; empty:
                                     // the increment's S still holds
  bool symmetric = true;             // of that S
  InterfaceGeometry geometry;        // the current interface points and G
  double residual_norm = 0;          // |R| relative to the external force, as in the summary
};

// Quantities of the committed state for history.csv (stroke, pressure, h, piston_force,
// pole_thickness, ...) and any further diagnostics a participant wants logged.
using Summary = std::map<std::string, double>;

// An output the coupler asks for after a commit (e.g. a profile at a reported bulge height).
class StateWriter;  // base/StateArchive.hpp
class StateReader;

struct OutputRequest {
  std::string tag;     // e.g. "h19.5"
  std::string folder;  // output folder of the run
};

class CoupledParticipant {
 public:
  virtual ~CoupledParticipant() = default;

  virtual InterfaceGeometry interfaceGeometry() const = 0;
  virtual CondensedSystem condense(const IncrementLoad& load) = 0;
  virtual Recovery recover(const Eigen::VectorXd& interface_increment) = 0;
  virtual Summary commit(double r_min) = 0;
  // After commit: the total contact force on each interface point at the committed state
  // (2 m, rows as in G, full 360-degree ring [N]), for the residual-force correction of the next
  // increment. Not called when the scene has no contact.
  virtual void setContactForces(const Eigen::VectorXd& /*point_forces*/) {}
  virtual void writeOutput(const OutputRequest& /*request*/) {}

  // Equilibrium iteration, after commit() and setContactForces(). The default is that of an
  // exactly linear participant: no out-of-balance force, nothing to correct.
  virtual CorrectionSystem condenseCorrection() {
    CorrectionSystem c;
    c.geometry = interfaceGeometry();
    c.g = Eigen::VectorXd::Zero(c.geometry.G.cols());
    return c;
  }
  // Throws NumericalBreakdown when the correction cannot be applied (the iteration diverges);
  // the caller then calls revertCorrection().
  virtual void applyCorrection(const Eigen::VectorXd& /*interface_correction*/) {}
  virtual void revertCorrection() {}
  // The residual norm of condenseCorrection() without the condensation (after the last
  // correction of an iteration).
  virtual double residualNorm() { return condenseCorrection().residual_norm; }
  // The summary of the current state (after the iteration); empty: commit()'s still holds.
  virtual Summary currentSummary() const { return {}; }

  // Checkpoint and restart (docs/protocol.md, "Checkpoint and restart"): everything that
  // determines the participant's future answers, written exactly (base/StateArchive.hpp) between
  // the end of an increment (commit, or the end of its equilibrium iteration) and the next
  // condense(); restoreState() of that stream on a participant built from the same scene gives
  // bitwise the same answers from then on. The default: a participant without checkpoints.
  virtual bool savesState() const { return false; }
  virtual void saveState(StateWriter& /*out*/) const {}
  virtual void restoreState(StateReader& /*in*/) {}
};

}  // namespace flexdie
