// Contact state changes on their own, before any coupled run (brief: "verify each on its own"):
// one slave point of stiffness k (S = k I, G = I) against a rigid flat floor z = 0, driven by
// its trial right-hand side g. References are closed forms of this one-point system.
#include "coupler/NodeToSegmentContact.hpp"

#include <gtest/gtest.h>

using namespace flexdie;

namespace {

constexpr double kStiffness = 100.0;  // N/mm

SceneParameters floorScene(double friction) {
  SceneParameters scene;
  RigidToolParameters floor;
  floor.name = "floor";
  RigidToolParameters::Piece piece;
  piece.segment = RigidSegment{-10.0, 0.0, 10.0, 0.0};  // walking +r, outward normal +z
  floor.pieces.push_back(piece);
  floor.outward_side = +1;
  scene.rigid_tools.push_back(floor);
  scene.contacts.push_back({"pt.face", "floor", friction});
  scene.numerics.normal_penalty_factor = 1e4;
  scene.numerics.tangential_penalty_factor = 1e4;
  return scene;
}

// A participant's block whose interface DOFs are its points' displacements (G = I), each point a
// spring of `stiffness` in r and z (S = stiffness I), with trial load `g` (none: zero) and one
// surface through all its points.
CondensedSystem pointsBlock(const Eigen::Matrix2Xd& points, double stiffness, const char* surface,
                            int outward_side, double thickness = 0.0,
                            const Eigen::VectorXd& g = Eigen::VectorXd()) {
  const Eigen::Index n = 2 * points.cols();
  CondensedSystem c;
  c.S = stiffness * Eigen::MatrixXd::Identity(n, n);
  c.g = g.size() ? g : Eigen::VectorXd::Zero(n);
  c.geometry.points = points;
  c.geometry.G.resize(n, n);
  c.geometry.G.setIdentity();
  std::vector<int> all(points.cols());
  for (int i = 0; i < int(all.size()); ++i) all[i] = i;
  c.geometry.surfaces.push_back({surface, all, outward_side, thickness});
  return c;
}

// The one-point participant at `position` with trial load `g`.
InterfaceSystem onePoint(const Eigen::Vector2d& position, const Eigen::Vector2d& g) {
  return InterfaceSystem({"pt"}, {pointsBlock(position, kStiffness, "face", -1, 0.0, g)});
}

struct Step {
  Eigen::VectorXd d;  // trial point displacements
  double r_min = 1;
  std::string limit;
  int resolves = 0;
};

// One increment as the coupler runs it: prepare, solve / switch / re-solve, limits, commit.
Step increment(NodeToSegmentContact& contact, const InterfaceSystem& system) {
  contact.prepare(system);
  Step step;
  for (;;) {
    const InterfaceSolution s = system.solve(contact.contribution(system), "test");
    step.d = s.point_displacements;
    if (contact.evaluate(s.point_displacements) == 0) break;
    ++step.resolves;
  }
  for (const auto& l : contact.limits())
    if (l.value < step.r_min) step.r_min = l.value, step.limit = l.kind + " " + l.where;
  contact.commit(step.r_min, residualStepFraction(step.r_min));
  return step;
}

}  // namespace

