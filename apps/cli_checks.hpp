#pragma once
// Checks for numeric command-line options. CLI11's own Range and PositiveNumber let NaN through
// (every comparison with NaN is false); these refuse it, and say the allowed values in the same
// words as the config domains (core/config/domain.hpp): "--speed: nan, allowed 0 .. 100".

#include <CLI/CLI.hpp>
#include <cmath>
#include <string>

#include "core/config/domain.hpp"
#include "core/geometry/transform.hpp"

namespace occloop::apps {

inline CLI::Validator inDomain(const Domain& domain) {
  return CLI::Validator(
      [domain](std::string& text) -> std::string {
        double v = 0.0;
        try {
          std::size_t used = 0;
          v = std::stod(text, &used);
          if (used != text.size()) return text + " is not a number";
        } catch (const std::exception&) {
          return text + " is not a number";
        }
        if (!std::isfinite(v) || !domain.contains(v)) return text + ", allowed " + domain.describe();
        return "";
      },
      domain.describe());
}

// A pose given on the command line: 'x,y,z,yaw_deg' or 'x,y,z,qw,qx,qy,qz' (a unit quaternion within
// 1e-3). Throws std::invalid_argument naming `option` and the text for anything else.
SE3 parsePoseText(const std::string& text, const std::string& option);

// The same as a CLI11 check, so a bad pose is refused while the command line is read.
inline CLI::Validator poseText() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        try {
          parsePoseText(text, "");
        } catch (const std::invalid_argument& e) {
          return e.what();
        }
        return "";
      },
      "POSE");
}

// Every text option and positional of `app` and its subcommands refuses an empty value: a path or a
// name given as '' is a typo, never a choice (the defaults are what leaving an option out gives).
inline void refuseEmptyText(CLI::App& app) {
  for (CLI::Option* opt : app.get_options()) {
    if (opt->get_type_name().rfind("TEXT", 0) != 0) continue;
    opt->check(
        CLI::Validator([](std::string& text) { return text.empty() ? std::string("an empty value") : ""; },
                       "", "non-empty"));
  }
  for (CLI::App* sub : app.get_subcommands({})) refuseEmptyText(*sub);
}

}  // namespace occloop::apps
