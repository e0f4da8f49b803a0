// The fuzz harnesses' entry functions (FuzzTargets.hpp) on their seed corpora and on every
// regression input (tests/fuzz/regressions/), in the normal build: each input returns normally.
// The seeds themselves are valid (every envelope seed passes MessageCheck for the harness's
// shape, every scene seed loads), so the fuzzer starts past the checks.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "protocol/MessageCheck.hpp"
#include "protocol/SceneLoader.hpp"
#include "tests/fixtures/TestTree.hpp"
#include "tests/fuzz/FuzzTargets.hpp"

using namespace flexdie;
namespace fs = std::filesystem;

namespace {

fs::path sourceTree() {
  return flexdie::test::sourceTree();
}

std::string contents(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

// The regular files under each folder (recursively), sorted.
std::vector<fs::path> filesUnder(std::initializer_list<fs::path> folders, const std::string& ext) {
  std::vector<fs::path> files;
  for (const auto& folder : folders) {
    if (!fs::exists(folder)) continue;
    for (const auto& entry : fs::recursive_directory_iterator(folder))
      if (entry.is_regular_file() && (ext.empty() || entry.path().extension() == ext))
        files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

void feed(void (*target)(const std::uint8_t*, std::size_t), const std::string& bytes) {
  target(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
}

TEST(FuzzCorpus, EnvelopeSeedsAreValidAndEveryInputReturns) {
  const auto seeds = filesUnder({sourceTree() / "tests/fuzz/corpus/envelope"}, "");
  ASSERT_GE(seeds.size(), 14u) << "one seed per body type (make_envelope_corpus.py)";
  for (const auto& file : seeds) {
    const std::string bytes = contents(file);
    wire::Envelope e;
    ASSERT_TRUE(e.ParseFromString(bytes)) << file;
    EXPECT_NO_THROW(checkEnvelope(e, "", PeerShape{2, 3, true})) << file;
    feed(fuzzEnvelope, bytes);
  }
  for (const auto& file : filesUnder({sourceTree() / "tests/fuzz/regressions/envelope"}, ""))
    EXPECT_NO_THROW(feed(fuzzEnvelope, contents(file))) << file;
}

TEST(FuzzCorpus, SceneSeedsLoadAndEveryInputReturns) {
  const auto seeds =
      filesUnder({sourceTree() / "cases", sourceTree() / "tests/integration/scenes"}, ".textproto");
  ASSERT_GE(seeds.size(), 10u);
  for (const auto& file : seeds) {
    const std::string text = contents(file);
    if (file.filename() != "mistyped_field.textproto")  // the one meant to fail, in its body
      EXPECT_NO_THROW(parseScene(text, file.string())) << file;
    feed(fuzzScene, text);
  }
  for (const auto& file : filesUnder({sourceTree() / "tests/fuzz/regressions/scene"}, ""))
    EXPECT_NO_THROW(feed(fuzzScene, contents(file))) << file;
}

}  // namespace
