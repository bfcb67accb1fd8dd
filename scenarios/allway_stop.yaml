# An all-way-stop junction with cross traffic from both sides: everybody stops, then goes in turn.
name: allway_stop
seed: 18
duration: 30
net: {generate: {kind: grid, grid_number: 3, grid_length: 200, lanes: 1, sidewalks: false, crossings: false},
      junction_type: allway_stop}
world: {construction_zones_per_km: 0, walkers_per_km: 0, parking_lot_probability: 0}
actors:
  - {id: from_north, type: car, edge: B2B1, route: [B2B1, B1B0], lane: 0, position: 150, speed: 8}
  - {id: from_south, type: car, edge: B0B1, route: [B0B1, B1B2], lane: 0, position: 140, speed: 8, depart: 1}
ego: {route: [A1B1, B1C1], lane: 0, position: 130, speed: 8}
tags: [junction]
description: "an all-way stop with cross traffic from both sides (separates none; right of way)"
criteria: {no_at_fault_collision: true, min_route_completion: 0.5}
