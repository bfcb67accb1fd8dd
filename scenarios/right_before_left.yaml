# An unsignalled right-before-left junction: a car from the right has priority over the ego.
name: right_before_left
seed: 19
duration: 25
net: {generate: {kind: grid, grid_number: 3, grid_length: 200, lanes: 1, sidewalks: false, crossings: false},
      junction_type: right_before_left}
world: {construction_zones_per_km: 0, walkers_per_km: 0, parking_lot_probability: 0}
actors:
  - {id: from_right, type: car, edge: B0B1, route: [B0B1, B1B2], lane: 0, position: 150, speed: 9}
ego: {route: [A1B1, B1C1], lane: 0, position: 140, speed: 9}
tags: [junction]
description: "yield to a car from the right at an unsignalled junction (separates none; right of way)"
criteria: {no_at_fault_collision: true, min_route_completion: 0.5}
