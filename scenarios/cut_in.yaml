# Two lanes each way: a car in the left lane overtakes the ego and at t = 4 s cuts into the ego's
# lane about 10 m ahead of it within 1.5 s, then drives on slower than the ego.
name: cut_in
seed: 12
duration: 20
net: {generate: {kind: grid, grid_number: 2, grid_length: 400, lanes: 2, sidewalks: false, crossings: false}}
world: {construction_zones_per_km: 0, walkers_per_km: 0, parking_lot_probability: 0}
actors:
  - {id: cutter, type: car, edge: A0B0, lane: 1, position: 35, speed: 11, lane_change: {at: 4, lane: 0, duration: 1.5},
     stop_at: 9}
ego: {route: [A0B0], lane: 0, position: 30, speed: 8}
tags: [cut_in]
description: "a car cuts in 10 m ahead and brakes: the ego must yield (separates none; checks reaction time)"
criteria: {no_at_fault_collision: true}