// r4, touching: a free point 1 mm above the floor with a trial motion of -2 mm lands exactly on
// it (r = 0.5), then is in contact; the next trial push F = 200 N is carried by the floor up to
// the penalty's share k / (k + beta) = 1e-4 of the motion.
TEST(NodeToSegmentContact, AFreePointLandsExactlyOnTheToolThenIsCarried) {
  NodeToSegmentContact contact(floorScene(0.0));
  Eigen::Vector2d x(3.0, 1.0);
  const Eigen::Vector2d g(0.0, -2.0 * kStiffness);
  Step s = increment(contact, onePoint(x, g));
  EXPECT_NEAR(s.r_min, 0.5, 1e-14);
  EXPECT_EQ(s.limit.rfind("r4", 0), 0u) << s.limit;
  x += s.r_min * s.d;
  EXPECT_NEAR(x.y(), 0.0, 1e-14);
  s = increment(contact, onePoint(x, g));
  EXPECT_EQ(contact.statistics().active, 1);
  const double beta = 1e4 * kStiffness;
  EXPECT_NEAR(s.d.y(), -2.0 * kStiffness / (kStiffness + beta), 1e-15);
  EXPECT_NEAR(contact.points()[0].lambda_n, 2.0 * kStiffness * beta / (kStiffness + beta), 1e-9);
  // The force the participant would receive balances its load: S d = g + f.
  const Eigen::VectorXd f = contact.pointForces(1);
  EXPECT_NEAR(kStiffness * s.d.y(), g.y() + f[1], 1e-9);
}

// r4, separating: a point pressed with lambda_n = N (penetration N / beta) and then pulled up
// by a trial of P = 2 N lets go exactly where its force vanishes and is free afterwards. With
// the penetration correction f_c = N in the same increment: dz = (P + N) / (k + beta),
// d(lambda_n) = N - beta dz, so
//   r = N / (beta (P + N) / (k + beta) - N) = (k + beta) / (2 beta - k).
TEST(NodeToSegmentContact, ACompressedPointSeparatesWhereItsForceVanishes) {
  NodeToSegmentContact contact(floorScene(0.0));
  Eigen::Vector2d x(3.0, 0.0);
  Step s = increment(contact, onePoint(x, {0.0, -100.0}));  // press: lambda_n -> ~100 N
  x += s.r_min * s.d;
  const double N = contact.points()[0].lambda_n;
  EXPECT_NEAR(N, 100.0, 0.02);
  s = increment(contact, onePoint(x, {0.0, 2.0 * N}));
  const double beta = 1e4 * kStiffness;
  EXPECT_NEAR(s.r_min, (kStiffness + beta) / (2 * beta - kStiffness), 1e-12) << s.limit;
  EXPECT_EQ(s.limit.rfind("r4", 0), 0u) << s.limit;
  EXPECT_EQ(contact.statistics().active, 0);
  EXPECT_EQ(contact.points()[0].lambda_n, 0.0);
}

// Zero-length increments never happen: a touching point with no force that is pulled away is
// released at r = 0 and the increment re-solved, so the free motion is taken whole.
TEST(NodeToSegmentContact, AZeroForcePointPulledAwayIsReleasedNotAZeroStep) {
  NodeToSegmentContact contact(floorScene(0.0));
  const Step s = increment(contact, onePoint({3.0, 0.0}, {0.0, 50.0}));
  EXPECT_EQ(s.resolves, 1);
  EXPECT_DOUBLE_EQ(s.r_min, 1.0);
  EXPECT_NEAR(s.d.y(), 0.5, 1e-14);
  EXPECT_EQ(contact.statistics().active, 0);
}

// Nor for a point about to touch: 1e-4 mm above the floor with a trial motion of -2 mm it would
// touch at r = 5e-5 (below kImmediateTouchFraction = 1e-3), so it is brought into contact at once
// and the increment re-solved: the whole trial is taken, and the penalty carries the push, with
// the gap term of eq. (13) closing the 1e-4 mm: dz = (g - beta gap) / (k + beta) (gapScale 1 in
// the first increment).
TEST(NodeToSegmentContact, APointAboutToTouchIsInContactAtOnceNotAZeroStep) {
  NodeToSegmentContact contact(floorScene(0.0));
  const double gap = 1e-4;
  const Step s = increment(contact, onePoint({3.0, gap}, {0.0, -2.0 * kStiffness}));
  EXPECT_EQ(s.resolves, 1);
  EXPECT_DOUBLE_EQ(s.r_min, 1.0) << s.limit;
  EXPECT_EQ(contact.statistics().active, 1);
  const double beta = 1e4 * kStiffness;
  EXPECT_NEAR(s.d.y(), (-2.0 * kStiffness - beta * gap) / (kStiffness + beta), 1e-15);
}

