# A car stands still in the ego's lane on a straight 300 m road: the ego must stop behind it.
name: stopped_vehicle
seed: 3
duration: 22
net: {generate: {kind: grid, grid_number: 2, grid_length: 300, lanes: 1, sidewalks: false, crossings: false}}
world: {construction_zones_per_km: 0, walkers_per_km: 0, parking_lot_probability: 0}
actors:
  - {id: stopped_car, type: car, edge: A0B0, lane: 0, position: 140, speed: 0, stop_at: 0}
  # The oncoming lane is blocked beside it: no way around.
  - {id: oncoming_parked, type: car, edge: B0A0, lane: 0, position: 160, speed: 0, stop_at: 0}
ego: {route: [A0B0], lane: 0, position: 30, speed: 8}
tags: [stopped_vehicle, smoke]
description: "a car stopped in the ego's lane, no way around: every representation must stop behind it (separates none; a planner that does not brake fails)"
criteria: {no_at_fault_collision: true}
