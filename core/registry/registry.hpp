#pragma once
// A name -> factory table for interchangeable parts (planners, cost terms, samplers, ...).
// Registries are filled by explicit register* functions called by the app and the tests (no
// static self-registration, which the linker drops from static libraries). Asking for an unknown
// name throws std::invalid_argument listing the known names.

#include <fmt/format.h>

#include <functional>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/config/domain.hpp"

namespace occloop {

template <class Factory>
class Registry {
 public:
  explicit Registry(std::string kind) : kind_(std::move(kind)) {}

  // Adds or replaces (re-registering the same name is harmless, so register* may run twice).
  void add(const std::string& name, Factory factory) { factories_[name] = std::move(factory); }
  bool contains(const std::string& name) const { return factories_.count(name) > 0; }
  std::vector<std::string> names() const {
    std::vector<std::string> out;
    for (const auto& [n, f] : factories_) out.push_back(n);
    return out;
  }
  const Factory& get(const std::string& name) const {
    auto it = factories_.find(name);
    if (it == factories_.end()) {
      const std::string known = fmt::format("{}", fmt::join(names(), ", "));
      throw std::invalid_argument("unknown " + kind_ + " '" + name + "' (known: " + (known.empty() ? "none" : known) +
                                  ")");
    }
    return it->second;
  }
  const std::string& kind() const { return kind_; }

 private:
  std::string kind_;
  std::map<std::string, Factory> factories_;
};

// Reads named numeric parameters of a component, rejecting unknown keys.
class ParamReader {
 public:
  ParamReader(const std::map<std::string, double>& params, std::string owner) : params_(params), owner_(std::move(owner)) {}
  double get(const std::string& key, double fallback) {
    known_.push_back(key);
    auto it = params_.find(key);
    return it == params_.end() ? fallback : it->second;
  }
  // The same within `domain`: a value outside throws std::invalid_argument naming the owner, the
  // key, the value and the domain.
  double get(const std::string& key, double fallback, const Domain& domain) {
    const double v = get(key, fallback);
    if (!domain.contains(v)) {
      throw std::invalid_argument(fmt::format("{}: parameter '{}': {}, allowed {}", owner_, key, v, domain.describe()));
    }
    return v;
  }
  // Throws std::invalid_argument naming the owner, the unknown key and the known ones.
  void finish() const {
    for (const auto& [k, v] : params_) {
      bool ok = false;
      for (const auto& n : known_) ok = ok || n == k;
      if (!ok) {
        const std::string known = fmt::format("{}", fmt::join(known_, ", "));
        throw std::invalid_argument(owner_ + ": unknown parameter '" + k + "' (known: " +
                                    (known.empty() ? "none" : known) + ")");
      }
    }
  }

 private:
  const std::map<std::string, double>& params_;
  std::string owner_;
  std::vector<std::string> known_;
};

}  // namespace occloop
