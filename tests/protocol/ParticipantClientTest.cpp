// protocol/ParticipantClient: the participant's side of the wire, run on a thread against a
// coupler end scripted message by message over the in-memory transport (InprocChannel). The
// participant is one linear spring of stiffness k on one interface DOF (the z of its one point),
// driven by the stroke. Checked: the Hello it sends, its answers to one increment with the
// participant's numbers bit for bit (the wire carries doubles unchanged), the Finish that ends
// it, and the Abort it sends, naming the fault, on a message it cannot take.
#include "protocol/ParticipantClient.hpp"

#include <gtest/gtest.h>

#include <exception>
#include <thread>

#include "base/Error.hpp"
#include "protocol/InprocChannel.hpp"

using namespace flexdie;

namespace {

constexpr double kStiffness = 250.0;  // N/mm

// One point at (1, 2) whose z is the interface DOF; the stroke moves it against the spring.
class OneSpring : public CoupledParticipant {
 public:
  InterfaceGeometry interfaceGeometry() const override {
    InterfaceGeometry g;
    g.points = Eigen::Matrix2Xd(2, 1);
    g.points << 1.0, 2.0 + u_;
    g.G.resize(2, 1);
    g.G.insert(1, 0) = 1.0;
    g.surfaces.push_back({"face", {0}, +1});
    return g;
  }
  CondensedSystem condense(const IncrementLoad& load) override {
    CondensedSystem c;
    c.S = Eigen::MatrixXd::Constant(1, 1, kStiffness);
    c.g = Eigen::VectorXd::Constant(1, kStiffness * load.stroke_increment);
    c.geometry = interfaceGeometry();
    return c;
  }
  Recovery recover(const Eigen::VectorXd& dx) override {
    du_ = dx(0);
    Recovery r;
    r.limits.push_back({0.25, "r2", "the spring"});
    r.quantity_increments["h"] = du_;
    return r;
  }
  Summary commit(double r_min) override {
    u_ += r_min * du_;
    return {{"h", u_}};
  }

 private:
  double u_ = 0, du_ = 0;
};

wire::Envelope begin(double stroke) {
  wire::Envelope e;
  e.mutable_begin_increment()->set_stroke_increment(stroke);
  e.mutable_begin_increment()->set_residual_step_fraction(1.0);
  return e;
}

// The client on its own thread; its exception, if any, is kept for the test.
struct ClientThread {
  std::unique_ptr<Channel> coupler, participant;
  OneSpring spring;
  long increments = -1;
  std::exception_ptr failure;
  std::thread thread;

  ClientThread() {
    auto [c, p] = InprocChannel::makePair("spring");
    coupler = std::move(c);
    participant = std::move(p);
    thread = std::thread([this] {
      try {
        ParticipantClient client(*participant, "run-7", 5.0);
        client.connect(spring);
        increments = client.exchange(spring);
      } catch (...) {
        failure = std::current_exception();
      }
    });
  }
  ~ClientThread() {
    if (thread.joinable()) thread.join();
  }
  void send(wire::Envelope e, unsigned long increment) { coupler->send(std::move(e), increment); }
  wire::Envelope receive() { return coupler->receive(5.0); }
  // Hello -> Welcome; the coupler's end then checks the spring's sizes (n = 1, m = 1).
  wire::Hello admit() {
    const wire::Envelope hello = receive();
    wire::Envelope welcome;
    welcome.mutable_welcome()->set_run_id("run-7");
    welcome.mutable_welcome()->set_output_folder("/nonexistent/out");
    send(welcome, 0);
    coupler->setPeerShape({1, 1, true});
    return hello.hello();
  }
  // BeginIncrement 1 -> Condensed; false when the answer is not a Condensed.
  bool condenseFirst() {
    send(begin(0.1), 1);
    return receive().has_condensed();
  }
  std::string failureText() {
    thread.join();
    try {
      if (failure) std::rethrow_exception(failure);
    } catch (const std::exception& e) {
      return e.what();
    }
    return "";
  }
};

wire::Envelope interfaceIncrement(std::initializer_list<double> dx) {
  wire::Envelope e;
  for (double v : dx) e.mutable_interface_increment()->add_dx(v);
  return e;
}

}  // namespace

