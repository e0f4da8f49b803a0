// libFuzzer harness (FLEXDIE_FUZZ, ./flexdie fuzz): received bytes, see FuzzTargets.hpp.
#include "tests/fuzz/FuzzTargets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  flexdie::fuzzEnvelope(data, size);
  return 0;
}
