// libFuzzer harness (FLEXDIE_FUZZ, ./flexdie fuzz): scene file text, see FuzzTargets.hpp.
#include "tests/fuzz/FuzzTargets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  flexdie::fuzzScene(data, size);
  return 0;
}
