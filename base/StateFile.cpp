#include "base/StateFile.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "base/Error.hpp"

namespace flexdie {
namespace {

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw UserError("checkpoint file " + path + ": " + what + " (" + std::strerror(errno) +
                  "); check the output folder's free space and permissions");
}

void writeAll(int fd, const char* data, std::size_t size, const std::string& path) {
  while (size > 0) {
    const ssize_t n = ::write(fd, data, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) fail(path, "write failed");
    data += n;
    size -= std::size_t(n);
  }
}

bool killHookFor(const std::string& path) {
  const char* hook = std::getenv("FLEXDIE_TEST_KILL_DURING_CHECKPOINT");
  return hook && *hook && path.find(hook) != std::string::npos;
}

void syncFolder(const std::string& folder) {
  const int fd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

}  // namespace

std::string contentDigest(const std::string& bytes) {
  std::uint64_t h = 14695981039346656037ull;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(h));
  return text;
}

StateFileInfo writeStateFile(const std::string& path, const std::string& bytes) {
  const std::filesystem::path target(path);
  std::filesystem::create_directories(target.parent_path());
  const std::string temporary = path + ".tmp";
  const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) fail(temporary, "cannot create");
  if (killHookFor(path)) {
    writeAll(fd, bytes.data(), bytes.size() / 2, temporary);
    ::fsync(fd);
    std::raise(SIGKILL);
  }
  writeAll(fd, bytes.data(), bytes.size(), temporary);
  if (::fsync(fd) != 0) fail(temporary, "fsync failed");
  ::close(fd);
  if (std::rename(temporary.c_str(), path.c_str()) != 0) fail(path, "rename failed");
  syncFolder(target.parent_path().string());
  return {static_cast<std::int64_t>(bytes.size()), contentDigest(bytes)};
}

std::string readStateFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw UserError("checkpoint file " + path + " cannot be read");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace flexdie
