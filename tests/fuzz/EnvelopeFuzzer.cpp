// libFuzzer harness (FLEXDIE_FUZZ, ./flexdie fuzz): received bytes, see FuzzTargets.hpp.
#include <google/protobuf/stubs/logging.h>

#include "tests/fuzz/FuzzTargets.hpp"

// protobuf writes a line to stderr for every string field with invalid UTF-8 it refuses to
// parse ("[libprotobuf ERROR ...] String field ... contains invalid UTF-8"), a good part of the
// inputs: the harness drops its non-fatal log messages. A FATAL one still aborts after the
// (null) handler, so nothing the fuzzer would catch is hidden; the refusal itself, the parse
// returning false, is what the entry function sees either way.
extern "C" int LLVMFuzzerInitialize(int*, char***) {
  google::protobuf::SetLogHandler(nullptr);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  flexdie::fuzzEnvelope(data, size);
  return 0;
}