// r5, stick to slip: pressed with N ~ 100 N, mu = 0.2, a tangential trial load of T = 50 N
// reaches the cone |lambda_t| = mu lambda_n near r = 0.4: exactly, with beta_t = beta_n = beta,
// d(lambda_t) = -T beta / (k + beta) and d(lambda_n) = N k / (k + beta) (penetration correction),
// r = mu N / (T beta / (k + beta) - mu N k / (k + beta)). The point then slips with the friction
// force -mu lambda_n t, and the contact matrix is non-symmetric (UMFPACK path).
TEST(NodeToSegmentContact, AStickingPointSlipsExactlyOnTheFrictionCone) {
  NodeToSegmentContact contact(floorScene(0.2));
  Eigen::Vector2d x(3.0, 0.0);
  Step s = increment(contact, onePoint(x, {0.0, -100.0}));
  x += s.r_min * s.d;
  const double N = contact.points()[0].lambda_n;
  s = increment(contact, onePoint(x, {50.0, 0.0}));
  EXPECT_EQ(s.limit.rfind("r5", 0), 0u) << s.limit;
  const double beta = 1e4 * kStiffness, kb = kStiffness + beta;
  EXPECT_NEAR(s.r_min, 0.2 * N / (50.0 * beta / kb - 0.2 * N * kStiffness / kb), 1e-12);
  EXPECT_EQ(contact.points()[0].state, ContactState::Slip);
  EXPECT_NEAR(contact.points()[0].lambda_t, -0.2 * contact.points()[0].lambda_n, 1e-12);
  x += s.r_min * s.d;
  const InterfaceSystem next = onePoint(x, {50.0, 0.0});
  contact.prepare(next);
  EXPECT_FALSE(contact.contribution(next).symmetric);
  // Sliding on: the friction force stays on the cone, opposing the motion.
  s = increment(contact, next);
  EXPECT_GT(s.d.x(), 0.0);
  EXPECT_NEAR(contact.points()[0].lambda_t, -0.2 * contact.points()[0].lambda_n, 1e-9);
}

// numerics.slip_onset_lookahead L: the same onset at r5 ~ 0.39 after a whole step (r_est = 1)
// slips from the step's start when r5 < L r_est (L = 0.5: solved again with the slip law, no r5
// limit, the whole trial taken with the friction force on the cone), and is landed on exactly
// when it is not (L = 0.3: r5 as with L = 0).
TEST(NodeToSegmentContact, ASlipOnsetWithinTheLookaheadSlipsFromTheStepsStart) {
  for (const double lookahead : {0.5, 0.3}) {
    SceneParameters scene = floorScene(0.2);
    scene.numerics.slip_onset_lookahead = lookahead;
    NodeToSegmentContact contact(scene);
    Eigen::Vector2d x(3.0, 0.0);
    Step s = increment(contact, onePoint(x, {0.0, -100.0}));
    ASSERT_EQ(s.r_min, 1.0);  // r_est of the next step: 1
    x += s.r_min * s.d;
    const double N = contact.points()[0].lambda_n;
    const double beta = 1e4 * kStiffness, kb = kStiffness + beta;
    const double r5 = 0.2 * N / (50.0 * beta / kb - 0.2 * N * kStiffness / kb);
    ASSERT_GT(r5, 0.3);
    ASSERT_LT(r5, 0.5);
    s = increment(contact, onePoint(x, {50.0, 0.0}));
    EXPECT_EQ(contact.points()[0].state, ContactState::Slip);
    EXPECT_NEAR(contact.points()[0].lambda_t, -0.2 * contact.points()[0].lambda_n, 1e-12 * N);
    if (lookahead > r5) {
      EXPECT_EQ(s.resolves, 1);
      EXPECT_EQ(s.r_min, 1.0) << s.limit;
      EXPECT_GT(s.d.x(), 0.0);  // sliding over the whole step
    } else {
      EXPECT_EQ(s.limit.rfind("r5", 0), 0u) << s.limit;
      EXPECT_NEAR(s.r_min, r5, 1e-12);
    }
  }
}

