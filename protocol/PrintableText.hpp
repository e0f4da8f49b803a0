// Bytes from a peer made safe to print and to store in run.json (valid UTF-8): printable ASCII
// as it is, every other byte as \xNN, at most `limit` bytes of the input shown.
#pragma once

#include <cstdio>
#include <string>
#include <string_view>

namespace flexdie {

inline std::string printableText(std::string_view bytes, std::size_t limit = 200) {
  std::string out;
  for (std::size_t i = 0; i < bytes.size() && i < limit; ++i) {
    const auto c = static_cast<unsigned char>(bytes[i]);
    if (c >= 0x20 && c < 0x7f && c != '\\') {
      out += char(c);
    } else {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02x", c);
      out += hex;
    }
  }
  if (bytes.size() > limit) out += "... (" + std::to_string(bytes.size()) + " bytes)";
  return out;
}

}  // namespace flexdie
