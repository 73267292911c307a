// Errors in what the user asked for (exit code 2), as opposed to failures at run time (exit 1).
//
// Every message is one line that names the option (or key, with its file and line), the value
// given and what is allowed: "option 'hold' = '-1': must be a number in [0, 3600]".
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>

namespace quadtune {

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// `text` in single quotes, fit for a one-line message: control bytes (a newline included) are
// written as \xNN and a value longer than 100 bytes is cut with "...".
inline std::string quote(std::string_view text) {
  constexpr std::size_t kShown = 100;
  constexpr char kHex[] = "0123456789abcdef";
  std::string out = "'";
  for (std::size_t i = 0; i < text.size() && i < kShown; ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c < 0x20 || c == 0x7f) {
      out += "\\x";
      out += kHex[c >> 4];
      out += kHex[c & 0xf];
    } else {
      out += static_cast<char>(c);
    }
  }
  if (text.size() > kShown) out += "...";
  return out + "'";
}

// `text` as one word of a POSIX shell command, in single quotes.
inline std::string shell_quote(std::string_view text) {
  std::string out = "'";
  for (const char c : text) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

// A message made safe for one line of stderr: control bytes written as \xNN.
inline std::string one_line(std::string_view message) {
  std::string out;
  for (const char c : message) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f) {
      constexpr char kHex[] = "0123456789abcdef";
      out += "\\x";
      out += kHex[u >> 4];
      out += kHex[u & 0xf];
    } else {
      out += c;
    }
  }
  return out;
}

}  // namespace quadtune
