#include "protocol/MessageCheck.hpp"

#include <cmath>
#include <sstream>

#include "base/Error.hpp"
#include "protocol/Version.hpp"

namespace flexdie {
namespace {

class Checker {
 public:
  Checker(const wire::Envelope& e, const PeerShape& shape) : envelope_(e), shape_(shape) {}

  [[noreturn]] void fail(const std::string& what) const {
    std::ostringstream out;
    out << "message from '" << envelope_.sender() << "' at increment " << envelope_.increment()
        << ": " << what;
    throw UserError(out.str());
  }

  template <class Values>
  void finite(const Values& values, const std::string& field) const {
    for (int i = 0; i < values.size(); ++i)
      if (!std::isfinite(values[i])) {
        std::ostringstream out;
        out << field << "[" << i << "] is not finite (" << values[i] << ")";
        fail(out.str());
      }
  }

  void size(std::size_t actual, std::size_t expected, const std::string& field) const {
    if (actual != expected)
      fail(field + " has " + std::to_string(actual) + " entries, expected " +
           std::to_string(expected));
  }

  // The triplets of a sparse matrix: three lists of one length, every index inside, finite.
  void triplets(const wire::SparseMatrix& m, const std::string& field) const {
    size(m.row_index_size(), m.values_size(), field + ".row_index");
    size(m.col_index_size(), m.values_size(), field + ".col_index");
    for (int i = 0; i < m.values_size(); ++i)
      if (m.row_index(i) >= m.rows() || m.col_index(i) >= m.cols())
        fail(field + " entry " + std::to_string(i) + " lies outside the matrix");
    finite(m.values(), field + ".values");
  }

  void geometry(const wire::InterfaceGeometry& g, const std::string& field, unsigned dofs,
                unsigned points) const {
    size(g.points_size(), 2u * points, field + ".points");
    finite(g.points(), field + ".points");
    const auto& m = g.g();
    if (m.rows() != 2u * points || m.cols() != dofs)
      fail(field + ".g is " + std::to_string(m.rows()) + " x " + std::to_string(m.cols()) +
           ", expected " + std::to_string(2u * points) + " x " + std::to_string(dofs));
    triplets(m, field + ".g");
    for (const auto& s : g.surfaces()) {
      if (s.outward_side() != 1 && s.outward_side() != -1)
        fail(field + ".surfaces['" + s.name() + "'].outward_side must be +1 or -1");
      if (!std::isfinite(s.thickness()) || s.thickness() < 0)
        fail(field + ".surfaces['" + s.name() + "'].thickness = " + std::to_string(s.thickness()) +
             " must be finite and >= 0");
      for (auto p : s.points())
        if (p >= points)
          fail(field + ".surfaces['" + s.name() + "'] names point " + std::to_string(p) + " of " +
               std::to_string(points));
    }
    if (g.dof_names_size() != 0) size(g.dof_names_size(), dofs, field + ".dof_names");
  }

  void shape(unsigned rows, unsigned cols, unsigned n, const std::string& field) const {
    if (rows != n || cols != n)
      fail(field + " is " + std::to_string(rows) + " x " + std::to_string(cols) + ", expected " +
           std::to_string(n) + " x " + std::to_string(n));
  }

  // A condensed S sent as `s` (dense) or `s_sparse` (triplets), not both; returns false when
  // neither is sent.
  bool condensedMatrix(const wire::DenseMatrix& dense, const wire::SparseMatrix& sparse,
                       const std::string& message, unsigned n) const {
    const bool has_dense = dense.rows() != 0 || dense.cols() != 0;
    const bool has_sparse = sparse.rows() != 0 || sparse.cols() != 0;
    if (has_dense && has_sparse) fail(message + ".s and " + message + ".s_sparse are both sent");
    if (!has_dense && dense.values_size() > 0) fail(message + ".s is 0 x 0 but has values");
    if (!has_sparse &&
        (sparse.values_size() > 0 || sparse.row_index_size() > 0 || sparse.col_index_size() > 0))
      fail(message + ".s_sparse is 0 x 0 but has entries");
    if (has_dense) {
      shape(dense.rows(), dense.cols(), n, message + ".s");
      size(dense.values_size(), std::size_t(n) * n, message + ".s.values");
      finite(dense.values(), message + ".s.values");
    }
    if (has_sparse) {
      shape(sparse.rows(), sparse.cols(), n, message + ".s_sparse");
      triplets(sparse, message + ".s_sparse");
    }
    return has_dense || has_sparse;
  }

