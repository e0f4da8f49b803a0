#include "base/StateFile.hpp"

#include <gtest/gtest.h>

#include "base/StateArchive.hpp"

using namespace flexdie;

// Reference: the published FNV-1a 64 test vectors (offset basis for the empty input); the same
// values are asserted for the Python client's digest (tests/protocol/test_python_client.py).
TEST(StateFile, DigestIsFnv1a64) {
  EXPECT_EQ(contentDigest(""), "cbf29ce484222325");
  EXPECT_EQ(contentDigest("a"), "af63dc4c8601ec8c");
  EXPECT_EQ(contentDigest("foobar"), "85944171f73967e8");
}

// Reference: the header layout the Python client writes (python/flexdie/state_file.py):
// "FLXS", int64 3 (the format version), int64 length of the role, the role (little-endian host);
// its digest is asserted there too.
TEST(StateFile, HeaderOfARoleIsTheOnePythonWrites) {
  const StateWriter state("right");
  const std::string expected = std::string("FLXS") + std::string("\x03\0\0\0\0\0\0\0", 8) +
                               std::string("\x05\0\0\0\0\0\0\0", 8) + "right";
  EXPECT_EQ(state.bytes(), expected);
  EXPECT_EQ(contentDigest(state.bytes()), "40f6e970f07fe90e");
}