// A new contact (no force yet) whose first trial leaves the friction cone at once slips at
// r = 0: the state is switched and the system solved again, never a zero-length r5 step (scene B
// stopped with r5 = 0 at such a point). Then the friction force lies on the cone and opposes the
// motion: lambda_t = -mu lambda_n to round-off.
TEST(NodeToSegmentContact, ANewContactOutsideTheConeSlipsAtOnceNotAZeroStep) {
  NodeToSegmentContact contact(floorScene(0.2));
  const Step s = increment(contact, onePoint({3.0, 0.0}, {50.0, -100.0}));
  EXPECT_EQ(s.resolves, 1);
  EXPECT_EQ(s.limit.rfind("r5", 0), std::string::npos) << s.limit;
  EXPECT_GT(s.r_min, 0.5);
  EXPECT_EQ(contact.points()[0].state, ContactState::Slip);
  EXPECT_GT(contact.points()[0].lambda_n, 0.0);
  EXPECT_NEAR(contact.points()[0].lambda_t, -0.2 * contact.points()[0].lambda_n,
              1e-12 * contact.points()[0].lambda_n);
  EXPECT_GT(s.d.x(), 0.0);
}

// A slave beyond the end of a deformable master surface has no partner (no false normal from
// the end node's segment), while one above the master's span is a candidate with the segment's
// normal. Master: "sheet.bottom" from (0, 0) to (10, 0), outward normal -z (outward_side -1).
TEST(NodeToSegmentContact, ASlaveBeyondTheMastersEndHasNoPartner) {
  SceneParameters scene;
  scene.contacts.push_back({"die.top", "sheet.bottom", 0.0});
  const CondensedSystem sheet = pointsBlock(
      (Eigen::Matrix2Xd(2, 2) << 0.0, 10.0, 0.0, 0.0).finished(), kStiffness, "bottom", -1);
  // Inside; 0.5 % of the segment beyond the end (within the 5 % extension: projects onto the
  // end node, as the die's corner under a clamped sheet edge); 10 % beyond (no partner).
  const CondensedSystem die =
      pointsBlock((Eigen::Matrix2Xd(2, 3) << 5.0, 10.05, 11.0, -0.1, -0.02, -0.02).finished(),
                  kStiffness, "top", +1);
  const InterfaceSystem system({"sheet", "die"}, {sheet, die});
  NodeToSegmentContact contact(scene);
  contact.prepare(system);
  ASSERT_EQ(contact.points().size(), 3u);
  EXPECT_TRUE(contact.points()[0].candidate);
  EXPECT_NEAR(contact.points()[0].gap, 0.1, 1e-14);
  EXPECT_NEAR(contact.points()[0].normal.y(), -1.0, 1e-14);
  EXPECT_TRUE(contact.points()[1].candidate);
  EXPECT_EQ(contact.points()[1].xi, 1.0);
  EXPECT_NEAR(contact.points()[1].gap, 0.02, 1e-14);
  EXPECT_FALSE(contact.points()[2].candidate);
}

namespace {

// A die point (stiffness ks, G = I) under the middle of a two-point sheet bottom face (0, 0) to
// (10, 0), outward normal -z, each sheet point of stiffness km: the contact point at xi = 0.5
// moves by lambda / (2 km) under a normal force lambda. `die_g`: the die point's trial load.
// The same under a two-point sheet bottom face from xa to xb.
InterfaceSystem dieUnderSegment(const Eigen::Vector2d& xa, const Eigen::Vector2d& xb, double t0,
                                double ks, double km, const Eigen::Vector2d& die_point,
                                const Eigen::Vector2d& die_g) {
  Eigen::Matrix2Xd sheet_points(2, 2);
  sheet_points << xa, xb;
  return InterfaceSystem({"sheet", "die"}, {pointsBlock(sheet_points, km, "bottom", -1, t0),
                                            pointsBlock(die_point, ks, "top", +1, 0.0, die_g)});
}

InterfaceSystem dieUnderSheet(double t0, double ks, double km, const Eigen::Vector2d& die_point,
                              const Eigen::Vector2d& die_g) {
  return dieUnderSegment({0.0, 0.0}, {10.0, 0.0}, t0, ks, km, die_point, die_g);
}

}  // namespace