  void begin(const wire::BeginIncrement& b, const std::string& field) const {
    if (!std::isfinite(b.stroke_increment()) || !std::isfinite(b.pressure_increment()) ||
        !std::isfinite(b.control_increment()))
      fail(field + " has a non-finite trial increment");
    if (!(b.residual_step_fraction() >= 0.02 && b.residual_step_fraction() <= 1.0))
      fail(field + ".residual_step_fraction = " + std::to_string(b.residual_step_fraction()) +
           " outside [0.02, 1]");
  }

  void condensed(const wire::Condensed& c, const std::string& field) const {
    const unsigned n = shape_.interface_dofs, m = shape_.points;
    if (!condensedMatrix(c.s(), c.s_sparse(), field, n) && n > 0)
      fail(field + ".s is 0 x 0 and " + field + ".s_sparse is empty: S is missing");
    size(c.g_size(), n, field + ".g");
    finite(c.g(), field + ".g");
    geometry(c.geometry(), field + ".geometry", n, m);
  }

  void committed(const wire::Committed& c, const std::string& field) const {
    for (const auto& [name, value] : c.summary())
      if (!std::isfinite(value)) fail(field + ".summary['" + name + "'] is not finite");
    if (c.has_next()) condensed(c.next(), field + ".next");
  }

