// Private helpers of the mesh readers: a bounds-checked cursor over an in-memory text file that
// counts lines (for "FILE:LINE: reason" errors) and parses numbers with std::from_chars (locale
// independent, no allocation: the readers spend most of their time here).
#pragma once

#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "globe/core/error.h"

namespace globe::detail {

[[noreturn]] inline void fail(const std::string& name, const std::string& message) {
  throw_io_error(name + ": " + message);
}
[[noreturn]] inline void fail_at(const std::string& name, std::int64_t line,
                                 const std::string& message) {
  throw_io_error(name + ":" + std::to_string(line) + ": " + message);
}

class TextCursor {
 public:
  TextCursor(std::string_view text, const std::string& name)
      : p_(text.data()), end_(text.data() + text.size()), name_(name) {}

  bool at_end() const { return p_ >= end_; }
  /// Bytes not yet consumed.
  std::size_t remaining() const { return p_ < end_ ? static_cast<std::size_t>(end_ - p_) : 0; }
  std::int64_t line() const { return line_; }
  const std::string& name() const { return name_; }

  /// Skips spaces, tabs and carriage returns (not newlines).
  void skip_blanks() {
    while (p_ < end_ && (*p_ == ' ' || *p_ == '\t' || *p_ == '\r' || *p_ == '\f' || *p_ == '\v'))
      ++p_;
  }
  /// Skips all whitespace including newlines (counting them).
  void skip_whitespace() {
    while (p_ < end_) {
      char c = *p_;
      if (c == '\n') {
        ++line_;
      } else if (!(c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v')) {
        break;
      }
      ++p_;
    }
  }
  /// Skips whitespace and '#' comments up to the next token.
  void skip_whitespace_and_comments() {
    for (;;) {
      skip_whitespace();
      if (p_ < end_ && *p_ == '#') {
        skip_line();
        continue;
      }
      return;
    }
  }
  bool at_eol() {
    skip_blanks();
    return p_ >= end_ || *p_ == '\n';
  }
  /// Moves past the next newline.
  void skip_line() {
    while (p_ < end_ && *p_ != '\n') ++p_;
    if (p_ < end_) {
      ++p_;
      ++line_;
    }
  }
  /// The next run of non-whitespace characters on this line (empty at end of line).
  std::string_view token() {
    skip_blanks();
    const char* b = p_;
    while (p_ < end_ && !is_space(*p_)) ++p_;
    return std::string_view(b, static_cast<std::size_t>(p_ - b));
  }
  /// Parses a finite double from the current line. Returns false (consuming nothing) if there is
  /// no number; throws for NaN/Inf.
  bool read_double(double& out) {
    skip_blanks();
    const char* b = p_;
    if (b < end_ && *b == '+') ++b;
    auto [ptr, ec] = std::from_chars(b, end_, out, std::chars_format::general);
    if (ec == std::errc::result_out_of_range) {
      fail_at(name_, line_, "number out of range '" + printable_excerpt(token_at(b)) + "'");
    }
    if (ec != std::errc() || (ptr < end_ && !is_space(*ptr) && *ptr != '/')) return false;
    if (!std::isfinite(out)) fail_at(name_, line_, "NaN or infinite coordinate");
    p_ = ptr;
    return true;
  }
  /// Parses an integer; returns false if there is none. Throws on overflow of int64.
  bool read_int(std::int64_t& out) {
    skip_blanks();
    const char* b = p_;
    if (b < end_ && *b == '+') ++b;
    auto [ptr, ec] = std::from_chars(b, end_, out);
    if (ec == std::errc::result_out_of_range) {
      fail_at(name_, line_, "integer out of range '" + printable_excerpt(token_at(b)) + "'");
    }
    if (ec != std::errc() || (ptr < end_ && !is_space(*ptr) && *ptr != '/')) return false;
    p_ = ptr;
    return true;
  }
  /// Reads an integer in the middle of an OBJ corner token ("12/4/7"): no whitespace skipping.
  bool read_int_raw(std::int64_t& out) {
    const char* b = p_;
    if (b < end_ && *b == '+') ++b;
    auto [ptr, ec] = std::from_chars(b, end_, out);
    if (ec == std::errc::result_out_of_range) {
      fail_at(name_, line_, "index out of range '" + printable_excerpt(token_at(b)) + "'");
    }
    if (ec != std::errc()) return false;
    p_ = ptr;
    return true;
  }
  char peek() const { return p_ < end_ ? *p_ : '\0'; }
  void advance() {
    if (p_ < end_) ++p_;
  }
  const char* position() const { return p_; }

  static bool is_space(char c) {
    return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v';
  }

 private:
  std::string_view token_at(const char* b) const {
    const char* e = b;
    while (e < end_ && !is_space(*e) && e - b < 40) ++e;
    return std::string_view(b, static_cast<std::size_t>(e - b));
  }

  const char* p_;
  const char* end_;
  std::string name_;
  std::int64_t line_ = 1;
};

/// True if the buffer looks like binary data (NUL bytes or many control characters in its first
/// 4 KiB): used to say "not a mesh file" instead of a confusing parse error.
inline bool looks_binary(std::string_view bytes) {
  std::size_t n = bytes.size() < 4096 ? bytes.size() : 4096, bad = 0;
  for (std::size_t i = 0; i < n; ++i) {
    unsigned char c = static_cast<unsigned char>(bytes[i]);
    if (c == 0) return true;
    if (c < 8 || (c > 13 && c < 32 && c != 27)) ++bad;
  }
  return n > 0 && bad * 20 > n;
}

/// True if the buffer is empty or only whitespace.
inline bool is_blank(std::string_view bytes) {
  for (char c : bytes)
    if (!TextCursor::is_space(c)) return false;
  return true;
}

}  // namespace globe::detail
