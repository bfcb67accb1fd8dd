#include "core/formats/nuscenes/token.hpp"

#include "core/math/hash.hpp"

#include <cstring>
#include <stdexcept>

namespace occloop::nuscenes {
namespace {
int hexValue(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

// SplitMix64, to spread a name's FNV-1a hash over 128 bits.
std::uint64_t mix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}
}  // namespace

std::optional<Token> Token::parse(std::string_view text) {
  Token t;
  if (text.empty()) return t;
  if (text.size() == 32) {
    std::uint64_t hi = 0, lo = 0;
    bool hex = true;
    for (int i = 0; i < 32 && hex; ++i) {
      const int v = hexValue(text[i]);
      if (v < 0) {
        hex = false;
        break;
      }
      if (i < 16) {
        hi = (hi << 4) | std::uint64_t(v);
      } else {
        lo = (lo << 4) | std::uint64_t(v);
      }
    }
    if (hex) {
      t.hi_ = hi;
      t.lo_ = lo;
      t.kind_ = Kind::Hex;
      return t;
    }
  }
  if (text.size() > 16) return std::nullopt;
  char buf[16] = {};
  std::memcpy(buf, text.data(), text.size());
  std::memcpy(&t.hi_, buf, 8);
  std::memcpy(&t.lo_, buf + 8, 8);
  t.kind_ = Kind::Literal;
  t.literal_size_ = static_cast<std::uint8_t>(text.size());
  return t;
}

Token Token::fromString(std::string_view text) {
  auto t = parse(text);
  if (!t) throw std::invalid_argument("'" + std::string(text) + "' is not a nuScenes token");
  return *t;
}

Token Token::fromName(std::string_view name) {
  const std::uint64_t h = fnv1a64(name);
  Token t;
  t.hi_ = mix(h);
  t.lo_ = mix(h ^ 0x5bd1e995u);
  t.kind_ = Kind::Hex;
  return t;
}

std::string Token::str() const {
  switch (kind_) {
    case Kind::Empty:
      return {};
    case Kind::Hex: {
      static const char* kDigits = "0123456789abcdef";
      std::string s(32, '0');
      for (int i = 0; i < 16; ++i) s[15 - i] = kDigits[(hi_ >> (4 * i)) & 0xf];
      for (int i = 0; i < 16; ++i) s[31 - i] = kDigits[(lo_ >> (4 * i)) & 0xf];
      return s;
    }
    case Kind::Literal: {
      char buf[16];
      std::memcpy(buf, &hi_, 8);
      std::memcpy(buf + 8, &lo_, 8);
      return std::string(buf, literal_size_);
    }
  }
  return {};
}

}  // namespace occloop::nuscenes
