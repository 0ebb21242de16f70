#pragma once
// Internal to core/src/io: the checksum that lets a checkpoint tell a damaged byte from a
// good one (checkpoint_writer.hpp). FNV-1a over 64-bit little-endian words, then the tail
// bytes and the length: each step h -> (h ^ w) * p with p odd is a bijection of h for a fixed
// word, so a change of any one word (any byte flip) always changes the result; several changed
// words go unnoticed with probability about 2^-64. Some GB/s: a checkpoint of 17 M particles
// (2.7 GB) adds about a second.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>

namespace sph::io::detail {

class Checksum {
 public:
  void add(const void* data, std::size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    std::size_t i = 0;
    for (; i + 8 <= n; i += 8) {
      std::uint64_t w = 0;
      std::memcpy(&w, p + i, 8);  // little-endian hosts (x86-64, aarch64): the file's byte order
      mix(w);
    }
    std::uint64_t tail = 0;
    std::memcpy(&tail, p + i, n - i);
    mix(tail);
    mix(static_cast<std::uint64_t>(n));
  }
  void add(const std::string& text) { add(text.data(), text.size()); }
  template <class T>
  void add_value(const T& v) {
    add(&v, sizeof v);
  }
  /// 16 hex digits.
  std::string hex() const {
    char out[17];
    std::snprintf(out, sizeof out, "%016llx", static_cast<unsigned long long>(h_));
    return out;
  }

 private:
  void mix(std::uint64_t w) { h_ = (h_ ^ w) * 0x100000001b3ull; }
  std::uint64_t h_ = 0xcbf29ce484222325ull;
};

}  // namespace sph::io::detail
