// One typed suite for every transport (in-memory, ZeroMQ inproc://, ZeroMQ ipc://): the shared
// checks live in Channel::send/receive, so each transport must pass exactly the same tests.
#include "protocol/Channel.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cmath>

#include "base/Error.hpp"
#include "protocol/InprocChannel.hpp"
#include "protocol/MessageSizeLimit.hpp"
#include "protocol/Version.hpp"
#include "protocol/WireConversion.hpp"
#include "protocol/ZmqChannel.hpp"

using namespace flexdie;

namespace {

// A connected pair: `coupler` end and `participant` ("sheet") end, the Hello already exchanged.
struct Link {
  std::unique_ptr<ZmqRouterHub> hub;
  std::unique_ptr<Channel> coupler, participant;
};

wire::Envelope hello() {
  wire::Envelope e;
  e.mutable_hello()->set_role("sheet");
  e.mutable_hello()->set_interface_dofs(0);
  return e;
}

void exchangeHello(Link& link) {
  const wire::Envelope h = link.coupler->receive(5.0);
  ASSERT_TRUE(h.has_hello());
  // Shape as after a real handshake: n = 2 interface DOFs, m = 3 points.
  link.coupler->setPeerShape({2, 3, true});
  link.participant->setPeerShape({2, 3, true});
}

struct MemoryTransport {
  static constexpr bool kNoticesDeath = true;
  static Link connect() {
    Link link;
    auto [c, p] = InprocChannel::makePair("sheet");
    link.coupler = std::move(c);
    link.participant = std::move(p);
    link.participant->send(hello(), 0);
    exchangeHello(link);
    return link;
  }
};

template <bool Ipc>
struct ZmqTransport {
  static constexpr bool kNoticesDeath = Ipc;  // inproc:// has no connection to drop
  static Link connect() {
    static int counter = 0;
    const std::string endpoint = Ipc ? "ipc:///tmp/flexdie-test-" + std::to_string(getpid()) + "-" +
                                           std::to_string(++counter)
                                     : "inproc://flexdie-test-" + std::to_string(++counter);
    Link link;
    link.hub = std::make_unique<ZmqRouterHub>(endpoint);
    link.participant = std::make_unique<ZmqChannel>(endpoint, "sheet");
    link.participant->send(hello(), 0);
    link.coupler = link.hub->accept(5.0);
    if (!link.coupler) throw std::runtime_error("no connection on " + endpoint);
    exchangeHello(link);
    return link;
  }
};

wire::Envelope condensed(int n, int m) {
  wire::Envelope e;
  auto& c = *e.mutable_condensed();
  Eigen::MatrixXd S(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) S(i, j) = 1.0 + i + 10.0 * j;  // row-major check: S(0,1) = 11
  toWire(S, *c.mutable_s());
  for (int i = 0; i < n; ++i) c.add_g(0.5 * i);
  InterfaceGeometry g;
  g.points = Eigen::Matrix2Xd::Random(2, m);
  g.G.resize(2 * m, n);
  g.G.insert(0, 0) = 1.0;
  g.G.insert(2 * m - 1, n - 1) = -0.25;
  g.surfaces.push_back({"bottom", {0, m - 1}, -1});
  toWire(g, *c.mutable_geometry());
  c.set_symmetric(false);
  return e;
}

// Sends `e` at `increment` from one end and expects the other end to reject it with a UserError
// that names `expected` and the increment.
void expectRejected(Channel& from, Channel& to, const wire::Envelope& e, unsigned long increment,
                    const std::string& expected) {
  from.send(e, increment);
  try {
    to.receive(5.0);
    ADD_FAILURE() << "accepted, expected the error: " << expected;
  } catch (const UserError& error) {
    const std::string what = error.what();
    EXPECT_NE(what.find(expected), std::string::npos) << what;
    EXPECT_NE(what.find("increment " + std::to_string(increment)), std::string::npos) << what;
  }
}

template <class T>
class ChannelTest : public ::testing::Test {};

using Transports = ::testing::Types<MemoryTransport, ZmqTransport<false>, ZmqTransport<true>>;
TYPED_TEST_SUITE(ChannelTest, Transports);

// Reference: the values sent; exact equality (doubles travel bit for bit).
TYPED_TEST(ChannelTest, CondensedTravelsExactlyWithRowMajorMatrices) {
  Link link = TypeParam::connect();
  link.participant->send(condensed(2, 3), 7);
  const wire::Envelope e = link.coupler->receive(5.0);
  EXPECT_EQ(e.sender(), "sheet");
  EXPECT_EQ(e.increment(), 7u);
  const Eigen::MatrixXd S = fromWire(e.condensed().s());
  EXPECT_EQ(S(0, 1), 11.0);
  EXPECT_EQ(S(1, 0), 2.0);
  const InterfaceGeometry g = fromWire(e.condensed().geometry());
  EXPECT_EQ(g.G.coeff(5, 1), -0.25);
  EXPECT_EQ(g.surfaces.at(0).outward_side, -1);
}

TYPED_TEST(ChannelTest, WrongProtocolVersionIsRejectedNamingFieldAndSender) {
  Link link = TypeParam::connect();
  wire::Envelope e = condensed(2, 3);
  e.set_protocol_version(kProtocolVersion + 1);
  e.set_sender("sheet");
  link.participant->sendRaw(e.SerializeAsString());
  try {
    link.coupler->receive(5.0);
    FAIL() << "accepted a message of another protocol version";
  } catch (const UserError& error) {
    const std::string other = "protocol_version is " + std::to_string(kProtocolVersion + 1);
    EXPECT_NE(std::string(error.what()).find(other), std::string::npos) << error.what();
    EXPECT_NE(std::string(error.what()).find("'sheet'"), std::string::npos) << error.what();
  }
}

TYPED_TEST(ChannelTest, WrongSizesAreRejectedNamingTheField) {
  Link link = TypeParam::connect();
  expectRejected(*link.participant, *link.coupler, condensed(3, 3), 4,  // the peer declared n = 2
                 "condensed.s is 3 x 3, expected 2 x 2");
}

// The equilibrium iteration's Correction: g of the declared n, and S either absent or n x n.
TYPED_TEST(ChannelTest, CorrectionSizesAreChecked) {
  Link link = TypeParam::connect();
  wire::Envelope e;
  auto& c = *e.mutable_correction();
  *c.mutable_geometry() = condensed(2, 3).condensed().geometry();
  c.add_g(1.0);
  c.add_g(2.0);
  link.participant->send(e, 7);
  EXPECT_TRUE(link.coupler->receive(5.0).has_correction());  // no S: the increment's holds
  toWire(Eigen::MatrixXd::Identity(3, 3), *c.mutable_s());
  expectRejected(*link.participant, *link.coupler, e, 7, "correction.s is 3 x 3, expected 2 x 2");
}

// A banded S (the sheet's: every DOF an interface DOF) goes as triplets, a full one row-major;
// both arrive bit for bit. Reference: the matrices sent.
TYPED_TEST(ChannelTest, BandedSTravelsAsTripletsAndExactly) {
  Link link = TypeParam::connect();
  wire::Envelope e = condensed(2, 3);
  auto& c = *e.mutable_condensed();
  const Eigen::MatrixXd banded = (Eigen::MatrixXd(2, 2) << 4.0 / 3.0, 0.0, 0.0, -1e-300).finished();
  toWire(banded, *c.mutable_s(), *c.mutable_s_sparse());
  EXPECT_EQ(c.s().values_size(), 0);
  EXPECT_EQ(c.s_sparse().values_size(), 2);
  link.participant->send(e, 3);
  wire::Envelope got = link.coupler->receive(5.0);
  EXPECT_EQ(fromWire(got.condensed().s(), got.condensed().s_sparse()), banded);
  const Eigen::MatrixXd full = (Eigen::MatrixXd(2, 2) << 1.0, 0.1, 0.0, 2.0).finished();
  toWire(full, *c.mutable_s(), *c.mutable_s_sparse());  // 3 of 4 non-zero: dense
  EXPECT_EQ(c.s_sparse().values_size(), 0);
  link.participant->send(e, 3);
  got = link.coupler->receive(5.0);
  EXPECT_EQ(fromWire(got.condensed().s(), got.condensed().s_sparse()), full);
}

// The checks a Condensed gets, it gets also inside a Committed (the next increment's, protocol
// version 3), with the field named by its path; and S sent twice or outside is rejected.
TYPED_TEST(ChannelTest, CondensedInsideCommittedIsCheckedNamingItsPath) {
  Link link = TypeParam::connect();
  auto rejects = [&](const wire::Envelope& e, const std::string& expected) {
    expectRejected(*link.participant, *link.coupler, e, 5, expected);
  };
  wire::Envelope committed;
  (*committed.mutable_committed()->mutable_summary())["h"] = 1.0;
  *committed.mutable_committed()->mutable_next() = condensed(3, 3).condensed();
  rejects(committed, "committed.next.s is 3 x 3, expected 2 x 2");
  *committed.mutable_committed()->mutable_next() = condensed(2, 3).condensed();
  committed.mutable_committed()->mutable_next()->set_g(0, std::nan(""));
  rejects(committed, "committed.next.g[0] is not finite");

  wire::Envelope both = condensed(2, 3);
  Eigen::SparseMatrix<double> identity(2, 2);
  identity.setIdentity();
  toWire(identity, *both.mutable_condensed()->mutable_s_sparse());
  rejects(both, "condensed.s and condensed.s_sparse are both sent");
  wire::Envelope outside = condensed(2, 3);
  auto& sparse = *outside.mutable_condensed()->mutable_s_sparse();
  toWire(Eigen::MatrixXd::Identity(2, 2), *outside.mutable_condensed()->mutable_s(), sparse);
  sparse.set_row_index(1, 2);
  rejects(outside, "condensed.s_sparse entry 1 lies outside the matrix");
  wire::Envelope hollow = condensed(2, 3);
  toWire(Eigen::MatrixXd::Identity(2, 2), *hollow.mutable_condensed()->mutable_s(),
         *hollow.mutable_condensed()->mutable_s_sparse());
  hollow.mutable_condensed()->mutable_s_sparse()->set_rows(0);
  hollow.mutable_condensed()->mutable_s_sparse()->set_cols(0);
  rejects(hollow, "condensed.s_sparse is 0 x 0 but has entries");

  wire::Envelope correction;
  auto& c = *correction.mutable_correction();
  c.set_residual_norm(1e-3);
  *c.mutable_committed() = committed.committed();
  c.mutable_committed()->mutable_next()->set_g(0, 1.0);
  c.mutable_committed()->mutable_next()->clear_s();
  rejects(correction,
          "correction.committed.next.s is 0 x 0 and correction.committed.next.s_sparse is empty");
}

// `next` rides only on the last correction (protocol version 3); its trial load is checked.
TYPED_TEST(ChannelTest, NextLoadOnlyWithTheLastCorrection) {
  Link link = TypeParam::connect();
  wire::Envelope e;
  auto& i = *e.mutable_correction_increment();
  i.add_dx(0.0);
  i.add_dx(0.0);
  i.mutable_next()->set_stroke_increment(1.0);
  i.mutable_next()->set_residual_step_fraction(1.0);
  expectRejected(*link.coupler, *link.participant, e, 9,
                 "correction_increment.next is sent without last");
  i.set_last(true);
  link.coupler->send(e, 9);
  EXPECT_TRUE(link.participant->receive(5.0).correction_increment().has_next());
  wire::Envelope commit;
  commit.mutable_commit()->set_r_min(0.5);
  commit.mutable_commit()->mutable_next()->set_stroke_increment(std::nan(""));
  commit.mutable_commit()->mutable_next()->set_residual_step_fraction(1.0);
  expectRejected(*link.coupler, *link.participant, commit, 9,
                 "commit.next has a non-finite trial increment");
  commit.mutable_commit()->mutable_next()->set_stroke_increment(1.0);
  // The residual-force correction's step fraction: clamped to [0.02, 1] by the coupler, so
  // anything else (0: a coupler that forgot it) is refused.
  for (double bad : {0.0, 0.01, 1.5, std::nan("")}) {
    commit.mutable_commit()->mutable_next()->set_residual_step_fraction(bad);
    expectRejected(*link.coupler, *link.participant, commit, 9,
                   "commit.next.residual_step_fraction = ");
  }
  commit.mutable_commit()->mutable_next()->set_residual_step_fraction(0.02);
  commit.mutable_commit()->set_equilibrium_iteration(true);  // the load comes later then
  expectRejected(*link.coupler, *link.participant, commit, 9,
                 "commit.next is sent with equilibrium_iteration");
}

TYPED_TEST(ChannelTest, NonFiniteNumbersAreRejectedNamingTheEntry) {
  Link link = TypeParam::connect();
  wire::Envelope e = condensed(2, 3);
  e.mutable_condensed()->set_g(1, std::nan(""));
  expectRejected(*link.participant, *link.coupler, e, 1, "condensed.g[1] is not finite");
}

TYPED_TEST(ChannelTest, GarbageBytesAreRejected) {
  Link link = TypeParam::connect();
  link.participant->sendRaw("\xff\xff\xff not protobuf");
  EXPECT_THROW(link.coupler->receive(5.0), UserError);
}

// docs/protocol.md, "Message size": a message one byte over the limit of the peer's interface
// is refused before it is parsed, naming the size and the limit; one of exactly the limit passes
// the size check (and fails the parse: it is not an Envelope).
TYPED_TEST(ChannelTest, OversizedMessagesAreRejectedNamingSizeAndLimit) {
  Link link = TypeParam::connect();
  const std::size_t limit = messageSizeLimit(link.coupler->peerShape());
  link.participant->sendRaw(std::string(limit + 1, '\x01'));
  try {
    link.coupler->receive(5.0);
    FAIL() << "accepted an oversized message";
  } catch (const UserError& error) {
    const std::string expected = "message from 'sheet' of " + std::to_string(limit + 1) +
                                 " bytes exceeds the limit of " + std::to_string(limit) +
                                 " bytes for its interface (n = 2, m = 3)";
    EXPECT_NE(std::string(error.what()).find(expected), std::string::npos) << error.what();
  }
  link.participant->sendRaw(std::string(limit, '\x01'));
  try {
    link.coupler->receive(5.0);
    FAIL() << "parsed garbage";
  } catch (const UserError& error) {
    EXPECT_NE(std::string(error.what()).find("is not a valid flexdie Envelope"), std::string::npos)
        << error.what();
  }
}

TYPED_TEST(ChannelTest, SilenceTimesOut) {
  Link link = TypeParam::connect();
  const auto start = std::chrono::steady_clock::now();
  EXPECT_THROW(link.coupler->receive(0.3), PeerLost);
  const double waited =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_GE(waited, 0.3);
  EXPECT_LT(waited, 2.0);
}

TYPED_TEST(ChannelTest, ClosedPeerIsNoticedWithoutWaitingForATimeout) {
  if (!TypeParam::kNoticesDeath) GTEST_SKIP() << "inproc:// has no connection that can drop";
  Link link = TypeParam::connect();
  link.participant.reset();
  const auto start = std::chrono::steady_clock::now();
  EXPECT_THROW(link.coupler->receive(0.0), PeerLost);  // 0 = wait while the peer lives
  const double waited =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_LT(waited, 5.0);
}

}  // namespace

namespace {

// libzmq's I/O thread sends each monitor event with a blocking send: a monitor whose reader
// closed while its socket still had a connection to report (a peer that just left) stalled the
// I/O thread, and every later connection of the process waited forever ("no connection on
// ipc://..."). Each round closes the hub right after its peer, the moment the hub's monitor
// reports the disconnection; afterwards a new link must still connect.
TEST(ZmqMonitor, SocketsClosedRightAfterTheirPeerLeftLeaveTheContextWorking) {
  for (int round = 0; round < 40; ++round) {
    Link link = ZmqTransport<true>::connect();
    link.participant.reset();
    link.coupler.reset();
    link.hub.reset();
  }
  EXPECT_NO_THROW(ZmqTransport<true>::connect());
}

}  // namespace
