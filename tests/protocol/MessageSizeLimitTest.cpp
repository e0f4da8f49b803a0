// protocol/MessageSizeLimit: the bound of docs/protocol.md, "Message size", holds for the
// largest message a participant can send, and the numbers of the formula are the documented ones.
#include "protocol/MessageSizeLimit.hpp"
#include "protocol/Version.hpp"

#include <gtest/gtest.h>

#include "coupling.pb.h"

using namespace flexdie;

namespace {

// Every entry of an r x c matrix as a triplet with the largest indices' varints and non-zero
// values: the most a matrix of that size costs on the wire.
void fullTriplets(unsigned rows, unsigned cols, wire::SparseMatrix& m) {
  m.set_rows(rows);
  m.set_cols(cols);
  for (unsigned i = 0; i < rows; ++i)
    for (unsigned j = 0; j < cols; ++j) {
      m.add_row_index(i);
      m.add_col_index(j);
      m.add_values(1.0 + i + 1e-3 * j);
    }
}

void fullCondensed(unsigned n, unsigned m, wire::Condensed& c) {
  fullTriplets(n, n, *c.mutable_s_sparse());
  for (unsigned i = 0; i < n; ++i) c.add_g(0.5 + i);
  auto& g = *c.mutable_geometry();
  for (unsigned p = 0; p < 2 * m; ++p) g.add_points(0.25 + p);
  fullTriplets(2 * m, n, *g.mutable_g());
  auto& surface = *g.add_surfaces();
  surface.set_name("bottom");
  for (unsigned p = 0; p < m; ++p) surface.add_points(p);
}

TEST(MessageSizeLimit, HoldsTheLargestCorrectionOfAnInterface) {
  const unsigned n = 120, m = 90;
  wire::Envelope e;
  e.set_protocol_version(kProtocolVersion);
  e.set_sender("sheet");
  e.set_increment(123456);
  auto& c = *e.mutable_correction();
  fullCondensed(n, m, *c.mutable_committed()->mutable_next());
  wire::Condensed own;  // the Correction's own S, g and geometry: the same fields again
  fullCondensed(n, m, own);
  *c.mutable_s_sparse() = own.s_sparse();
  *c.mutable_g() = own.g();
  *c.mutable_geometry() = own.geometry();
  const std::size_t bytes = e.ByteSizeLong();
  const std::size_t limit = messageSizeLimit({n, m, true});
  EXPECT_LT(bytes, limit);
  // The per-entry part of the bound (without the 1 MiB for text) is within a factor 4 of this
  // message: it is loose by the small indices' shorter varints, not by orders of magnitude.
  EXPECT_GT(4 * bytes, limit - (1u << 20)) << bytes << " of " << limit;
}

// Reference: the formula 1 MiB + 64 (n^2 + 2 m n + n + 2 m); 8 MiB before the handshake.
TEST(MessageSizeLimit, FollowsTheDocumentedFormula) {
  EXPECT_EQ(messageSizeLimit({}), 8u * 1024 * 1024);
  EXPECT_EQ(messageSizeLimit({0, 0, true}), 1u << 20);
  EXPECT_EQ(messageSizeLimit({2, 3, true}), (1u << 20) + 64u * (4 + 12 + 2 + 6));
}

}  // namespace
