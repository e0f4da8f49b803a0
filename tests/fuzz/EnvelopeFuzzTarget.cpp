#include "base/Error.hpp"
#include "protocol/MessageCheck.hpp"
#include "protocol/MessageConversion.hpp"
#include "protocol/MessageSizeLimit.hpp"
#include "protocol/WireConversion.hpp"
#include "tests/fuzz/FuzzTargets.hpp"

namespace flexdie {
namespace {

// What the receiver reads out of a checked message (protocol/RemoteParticipant.cpp,
// ParticipantClient.cpp).
void convert(const wire::Envelope& e) {
  const long k = static_cast<long>(e.increment());
  switch (e.body_case()) {
    case wire::Envelope::kBeginIncrement:
      (void)fromWire(e.begin_increment(), k);
      break;
    case wire::Envelope::kCondensed:
      (void)fromWire(e.condensed());
      break;
    case wire::Envelope::kInterfaceIncrement:
      (void)fromWire(e.interface_increment());
      break;
    case wire::Envelope::kLimits:
      (void)fromWire(e.limits());
      break;
    case wire::Envelope::kCommit:
      (void)fromWire(e.commit(), k);
      break;
    case wire::Envelope::kCorrectionIncrement:
      (void)fromWire(e.correction_increment(), k);
      break;
    case wire::Envelope::kSettle:
      (void)fromWire(e.settle(), k);
      break;
    case wire::Envelope::kCommitted:
      (void)fromWire(e.committed());
      break;
    case wire::Envelope::kCorrection:
      (void)fromWire(e.correction());
      break;
    default:  // Hello, Welcome, Finish, Abort: read field by field, nothing to convert
      break;
  }
}

}  // namespace

void fuzzEnvelope(const std::uint8_t* data, std::size_t size) {
  wire::Envelope e;  // decoded once, for the first shape whose size limit the bytes pass
  bool decoded = false;
  for (const PeerShape& shape : {PeerShape{}, PeerShape{2, 3, true}}) {
    if (size > messageSizeLimit(shape)) continue;
    if (!decoded && !e.ParseFromArray(data, static_cast<int>(size))) return;
    decoded = true;
    try {
      checkEnvelope(e, "", shape);
      if (shape.known) convert(e);
    } catch (const UserError&) {  // refused with a diagnostic: the expected outcome
    }
  }
}

}  // namespace flexdie
