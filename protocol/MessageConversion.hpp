// The coupling messages of base/CouplingMessages.hpp to and from their wire form
// (proto/coupling.proto): the coupler's side (RemoteParticipant) and the participant's side
// (ParticipantClient) convert with the same functions. Doubles travel bit for bit; a condensed S
// goes dense or as triplets (WireConversion.hpp), exact either way.
#pragma once

#include "base/CouplingMessages.hpp"
#include "coupling.pb.h"

namespace flexdie {

void toWire(const IncrementLoad& load, wire::BeginIncrement& out);
// `increment`: the increment the load belongs to (the envelope's, or k + 1 for a `next`).
IncrementLoad fromWire(const wire::BeginIncrement& in, long increment);
void toWire(const CondensedSystem& system, wire::Condensed& out);
CondensedSystem fromWire(const wire::Condensed& in);
void toWire(const Recovery& recovery, wire::Limits& out);
Recovery fromWire(const wire::Limits& in);
void toWire(const InterfaceIncrement& answer, wire::InterfaceIncrement& out);
InterfaceIncrement fromWire(const wire::InterfaceIncrement& in);

// The orders that may carry a `next` load take the envelope's increment k (the load is k + 1's).
void toWire(const CommitOrder& order, wire::Commit& out);
CommitOrder fromWire(const wire::Commit& in, long increment);
void toWire(const CorrectionIncrement& correction, wire::CorrectionIncrement& out);
CorrectionIncrement fromWire(const wire::CorrectionIncrement& in, long increment);
void toWire(const SettleOrder& order, wire::Settle& out);
SettleOrder fromWire(const wire::Settle& in, long increment);

void toWire(const CommittedAnswer& answer, wire::Committed& out);
CommittedAnswer fromWire(const wire::Committed& in);
// Residual only (CorrectionAnswer::residualOnly()): g and geometry stay empty on the wire.
void toWire(const CorrectionAnswer& answer, wire::Correction& out);
CorrectionAnswer fromWire(const wire::Correction& in);

}  // namespace flexdie
