// The entry functions of the fuzz harnesses (./flexdie fuzz, docs/protocol.md "Fuzzing"): bytes
// from a stranger or a broken peer, handled as the receiver handles them. Each returns normally for
// every input; a crash, a hang, a leak or an exception other than UserError is a finding. The
// libFuzzer harnesses (EnvelopeFuzzer.cpp, SceneFuzzer.cpp) call them, and the corpus test
// (FuzzCorpusTest.cpp) feeds them the seed corpora and every regression input in the normal build.
#pragma once

#include <cstddef>
#include <cstdint>

namespace flexdie {

// A received message: the size limit, Envelope decoding, MessageCheck against the shape of a
// peer before the handshake and after it (n = 2, m = 3), then the conversion of what passed
// the check into the plain structs, as RemoteParticipant and ParticipantClient do.
void fuzzEnvelope(const std::uint8_t* data, std::size_t size);

// A scene file: the coupler's scene loader, then the body readers of flexdie's participants
// (sheet, die, spring chain) for every role the scene names.
void fuzzScene(const std::uint8_t* data, std::size_t size);

}  // namespace flexdie