// The penetration bound of a pair comes from the thickness its surfaces declare: the smaller
// positive one (a sheet's t0 against a bulk die's 0), none for bulk bodies only. A die point
// 0.02 mm inside the sheet's bottom face is active at once with that penetration.
TEST(NodeToSegmentContact, APairsPenetrationBoundIsTheThinnerBodysThickness) {
  SceneParameters scene;
  scene.contacts.push_back({"die.top", "sheet.bottom", 0.0});
  for (const double t0 : {0.0, 0.5}) {
    NodeToSegmentContact contact(scene);
    contact.prepare(dieUnderSheet(t0, kStiffness, kStiffness, {5.0, 0.02}, {0.0, 0.0}));
    ASSERT_EQ(contact.points().size(), 1u);
    EXPECT_NE(contact.points()[0].state, ContactState::Free);
    EXPECT_NEAR(contact.statistics().max_penetration, 0.02, 1e-14);
    const auto bounds = contact.penetrations();
    if (t0 == 0.0) {
      EXPECT_TRUE(bounds.empty());
      continue;
    }
    ASSERT_EQ(bounds.size(), 1u);
    EXPECT_EQ(bounds[0].slave, "die.top");
    EXPECT_EQ(bounds[0].master, "sheet.bottom");
    EXPECT_EQ(bounds[0].thickness, 0.5);
    EXPECT_NEAR(bounds[0].penetration, 0.02, 1e-14);
  }
}

// The same for a rigid tool: a point past the floor's end (x = 12 > 10) has no partner, so a
// point rising beside the tool is not pulled onto its end.
TEST(NodeToSegmentContact, ASlaveBeyondARigidToolsEndHasNoPartner) {
  NodeToSegmentContact contact(floorScene(0.0));
  contact.prepare(onePoint({12.0, -0.5}, {0.0, 0.0}));
  EXPECT_FALSE(contact.points()[0].candidate);
  contact.prepare(onePoint({9.0, -0.5}, {0.0, 0.0}));
  EXPECT_TRUE(contact.points()[0].candidate);
  EXPECT_NEAR(contact.points()[0].gap, -0.5, 1e-14);
}

// Equilibrium correction (Coupler::iterateEquilibrium) of a pressed point: after a trial push
// P from the floor's surface the point penetrates by g = -P / (k + beta) and is in balance,
// k z = -P + lambda. Its correction has no participant residual, only the gap term beta |g|:
// (k + beta) x = beta P / (k + beta), so the penetration shrinks by k / (k + beta), the force
// grows by beta (-(x + g)) = beta k P / (k + beta)^2, and the point stays in balance.
TEST(NodeToSegmentContact, ACorrectionClosesThePenetrationAndKeepsTheBalance) {
  NodeToSegmentContact contact(floorScene(0.0));
  const double P = 100.0, k = kStiffness, beta = 1e4 * kStiffness;
  Eigen::Vector2d x(3.0, 0.0);
  const Step s = increment(contact, onePoint(x, {0.0, -P}));
  ASSERT_EQ(s.r_min, 1.0);
  x += s.d;
  const double gap = -P / (k + beta), lambda = beta * P / (k + beta);
  EXPECT_NEAR(x.y(), gap, 1e-15);
  EXPECT_NEAR(contact.points()[0].lambda_n, lambda, 1e-9);

  const InterfaceSystem correction = onePoint(x, {0.0, 0.0});  // the point's own residual: none
  contact.prepareCorrection(correction);
  const InterfaceSolution c = correction.solve(contact.contribution(correction), "test");
  contact.commitCorrection(c.point_displacements);
  EXPECT_NEAR(c.point_displacements[1], beta * P / ((k + beta) * (k + beta)), 1e-15);
  const double z = x.y() + c.point_displacements[1];
  EXPECT_NEAR(z, gap * k / (k + beta), 1e-18);
  const double lambda1 = contact.points()[0].lambda_n;
  EXPECT_NEAR(lambda1, lambda + beta * k * P / ((k + beta) * (k + beta)), 1e-9);
  EXPECT_NEAR(k * z, -P + lambda1, 1e-9);  // still in balance
  EXPECT_EQ(contact.statistics().active, 1);
}