// The handshake and one increment: BeginIncrement -> Condensed (S = k, g = k ds), the coupler's
// dx -> Limits (the spring's r2 and h's trial increment dx), Commit r_min -> Committed with
// h = r_min dx; then Finish ends exchange() with one committed increment. Exact comparisons:
// every number is the participant's own double, carried unchanged by the wire.
TEST(ParticipantClient, AnswersOneIncrementAndFinishes) {
  ClientThread t;
  const wire::Hello hello = t.admit();
  EXPECT_EQ(hello.role(), "spring");
  EXPECT_EQ(hello.run_id(), "run-7");
  EXPECT_EQ(hello.interface_dofs(), 1u);

  t.send(begin(0.1), 1);
  const wire::Envelope condensed = t.receive();
  ASSERT_TRUE(condensed.has_condensed());
  EXPECT_EQ(condensed.condensed().g(0), kStiffness * 0.1);
  EXPECT_EQ(condensed.condensed().s().values(0), kStiffness);

  t.send(interfaceIncrement({0.08}), 1);
  const wire::Envelope limits = t.receive();
  ASSERT_TRUE(limits.has_limits());
  ASSERT_EQ(limits.limits().limits_size(), 1);
  EXPECT_EQ(limits.limits().limits(0).kind(), "r2");
  EXPECT_EQ(limits.limits().limits(0).value(), 0.25);
  EXPECT_EQ(limits.limits().quantity_increments().at("h"), 0.08);

  wire::Envelope commit;
  commit.mutable_commit()->set_r_min(0.25);
  commit.mutable_commit()->set_controlling_limit("r2 (spring: the spring)");
  t.send(commit, 1);
  const wire::Envelope committed = t.receive();
  ASSERT_TRUE(committed.has_committed());
  EXPECT_EQ(committed.committed().summary().at("h"), 0.25 * 0.08);
  EXPECT_EQ(committed.committed().summary().count("time.transport_s"), 1u);  // for run.json

  wire::Envelope finish;
  finish.mutable_finish()->set_reason("end condition reached");
  t.send(finish, 2);
  EXPECT_EQ(t.failureText(), "");
  EXPECT_EQ(t.increments, 1);
}

// An InterfaceIncrement with two DOFs for a participant of one: the participant's channel
// rejects it, and the client answers Abort with the field at fault before it stops itself.
TEST(ParticipantClient, AbortsOnAnIncrementOfTheWrongSize) {
  ClientThread t;
  t.admit();
  ASSERT_TRUE(t.condenseFirst());
  t.send(interfaceIncrement({0.08, 0.01}), 1);
  const wire::Envelope abort = t.receive();
  ASSERT_TRUE(abort.has_abort()) << abort.DebugString();
  EXPECT_NE(abort.abort().reason().find("interface_increment.dx"), std::string::npos)
      << abort.abort().reason();
  EXPECT_NE(t.failureText().find("interface_increment.dx"), std::string::npos);
}

// A Commit where the InterfaceIncrement is due: a protocol error naming what was expected, sent
// to the coupler as Abort.
TEST(ParticipantClient, AbortsOnAMessageOutOfOrder) {
  ClientThread t;
  t.admit();
  ASSERT_TRUE(t.condenseFirst());
  wire::Envelope commit;
  commit.mutable_commit()->set_r_min(1.0);
  t.send(commit, 1);
  const wire::Envelope abort = t.receive();
  ASSERT_TRUE(abort.has_abort()) << abort.DebugString();
  EXPECT_NE(abort.abort().reason().find("expected InterfaceIncrement"), std::string::npos)
      << abort.abort().reason();
  EXPECT_NE(t.failureText().find("expected InterfaceIncrement"), std::string::npos);
}

// The coupler's Abort stops exchange() with the coupler's reason and increment.
TEST(ParticipantClient, StopsOnTheCouplersAbort) {
  ClientThread t;
  t.admit();
  wire::Envelope abort;
  abort.mutable_abort()->set_reason("the die failed");
  t.send(abort, 1);
  EXPECT_NE(t.failureText().find("the coupler aborted the run at increment 1: the die failed"),
            std::string::npos);
}
