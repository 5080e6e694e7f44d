// SPDX-License-Identifier: MIT
#pragma once
#include <cstddef>
#include <cstdint>
#include <cstring>

namespace xcsrr {

// Running hash of real values by their bit patterns (FNV-1a steps with a shift mix);
// 0.0 and -0.0 hash alike, as == treats them. For exact-identity tables.
struct ValueHash {
  std::uint64_t h = 1469598103934665603ULL;
  void add(double v) {
    if (v == 0.0) v = 0.0;
    std::uint64_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    h = (h ^ bits) * 1099511628211ULL;
    h ^= h >> 29;
  }
};

// Bucket count of a hash table: the smallest power of two >= max(16, n).
inline std::size_t hash_buckets(std::size_t n) {
  std::size_t b = 16;
  while (b < n) b <<= 1;
  return b;
}

}  // namespace xcsrr