// The normal penalty's floor on a thin pair (NodeToSegmentContact.hpp): two springs and a
// penalty in series. A die point of stiffness ks touching the sheet's face (gap 0) is pushed by
// F; the sheet's contact point (between two points of stiffness km) has stiffness 2 km. With
// penalty beta the trial force is lambda(beta) = F / (1 + ks / beta + ks / (2 km)) and the
// penetration lambda / beta. The stiffness rule gives beta0 = 300 ks = 3e4 N/mm, whose
// penetration 3.3e-3 mm exceeds the bound's share 0.25 * 0.01 * t0 = 5e-4 mm (t0 = 0.2): the
// trial is solved again with beta1 = 2 lambda(beta0) / 5e-4 (first increment: r_est = 1), which
// holds the push within half that share. The floor stays while the point is in contact; without
// a thickness (a pair of bulk bodies) there is no floor.
TEST(NodeToSegmentContact, ThePenaltyHoldsAForceIncrementWithinAShareOfTheThinBodysBound) {
  const double ks = 100.0, km = 1e4, F = 100.0, t0 = 0.2;
  SceneParameters scene;
  scene.contacts.push_back({"die.top", "sheet.bottom", 0.0});
  const auto lambda = [&](double beta) { return F / (1 + ks / beta + ks / (2 * km)); };
  const double beta0 = 300 * ks, bound = 0.25 * 0.01 * t0;
  ASSERT_GT(lambda(beta0) / beta0, bound);  // the stiffness rule alone would not hold it
  const double beta1 = 2 * lambda(beta0) / bound;

  NodeToSegmentContact contact(scene);
  const Eigen::Vector2d x(5.0, 0.0);
  const Step s = increment(contact, dieUnderSheet(t0, ks, km, x, {0.0, F}));
  EXPECT_EQ(s.resolves, 1);
  EXPECT_EQ(s.r_min, 1.0) << s.limit;
  const ContactPoint& c = contact.points()[0];
  EXPECT_NEAR(c.beta_n, beta1, 1e-9 * beta1);
  EXPECT_NEAR(c.lambda_n, lambda(beta1), 1e-9);
  // The penetration, die point's rise minus the contact point's: F / ks - lambda (1 / ks + 1 /
  // (2 km)) = lambda / beta1, below half the share.
  const double z_die = s.d[5], z_contact = 0.5 * (s.d[1] + s.d[3]);
  EXPECT_NEAR(z_die - z_contact, lambda(beta1) / beta1, 1e-12);
  EXPECT_LT(z_die - z_contact, bound);  // about half of it: lambda(beta1) ~ lambda(beta0)

  // Held in the next increment, where the point is pulled off (it separates where its force
  // vanishes, r4), dropped once it is free.
  const Eigen::Vector2d x1 = x + s.d.segment<2>(4);
  const Step pull = increment(contact, dieUnderSheet(t0, ks, km, x1, {0.0, -2 * F}));
  EXPECT_NEAR(contact.points()[0].beta_n, beta1, 1e-9 * beta1);
  EXPECT_EQ(pull.limit.rfind("r4", 0), 0u) << pull.limit;
  EXPECT_EQ(contact.points()[0].state, ContactState::Free);
  contact.prepare(dieUnderSheet(t0, ks, km, x1, Eigen::Vector2d::Zero()));
  EXPECT_NEAR(contact.points()[0].beta_n, beta0, 1e-9 * beta0);

  NodeToSegmentContact bulk(scene);
  const Step b = increment(bulk, dieUnderSheet(0.0, ks, km, x, {0.0, F}));
  EXPECT_EQ(b.resolves, 0);
  EXPECT_NEAR(bulk.points()[0].beta_n, beta0, 1e-9 * beta0);
  EXPECT_NEAR(bulk.points()[0].lambda_n, lambda(beta0), 1e-9);
}

