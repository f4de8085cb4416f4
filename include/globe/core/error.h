// globe's single exception type. Library code throws globe::Error with a message a user can act
// on ("bunny.obj: 3 boundary loops (12, 40, 7 edges); fill holes or pass --holes"); the CLI prints
// what() as one line on stderr and exits non-zero. Non-convergence is reported in Result structs,
// never thrown.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>

namespace globe {

enum class ErrorKind {
  InvalidInput,    ///< the input cannot be processed as given (topology, bad values, bad options)
  IoError,         ///< a file could not be read, parsed or written
  NumericalError,  ///< an internal numerical failure (never expected; report it)
};

class Error : public std::runtime_error {
 public:
  Error(ErrorKind kind, const std::string& message) : std::runtime_error(message), kind_(kind) {}
  ErrorKind kind() const noexcept { return kind_; }

 private:
  ErrorKind kind_;
};

/// Input text as a message may quote it: at most `max_bytes` bytes of `text` (then "..."), with
/// every byte that is not printable ASCII (below 0x20, 0x7f and above, and the backslash) written
/// as \xNN, so a corrupt or binary file never sends control bytes to a terminal or a log.
inline std::string printable_excerpt(std::string_view text, std::size_t max_bytes = 40) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string out;
  const std::size_t n = text.size() < max_bytes ? text.size() : max_bytes;
  for (std::size_t i = 0; i < n; ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c >= 0x20 && c < 0x7f && c != '\\') {
      out.push_back(static_cast<char>(c));
    } else {
      out += "\\x";
      out.push_back(kHex[c >> 4]);
      out.push_back(kHex[c & 15]);
    }
  }
  if (text.size() > max_bytes) out += "...";
  return out;
}

[[noreturn]] inline void throw_invalid_input(const std::string& message) {
  throw Error(ErrorKind::InvalidInput, message);
}
[[noreturn]] inline void throw_io_error(const std::string& message) {
  throw Error(ErrorKind::IoError, message);
}
[[noreturn]] inline void throw_numerical_error(const std::string& message) {
  throw Error(ErrorKind::NumericalError, message);
}

}  // namespace globe
