// protocol/RemoteParticipant and ParticipantAdmission: the coupler's side of the wire, against a
// participant end scripted message by message over an in-memory channel. Checked: the handshake's
// answers, orders arriving as posted and answers coming back bit for bit, and every error naming
// the participant's role, the increment and the field or message at fault.
#include "protocol/RemoteParticipant.hpp"

#include <gtest/gtest.h>

#include "base/Error.hpp"
#include "protocol/InprocChannel.hpp"
#include "protocol/MessageConversion.hpp"
#include "protocol/ParticipantAdmission.hpp"
#include "protocol/WireConversion.hpp"

using namespace flexdie;

namespace {

SceneParameters sheetOnly() {
  SceneParameters scene;
  scene.name = "remote_test";
  scene.participants.push_back({"sheet", {}});
  scene.numerics.handshake_timeout_s = 5;
  scene.numerics.reply_timeout_s = 5;
  return scene;
}

// n = 2 interface DOFs, m = 3 points.
InterfaceGeometry geometry() {
  InterfaceGeometry g;
  g.points = Eigen::Matrix2Xd::Zero(2, 3);
  g.G.resize(6, 2);
  g.G.insert(0, 0) = 1.0;
  g.G.insert(5, 1) = 0.5;
  return g;
}

wire::Envelope hello(const std::string& role, const std::string& run_id) {
  wire::Envelope e;
  auto& h = *e.mutable_hello();
  h.set_role(role);
  h.set_run_id(run_id);
  h.set_software("scripted 1.0");
  h.set_interface_dofs(2);
  toWire(geometry(), *h.mutable_geometry());
  return e;
}

CondensedSystem condensed(int n) {
  CondensedSystem c;
  c.S = (Eigen::MatrixXd(2, 2) << 4.0 / 3.0, -0.1, -0.1, 1e-300).finished();
  c.g = Eigen::VectorXd::LinSpaced(n, 0.1, 0.7);
  c.geometry = geometry();
  return c;
}

// A sheet admitted by the coupler: its RemoteParticipant and the participant's end.
struct Admitted {
  std::unique_ptr<ParticipantLink> link;
  std::unique_ptr<Channel> participant;
};

Admitted admitSheet() {
  auto [coupler_end, participant_end] = InprocChannel::makePair("sheet");
  participant_end->send(hello("sheet", "remote_test"), 0);
  ParticipantAdmission admission(sheetOnly(), "remote_test", "/tmp/out");
  std::vector<std::unique_ptr<Channel>> channels;
  channels.push_back(std::move(coupler_end));
  admission.admitAll(std::move(channels));
  const wire::Envelope welcome = participant_end->receive(5.0);
  EXPECT_EQ(welcome.welcome().output_folder(), "/tmp/out");
  participant_end->setPeerShape({2, 3, true});
  auto links = admission.participants();
  EXPECT_EQ(links.at(0)->software(), "scripted 1.0");
  return {std::move(links.at(0)), std::move(participant_end)};
}

void send(Channel& participant, wire::Envelope e, unsigned long increment) {
  participant.send(std::move(e), increment);
}

// The UserError `collect` throws, which must name every one of `expected`.
template <class Collect>
void expectError(Collect collect, const std::vector<std::string>& expected) {
  try {
    collect();
    ADD_FAILURE() << "no error, expected: " << expected.front();
  } catch (const UserError& error) {
    for (const auto& text : expected)
      EXPECT_NE(std::string(error.what()).find(text), std::string::npos) << error.what();
  }
}

// The run id is checked first (a wrong one is refused whatever the role) and never echoed.
TEST(ParticipantAdmission, RefusesAnUnknownRoleAndAnotherRunIdWithAnAbort) {
  for (const auto& [role, run_id, refusal] :
       {std::tuple<std::string, std::string, std::string>{
            "die", "remote_test", "role 'die' is not a participant of scene 'remote_test'"},
        {"sheet", "other",
         "run id 'other' is not this run's (start the participant with the --run-id the coupler "
         "printed)"},
        {"die", "other\x01", "run id 'other\\x01' is not this run's"}}) {
    auto [coupler_end, participant_end] = InprocChannel::makePair(role);
    participant_end->send(hello(role, run_id), 0);
    ParticipantAdmission admission(sheetOnly(), "remote_test", "/tmp/out");
    EXPECT_EQ(admission.admit(std::move(coupler_end)).rfind("handshake refused: " + refusal, 0),
              0u);
    const wire::Envelope abort = participant_end->receive(5.0);
    EXPECT_EQ(abort.abort().reason().rfind(refusal, 0), 0u) << abort.abort().reason();
    if (refusal.rfind("run id", 0) == 0) {
      EXPECT_EQ(abort.abort().reason().find("remote_test"), std::string::npos)
          << "the refusal does not tell the coupler's run id";
    }
    EXPECT_FALSE(admission.complete());
    EXPECT_EQ(admission.missingRoles(), std::vector<std::string>{"sheet"});
  }
}

TEST(RemoteParticipant, OrdersArriveAsPostedAndAnswersComeBackExactly) {
  Admitted a = admitSheet();
  CommitOrder order;
  order.r_min = 0.375;
  order.controlling_limit = "r2 (sheet: element 3)";
  order.output_tags = {"h5"};
  order.contact_forces = Eigen::VectorXd::LinSpaced(6, -1.0, 1.0);
  order.next = IncrementLoad{8, 0.25, 0, 0, 0.5};
  a.link->postCommit(7, order);
  const wire::Envelope e = a.participant->receive(5.0);
  EXPECT_EQ(e.increment(), 7u);
  const CommitOrder got = fromWire(e.commit(), 7);
  EXPECT_EQ(got.r_min, 0.375);
  EXPECT_EQ(got.controlling_limit, order.controlling_limit);
  EXPECT_EQ(got.output_tags, order.output_tags);
  EXPECT_EQ(got.contact_forces, order.contact_forces);
  ASSERT_TRUE(got.next);
  EXPECT_EQ(got.next->increment, 8);
  EXPECT_EQ(got.next->stroke_increment, 0.25);
  EXPECT_EQ(got.next->residual_step_fraction, 0.5);

  wire::Envelope committed;
  CommittedAnswer answer{{{"h", 1.0 / 3.0}, {"time.commit_s", 0.01}}, condensed(2), {}};
  toWire(answer, *committed.mutable_committed());
  send(*a.participant, committed, 7);
  const CommittedAnswer back = a.link->collectCommitted();
  EXPECT_EQ(back.summary, answer.summary);
  ASSERT_TRUE(back.next);
  EXPECT_EQ(back.next->S, answer.next->S);
  EXPECT_EQ(back.next->g, answer.next->g);
  EXPECT_GT(a.link->traffic().bytes_sent, 0);
  EXPECT_GT(a.link->traffic().bytes_received, 0);
}

TEST(RemoteParticipant, AnAbortFromTheParticipantStopsTheRunWithItsReason) {
  Admitted a = admitSheet();
  a.link->postBegin(IncrementLoad{3, 1.0, 0, 0, 1.0});
  EXPECT_EQ(a.participant->receive(5.0).increment(), 3u);
  wire::Envelope abort;
  abort.mutable_abort()->set_reason("sheet at increment 3: negative Jacobian in element 12");
  send(*a.participant, abort, 3);
  expectError([&] { a.link->collectCondensed(); },
              {"participant 'sheet' stopped the run: sheet at increment 3: negative Jacobian"});
}

TEST(RemoteParticipant, AWrongMessageNamesRoleIncrementAndWhatWasExpected) {
  Admitted a = admitSheet();
  a.link->postInterfaceIncrement(5, {Eigen::VectorXd::Zero(2), {}});
  a.participant->receive(5.0);
  wire::Envelope committed;
  committed.mutable_committed();
  send(*a.participant, committed, 5);
  expectError([&] { a.link->collectRecovery(); },
              {"protocol error: expected Limits from 'sheet' at increment 5", "message type 17"});
}

TEST(RemoteParticipant, AWrongFieldNamesRoleIncrementAndField) {
  Admitted a = admitSheet();
  a.link->postBegin(IncrementLoad{4, 1.0, 0, 0, 1.0});
  a.participant->receive(5.0);
  wire::Envelope e;
  toWire(condensed(3), *e.mutable_condensed());  // the Hello declared n = 2
  send(*a.participant, e, 4);
  expectError([&] { a.link->collectCondensed(); },
              {"message from 'sheet' at increment 4", "condensed.g has 3 entries, expected 2"});
}

// Answering a last CorrectionIncrement with `next`, the Correction carries the Committed, unless
// the iteration diverged (a Settle follows then).
TEST(RemoteParticipant, TheLastCorrectionCarriesTheCommittedAskedFor) {
  Admitted a = admitSheet();
  const CorrectionIncrement last{
      Eigen::VectorXd::Zero(2), {}, true, IncrementLoad{7, 1, 0, 0, 1}, {}};
  a.link->postCorrection(6, last);
  EXPECT_TRUE(a.participant->receive(5.0).correction_increment().has_next());
  wire::Envelope residual_only;
  residual_only.mutable_correction()->set_residual_norm(1e-3);
  send(*a.participant, residual_only, 6);
  expectError([&] { a.link->collectCorrection(); },
              {"the last Correction from 'sheet' at increment 6 lacks the Committed asked for by "
               "CorrectionIncrement.next"});

  a.link->postCorrection(6, last);
  a.participant->receive(5.0);
  residual_only.mutable_correction()->set_diverged("no tangent at the corrected state");
  send(*a.participant, residual_only, 6);
  const CorrectionAnswer diverged = a.link->collectCorrection();
  EXPECT_TRUE(diverged.residualOnly());
  EXPECT_FALSE(diverged.committed);
  EXPECT_EQ(diverged.diverged, "no tangent at the corrected state");
}

// A participant that cannot condense the next increment answers the Committed without it and
// stops: the coupler has the Committed first (its history row), then the reason.
TEST(RemoteParticipant, ACommittedWithoutTheNextAskedForIsFollowedByTheReason) {
  Admitted a = admitSheet();
  CommitOrder order;
  order.next = IncrementLoad{9, 1, 0, 0, 1};
  a.link->postCommit(8, order);
  a.participant->receive(5.0);
  wire::Envelope committed;
  (*committed.mutable_committed()->mutable_summary())["h"] = 2.0;
  send(*a.participant, committed, 8);
  EXPECT_FALSE(a.link->collectCommitted().next);
  wire::Envelope limits;
  limits.mutable_limits();
  send(*a.participant, limits, 8);
  expectError(
      [&] { a.link->collectCondensed(); },
      {"expected the next increment's Condensed (Committed.next) from 'sheet' at increment 8"});

  a.link->postCommit(8, order);
  a.participant->receive(5.0);
  send(*a.participant, committed, 8);
  EXPECT_FALSE(a.link->collectCommitted().next);
  wire::Envelope abort;
  abort.mutable_abort()->set_reason("sheet at increment 9: scripted breakdown in condense");
  send(*a.participant, abort, 9);
  expectError([&] { a.link->collectCondensed(); },
              {"participant 'sheet' stopped the run: sheet at increment 9: scripted breakdown"});
}

}  // namespace