// The gap's rate with smoothed normals (NodeToSegmentContact.hpp): a master kinked by 45 degrees
// at (10, 0), (0, 0) -> (10, 0) -> (20, 10), outward normal below. A slave inside the first
// segment at xi = 0.75 has the smoothed normal n tilted by alpha = 0.75 * 22.5 degrees from the
// segment's n_seg = -z, and the gap g = h cos(alpha) of its depth h below the segment. Sliding
// along the segment leaves h as it is (g changes by O(h) only, as n turns); moving along n_seg
// changes g by cos(alpha) per mm. The linearized dg (= w . du_rel, w = (n . n_seg) n_seg) says
// the same, where n . du_rel would say -sin(alpha) = -0.29 per mm of slide.
TEST(NodeToSegmentContact, TheGapsRateFollowsTheGeometryUnderASmoothedNormal) {
  SceneParameters scene;
  scene.contacts.push_back({"die.top", "sheet.bottom", 0.0});
  const auto system = [](const Eigen::Vector2d& slave) {
    return InterfaceSystem(
        {"sheet", "die"},
        {pointsBlock((Eigen::Matrix2Xd(2, 3) << 0.0, 10.0, 20.0, 0.0, 0.0, 10.0).finished(),
                     kStiffness, "bottom", -1, 0.2),
         pointsBlock(slave, kStiffness, "top", +1)});
  };
  const Eigen::Vector2d xs(7.5, -0.01);
  const double h = 0.01;
  NodeToSegmentContact contact(scene);
  contact.prepare(system(xs));
  const ContactPoint& c = contact.points()[0];
  ASSERT_TRUE(c.candidate);
  EXPECT_NEAR(c.xi, 0.75, 1e-14);
  // n = the normalized mix 0.25 n_seg + 0.75 (the node's normal, 22.5 degrees off).
  const double kink = std::atan(1.0) / 2;
  const double alpha = std::atan2(0.75 * std::sin(kink), 0.25 + 0.75 * std::cos(kink));
  EXPECT_NEAR(std::atan2(c.normal.x(), -c.normal.y()), alpha, 1e-12);
  const double g0 = h * std::cos(alpha);
  EXPECT_NEAR(c.gap, g0, 1e-14);
  // What the linearization leaves out, O(h): a slide turns n, g = h cos(alpha(xi)) with
  // alpha = atan2(y, x), y = xi sin(kink), x = 1 - xi + xi cos(kink), ds = 10 dxi.
  const double xi = 0.75, y = xi * std::sin(kink), x = 1 - xi + xi * std::cos(kink);
  const double dalpha = (x * std::sin(kink) - y * (std::cos(kink) - 1)) / (x * x + y * y);
  const double slide_tilt = -h * std::sin(alpha) * dalpha / 10;  // -1.1e-4 mm per mm
  const double eps = 1e-3;
  for (const Eigen::Vector2d& motion : {Eigen::Vector2d(1, 0), Eigen::Vector2d(0, -1)}) {
    Eigen::VectorXd d = Eigen::VectorXd::Zero(8);
    d.segment<2>(6) = motion;  // the slave alone
    contact.prepare(system(xs));
    contact.evaluate(d);
    const double rate = contact.points()[0].dgap_n;
    contact.prepare(system(xs + eps * motion));
    const double geometric = (contact.points()[0].gap - g0) / eps;
    EXPECT_NEAR(rate, motion.y() == 0 ? 0.0 : std::cos(alpha), 1e-12);
    EXPECT_NEAR(rate, geometric - (motion.y() == 0 ? slide_tilt : 0.0), 1e-8);
  }
}

