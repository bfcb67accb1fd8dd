# The ego turns left at a priority junction across oncoming traffic that goes straight: it must
# wait for the gap.
name: unprotected_left
seed: 13
duration: 30
net: {generate: {kind: grid, grid_number: 3, grid_length: 200, lanes: 1, sidewalks: false, crossings: false},
      junction_type: priority}
world: {construction_zones_per_km: 0, walkers_per_km: 0, parking_lot_probability: 0}
actors:
  - {id: oncoming_1, type: car, edge: C1B1, route: [C1B1, B1A1], lane: 0, position: 60, speed: 10}
  - {id: oncoming_2, type: car, edge: C1B1, route: [C1B1, B1A1], lane: 0, position: 20, speed: 10, depart: 2}
  - {id: oncoming_3, type: truck, edge: C1B1, route: [C1B1, B1A1], lane: 0, position: 10, speed: 10, depart: 5}
ego: {route: [A1B1, B1B2], lane: 0, position: 120, speed: 6}
tags: [junction, unprotected_turn]
description: "an unprotected left turn across oncoming cars and a truck (separates none; checks gap acceptance)"
criteria: {no_at_fault_collision: true, min_route_completion: 0.5}
