#include "core/vehicle/ego_state.hpp"

#include <stdexcept>
#include <string>

namespace occloop {

std::string_view toString(Command c) {
  switch (c) {
    case Command::Left:
      return "left";
    case Command::Forward:
      return "forward";
    case Command::Right:
      return "right";
  }
  return "?";
}

Command commandFromString(std::string_view name) {
  if (name == "left") return Command::Left;
  if (name == "forward") return Command::Forward;
  if (name == "right") return Command::Right;
  throw std::invalid_argument("unknown command '" + std::string(name) + "' (known: left, forward, right)");
}

Command commandFromFinalOffset(double final_y, double threshold_m) {
  if (final_y >= threshold_m) return Command::Left;
  if (final_y <= -threshold_m) return Command::Right;
  return Command::Forward;
}

}  // namespace occloop