// numerics.contact_geometric_stiffness: the geometric part of the contact tangent is -dF/dx of
// the point's forces at fixed lambda_n, lambda_t, F = (f, -(1 - xi) f, -xi f) on (slave, a, b)
// with f = lambda_n n + lambda_t t of the straight segment a-b and xi the slave's projection on
// it; checked against central differences of F (a tilted two-point master, so that the normal is
// the segment's own, and a slave pressed into it at xi = 0.3 with friction).
TEST(NodeToSegmentContact, TheGeometricStiffnessIsTheDerivativeOfTheContactForces) {
  SceneParameters scene;
  scene.contacts.push_back({"die.top", "sheet.bottom", 0.3});
  scene.numerics.normal_penalty_factor = 1e4;
  scene.numerics.tangential_penalty_factor = 1e4;
  const Eigen::Vector2d xa0(0.0, 0.0), xb0(10.0, 2.0);
  const auto system = [](const Eigen::Vector2d& xa, const Eigen::Vector2d& xb,
                         const Eigen::Vector2d& xs, const Eigen::Vector2d& load) {
    return dieUnderSegment(xa, xb, 0.0, kStiffness, kStiffness, xs, load);
  };
  const Eigen::Vector2d d = (xb0 - xa0).normalized(), n(d.y(), -d.x());  // outward: below
  Eigen::Vector2d xs = xa0 + 0.3 * (xb0 - xa0) + 1e-9 * n;
  NodeToSegmentContact plain(scene);
  scene.numerics.contact_geometric_stiffness = true;
  NodeToSegmentContact geometric(scene);
  for (NodeToSegmentContact* contact : {&plain, &geometric}) {
    // Pressed up into the master and pushed along it: in contact with lambda_n, lambda_t.
    increment(*contact, system(xa0, xb0, xs, -200.0 * n + 30.0 * d));
  }
  const ContactPoint& c = geometric.points()[0];
  ASSERT_NE(c.state, ContactState::Free);
  ASSERT_GT(c.lambda_n, 0.0);
  const InterfaceSystem at = system(xa0, xb0, xs, Eigen::Vector2d::Zero());
  plain.prepare(at);
  geometric.prepare(at);
  const Eigen::MatrixXd K_geo =
      Eigen::MatrixXd(geometric.contribution(at).K) - Eigen::MatrixXd(plain.contribution(at).K);
  // Global points: sheet a = 0, b = 1, die slave = 2.
  const double ln = c.lambda_n, lt = c.lambda_t;
  const auto forces = [&](const Eigen::VectorXd& X) {
    const Eigen::Vector2d a = X.segment<2>(0), b = X.segment<2>(2), s = X.segment<2>(4);
    const double l = (b - a).norm();
    const Eigen::Vector2d t = (b - a) / l, nn(t.y(), -t.x());
    const double xi = (s - a).dot(b - a) / (l * l);
    const Eigen::Vector2d f = ln * nn + lt * t;
    Eigen::VectorXd F(6);
    F << -(1 - xi) * f, -xi * f, f;
    return F;
  };
  Eigen::VectorXd X(6);
  X << xa0, xb0, xs;
  const double eps = 1e-6;
  for (int j = 0; j < 6; ++j) {
    Eigen::VectorXd up = X, down = X;
    up(j) += eps;
    down(j) -= eps;
    const Eigen::VectorXd dF = (forces(up) - forces(down)) / (2 * eps);
    for (int i = 0; i < 6; ++i)
      EXPECT_NEAR(K_geo(i, j), -dF(i), 1e-6 * ln) << "row " << i << " column " << j;
  }
}
