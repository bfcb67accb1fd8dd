#pragma once
// The values a numeric setting may take, declared where a config struct lists the field:
//
//   a("dt", dt, Domain::positive());                    // (0, inf)
//   a("val_fraction", f, Domain::fraction());           // [0, 1]
//   a("speed", range, Domain::nonNegative().ordered()); // [min, max], 0 <= min <= max
//   a("num_samples", n, Domain::closed(1, 100000));     // a cap where a value sizes an allocation
//
// The loader reports a value outside as "<file>:<line>: key '<key>': <value>, allowed <domain>".
// A domain applies to a number, to every element of a list or array of numbers, and to an
// optional's value when it has one. Every floating-point setting must be finite, declared or not.

#include <cmath>
#include <limits>
#include <string>

namespace occloop {

struct Domain {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false, hi_open = false;
  bool ordered_pair = false;  // a [min, max] pair: min <= max

  static Domain positive() { return {0.0, std::numeric_limits<double>::infinity(), true, false}; }
  static Domain nonNegative() { return atLeast(0.0); }
  static Domain atLeast(double lo) { return {lo, std::numeric_limits<double>::infinity(), false, false}; }
  static Domain closed(double lo, double hi) { return {lo, hi, false, false}; }
  static Domain halfOpen(double lo, double hi) { return {lo, hi, false, true}; }  // [lo, hi)
  static Domain openClosed(double lo, double hi) { return {lo, hi, true, false}; }  // (lo, hi]
  static Domain fraction() { return closed(0.0, 1.0); }
  static Domain any() { return {}; }
  // The same for both ends of a [min, max] pair, which must also hold min <= max.
  Domain ordered() const {
    Domain d = *this;
    d.ordered_pair = true;
    return d;
  }

  bool contains(double v) const {
    if (std::isnan(v)) return false;
    const bool above = lo_open ? v > lo : v >= lo;
    const bool below = hi_open ? v < hi : v <= hi;
    return above && below;
  }
  std::string describe() const;  // e.g. "> 0", "0 .. 1", "[0, 5)", ">= 1"
};

}  // namespace occloop
