// Adaptive binary range coder (the carry-propagating low/range scheme of Martin 1979 as used by
// LZMA): 15-bit probabilities adapted by 1/32 of the error after each bit. The decoder reads
// zeros past the end of its input and counts them, so a truncated stream decodes its prefix and
// the caller stops once overrun() is set.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

namespace globe::detail {

constexpr int kProbBits = 15;
constexpr std::uint16_t kProbHalf = 1u << (kProbBits - 1);
constexpr int kAdaptShift = 5;

class RangeEncoder {
 public:
  void encode(std::uint16_t& p, int bit) {
    const std::uint32_t bound = (range_ >> kProbBits) * p;
    if (bit == 0) {
      range_ = bound;
      p = static_cast<std::uint16_t>(p + (((1u << kProbBits) - p) >> kAdaptShift));
    } else {
      low_ += bound;
      range_ -= bound;
      p = static_cast<std::uint16_t>(p - (p >> kAdaptShift));
    }
    normalize();
  }
  void encode_direct(int bit) {
    range_ >>= 1;
    if (bit) low_ += range_;
    normalize();
  }
  /// Bytes the stream would have if flushed now.
  std::size_t size_if_flushed() const { return out_.size() + cache_size_ + 4 - skip_; }
  /// Flushes and returns the stream (the coder must not be used afterwards).
  std::vector<std::uint8_t> finish() {
    for (int i = 0; i < 5; ++i) shift_low();
    return std::move(out_);
  }

 private:
  void normalize() {
    while (range_ < (1u << 24)) {
      range_ <<= 8;
      shift_low();
    }
  }
  void shift_low() {
    if (static_cast<std::uint32_t>(low_) < 0xFF000000u || (low_ >> 32) != 0) {
      const std::uint8_t carry = static_cast<std::uint8_t>(low_ >> 32);
      std::uint8_t temp = cache_;
      do {
        // The scheme's first byte is always 0: leave it out of the stream.
        if (skip_)
          skip_ = 0;
        else
          out_.push_back(static_cast<std::uint8_t>(temp + carry));
        temp = 0xFF;
      } while (--cache_size_ != 0);
      cache_ = static_cast<std::uint8_t>(low_ >> 24);
    }
    ++cache_size_;
    low_ = (low_ & 0x00FFFFFFu) << 8;
  }
  std::uint64_t low_ = 0;
  std::uint32_t range_ = 0xFFFFFFFFu;
  std::uint8_t cache_ = 0;
  std::uint64_t cache_size_ = 1;
  int skip_ = 1;
  std::vector<std::uint8_t> out_;
};

class RangeDecoder {
 public:
  explicit RangeDecoder(std::span<const std::uint8_t> in) : in_(in) {
    for (int i = 0; i < 4; ++i) code_ = (code_ << 8) | next();
  }
  int decode(std::uint16_t& p) {
    const std::uint32_t bound = (range_ >> kProbBits) * p;
    int bit;
    if (code_ < bound) {
      range_ = bound;
      p = static_cast<std::uint16_t>(p + (((1u << kProbBits) - p) >> kAdaptShift));
      bit = 0;
    } else {
      code_ -= bound;
      range_ -= bound;
      p = static_cast<std::uint16_t>(p - (p >> kAdaptShift));
      bit = 1;
    }
    normalize();
    return bit;
  }
  int decode_direct() {
    range_ >>= 1;
    int bit = 0;
    if (code_ >= range_) {
      code_ -= range_;
      bit = 1;
    }
    normalize();
    return bit;
  }
  /// True once the decoder needed a byte beyond its input: symbols from here on are not data.
  bool overrun() const { return pos_ > in_.size(); }
  std::size_t consumed() const { return pos_ < in_.size() ? pos_ : in_.size(); }

 private:
  std::uint8_t next() {
    const std::uint8_t b = pos_ < in_.size() ? in_[pos_] : 0;
    ++pos_;
    return b;
  }
  void normalize() {
    while (range_ < (1u << 24)) {
      range_ <<= 8;
      code_ = (code_ << 8) | next();
    }
  }
  std::span<const std::uint8_t> in_;
  std::size_t pos_ = 0;
  std::uint32_t code_ = 0;
  std::uint32_t range_ = 0xFFFFFFFFu;
};

}  // namespace globe::detail
