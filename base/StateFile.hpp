// A checkpoint's files on disk (docs/protocol.md, "Checkpoint and restart"): written atomically
// -- to "<path>.tmp", fsync, rename over <path>, fsync of the folder -- so that a crash leaves
// either the whole new file or none, and named by their size and FNV-1a 64-bit digest, which the
// manifest lists and the restart checks.
//
// Test hook: when the environment variable FLEXDIE_TEST_KILL_DURING_CHECKPOINT is a non-empty
// part of <path>, the process kills itself (SIGKILL) half-way through writing that file.
#pragma once

#include <cstdint>
#include <string>

namespace flexdie {

struct StateFileInfo {
  std::int64_t bytes = 0;
  std::string digest;  // FNV-1a 64, 16 hexadecimal digits
};

// FNV-1a 64 of `bytes`, as 16 hexadecimal digits.
std::string contentDigest(const std::string& bytes);
// Writes `bytes` to `path` atomically (creating its folder); UserError naming the path on failure.
StateFileInfo writeStateFile(const std::string& path, const std::string& bytes);
// The whole file; UserError naming the path when it cannot be read.
std::string readStateFile(const std::string& path);

}  // namespace flexdie
