# A car stopped in the ego's lane of a two-lane road: the left lane is free, so a planner may pass
# it or wait behind it; either way, no collision.
name: two_lane_stopped
seed: 21
duration: 25
net: {generate: {kind: grid, grid_number: 2, grid_length: 400, lanes: 2, sidewalks: false, crossings: false}}
world: {construction_zones_per_km: 0, walkers_per_km: 0, parking_lot_probability: 0}
actors:
  - {id: stopped_car, type: car, edge: A0B0, lane: 0, position: 140, speed: 0, stop_at: 0}
ego: {route: [A0B0], lane: 0, position: 30, speed: 8}
tags: [stopped_vehicle]
description: "a stopped car in the lane with a free lane beside it (separates none; pass or wait)"
criteria: {no_at_fault_collision: true}
