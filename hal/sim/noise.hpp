// Counter-based hashing for deterministic texture and sensor noise (same seed, same frame, same pixels).
#pragma once
#include <cstdint>

namespace gd::sim {

constexpr std::uint32_t hash_u32(std::uint32_t x) {
  x ^= x >> 16; x *= 0x7feb352dU; x ^= x >> 15; x *= 0x846ca68bU; x ^= x >> 16;
  return x;
}
constexpr std::uint32_t hash2(int a, int b, std::uint32_t salt) {
  return hash_u32(static_cast<std::uint32_t>(a) * 0x9E3779B1U ^ hash_u32(static_cast<std::uint32_t>(b) + salt * 0x85EBCA77U));
}
// Uniform in [-1, 1).
inline float hash_signed(std::uint32_t h) { return static_cast<float>(h >> 8) * (2.0f / 16777216.0f) - 1.0f; }

inline std::uint64_t splitmix64(std::uint64_t& s) {
  std::uint64_t z = (s += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

// Seeds that differ by one must not give overlapping splitmix sequences (their states step by the same gamma).
inline std::uint64_t hash_seed(std::uint64_t seed) {
  std::uint64_t s = seed * 0xD1342543DE82EF95ULL + 0x2545F4914F6CDD1DULL;
  return splitmix64(s);
}

}  // namespace gd::sim
