#pragma once
// A nuScenes token held compactly: 32 lower-case hex characters as 16 bytes, or a short literal
// (visibility tokens are "1".."4"). The empty token ("" at the ends of prev/next chains) is
// Token{}. Converting back gives exactly the original text.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>

namespace occloop::nuscenes {

class Token {
 public:
  Token() = default;
  // nullopt for text that is neither 32 lower-case hex characters nor at most 16 characters.
  static std::optional<Token> parse(std::string_view text);
  // Like parse, but throws std::invalid_argument naming the text.
  static Token fromString(std::string_view text);
  // A deterministic token from a name (for writers): 32 hex chars of a 128-bit hash of `name`.
  static Token fromName(std::string_view name);

  bool empty() const { return kind_ == Kind::Empty; }
  std::string str() const;

  friend bool operator==(const Token&, const Token&) = default;
  friend auto operator<=>(const Token& a, const Token& b) {
    if (a.kind_ != b.kind_) return a.kind_ <=> b.kind_;
    if (a.hi_ != b.hi_) return a.hi_ <=> b.hi_;
    return a.lo_ <=> b.lo_;
  }
  std::size_t hash() const { return std::hash<std::uint64_t>{}(hi_ * 0x9e3779b97f4a7c15ULL ^ lo_ ^ std::uint64_t(kind_)); }

 private:
  enum class Kind : std::uint8_t { Empty = 0, Hex = 1, Literal = 2 };
  std::uint64_t hi_ = 0, lo_ = 0;
  Kind kind_ = Kind::Empty;
  std::uint8_t literal_size_ = 0;
};

}  // namespace occloop::nuscenes

template <>
struct std::hash<occloop::nuscenes::Token> {
  std::size_t operator()(const occloop::nuscenes::Token& t) const { return t.hash(); }
};