  void body() const {
    const unsigned n = shape_.interface_dofs, m = shape_.points;
    switch (envelope_.body_case()) {
      case wire::Envelope::kHello: {
        const auto& h = envelope_.hello();
        if (h.role().empty()) fail("hello.role is empty");
        // g carries n doubles, and no message exceeds 2 GiB (ZMQ_MAXMSGSIZE): 2^28 at most.
        if (h.interface_dofs() > (1u << 28))
          fail("hello.interface_dofs = " + std::to_string(h.interface_dofs()) +
               " exceeds the 268435456 doubles a message can carry");
        geometry(h.geometry(), "hello.geometry", h.interface_dofs(),
                 static_cast<unsigned>(h.geometry().points_size() / 2));
        if (h.geometry().points_size() % 2) fail("hello.geometry.points has an odd count");
        break;
      }
      case wire::Envelope::kCondensed:
        condensed(envelope_.condensed(), "condensed");
        break;
      case wire::Envelope::kInterfaceIncrement: {
        const auto& i = envelope_.interface_increment();
        size(i.dx_size(), n, "interface_increment.dx");
        finite(i.dx(), "interface_increment.dx");
        if (i.point_forces_size() != 0) size(i.point_forces_size(), 2u * m, "point_forces");
        finite(i.point_forces(), "interface_increment.point_forces");
        break;
      }
      case wire::Envelope::kLimits:
        for (const auto& l : envelope_.limits().limits()) {
          if (!std::isfinite(l.value()) || !(l.value() > 0))
            fail("limits: " + l.kind() + " at " + l.where() + " has value " +
                 std::to_string(l.value()) + ", must be finite and > 0");
          if (!std::isfinite(l.r()) || !std::isfinite(l.z()))
            fail("limits: " + l.kind() + " has a non-finite location");
        }
        for (const auto& [name, value] : envelope_.limits().quantity_increments())
          if (!std::isfinite(value))
            fail("limits.quantity_increments['" + name + "'] is not finite");
        break;
      case wire::Envelope::kBeginIncrement:
        begin(envelope_.begin_increment(), "begin_increment");
        break;
      case wire::Envelope::kCommit:
        if (!(envelope_.commit().r_min() > 0) || !(envelope_.commit().r_min() <= 1))
          fail("commit.r_min = " + std::to_string(envelope_.commit().r_min()) +
               " lies outside (0, 1]");
        if (shape_.known && envelope_.commit().contact_forces_size() != 0)
          size(envelope_.commit().contact_forces_size(), 2u * m, "commit.contact_forces");
        finite(envelope_.commit().contact_forces(), "commit.contact_forces");
        if (envelope_.commit().has_next()) {
          if (envelope_.commit().equilibrium_iteration())
            fail(
                "commit.next is sent with equilibrium_iteration (the next load comes with the "
                "last CorrectionIncrement or the Settle)");
          begin(envelope_.commit().next(), "commit.next");
        }
        break;
      case wire::Envelope::kCorrection: {
        const auto& c = envelope_.correction();
        if (c.g_size() != 0 || c.geometry().points_size() != 0) {  // empty: residual only
          size(c.g_size(), n, "correction.g");
          finite(c.g(), "correction.g");
          geometry(c.geometry(), "correction.geometry", n, m);
        }
        if (!std::isfinite(c.residual_norm())) fail("correction.residual_norm is not finite");
        condensedMatrix(c.s(), c.s_sparse(), "correction", n);  // neither: the increment's S
        if (c.has_committed()) committed(c.committed(), "correction.committed");
        break;
      }
      case wire::Envelope::kCorrectionIncrement: {
        const auto& i = envelope_.correction_increment();
        size(i.dx_size(), n, "correction_increment.dx");
        finite(i.dx(), "correction_increment.dx");
        if (i.contact_forces_size() != 0)
          size(i.contact_forces_size(), 2u * m, "correction_increment.contact_forces");
        finite(i.contact_forces(), "correction_increment.contact_forces");
        if (i.has_next()) {
          if (!i.last()) fail("correction_increment.next is sent without last");
          begin(i.next(), "correction_increment.next");
        }
        break;
      }
      case wire::Envelope::kSettle:
        if (envelope_.settle().contact_forces_size() != 0)
          size(envelope_.settle().contact_forces_size(), 2u * m, "settle.contact_forces");
        finite(envelope_.settle().contact_forces(), "settle.contact_forces");
        if (envelope_.settle().has_next()) begin(envelope_.settle().next(), "settle.next");
        break;
      case wire::Envelope::kCommitted:
        committed(envelope_.committed(), "committed");
        break;
      case wire::Envelope::BODY_NOT_SET:
        fail("the envelope has no body");
      default:
        break;
    }
  }

 private:
  const wire::Envelope& envelope_;
  const PeerShape& shape_;
};

}  // namespace

void checkEnvelope(const wire::Envelope& envelope, const std::string& expected_sender,
                   const PeerShape& shape) {
  const Checker check(envelope, shape);
  if (envelope.protocol_version() != kProtocolVersion)
    check.fail("protocol_version is " + std::to_string(envelope.protocol_version()) +
               ", this build speaks version " + std::to_string(kProtocolVersion) +
               " (rebuild the peer from the same flexdie version)");
  if (!expected_sender.empty() && envelope.sender() != expected_sender)
    check.fail("sender is '" + envelope.sender() + "', expected '" + expected_sender + "'");
  if (!shape.known && envelope.body_case() != wire::Envelope::kHello &&
      envelope.body_case() != wire::Envelope::kWelcome &&
      envelope.body_case() != wire::Envelope::kAbort &&
      envelope.body_case() != wire::Envelope::kFinish &&
      envelope.body_case() != wire::Envelope::kBeginIncrement &&
      envelope.body_case() != wire::Envelope::kCommit)
    check.fail("data arrived before the handshake");
  check.body();
}

}  // namespace flexdie
