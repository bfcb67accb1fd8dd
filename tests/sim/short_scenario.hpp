#pragma once
// A short straight road with one car ahead (3 s), for running parts of the closed loop quickly.

#include "sim/closedloop/scenario.hpp"
#include "tests/support/test_support.hpp"

namespace occloop::testing {

inline BuiltScenario shortScenario(const TempDir& dir) {
  writeText(dir / "short.yaml",
            "name: short\nseed: 4\nduration: 3\n"
            "net: {generate: {kind: grid, grid_number: 2, grid_length: 150, lanes: 1, sidewalks: false, crossings: false}}\n"
            "world: {construction_zones_per_km: 0, walkers_per_km: 0}\n"
            "actors: [{id: lead, type: car, edge: A0B0, lane: 0, position: 60, speed: 6}]\n"
            "ego: {route: [A0B0], position: 20, speed: 6}\n");
  return buildScenario(loadScenario(dir / "short.yaml"), dir / "short.yaml", dir / "work");
}

}  // namespace occloop::testing
