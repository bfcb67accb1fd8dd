#pragma once
// FNV-1a (64-bit) for deterministic keys: cache folders, result fingerprints, per-sample seeds,
// tokens from names. Not for anything that must resist collisions on purpose.

#include <cstdint>
#include <string_view>

namespace occloop {

inline constexpr std::uint64_t kFnv1aBasis = 1469598103934665603ULL;

// The hash of `bytes`, continuing from `h` (so that several pieces can be hashed in sequence).
inline std::uint64_t fnv1a64(std::string_view bytes, std::uint64_t h = kFnv1aBasis) {
  for (unsigned char c : bytes) h = (h ^ c) * 1099511628211ULL;
  return h;
}

}  // namespace occloop
