# The ego turns right at a junction behind a cyclist who turns the same way at 4 m/s.
name: right_turn_cyclist
seed: 14
duration: 30
net: {generate: {kind: grid, grid_number: 3, grid_length: 200, lanes: 1, sidewalks: false, crossings: false}}
world: {construction_zones_per_km: 0, walkers_per_km: 0, parking_lot_probability: 0}
actors:
  - {id: cyclist, type: bicycle, edge: A1B1, route: [A1B1, B1B0], lane: 0, position: 150, speed: 4}
ego: {route: [A1B1, B1B0], lane: 0, position: 100, speed: 6}
tags: [junction, vru]
description: "a right turn behind a slow cyclist (separates none; a thin VRU that boxes and occupancy both hold)"
criteria: {no_at_fault_collision: true, min_route_completion: 0.4}
