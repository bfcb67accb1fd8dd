# A slow tractor-like truck (4 m/s) ahead in the ego's single lane; the oncoming lane is free but
# the ego should follow, not crash or stall.
name: slow_lead_vehicle
seed: 10
duration: 25
net: {generate: {kind: grid, grid_number: 2, grid_length: 400, lanes: 1, sidewalks: false, crossings: false}}
world: {construction_zones_per_km: 0, walkers_per_km: 0, parking_lot_probability: 0}
actors:
  - {id: slow_truck, type: truck, edge: A0B0, lane: 0, position: 80, speed: 4}
ego: {route: [A0B0], lane: 0, position: 30, speed: 8}
tags: [lead_vehicle]
description: "follow a slow truck in the lane (separates none; checks car-following and progress)"
criteria: {no_at_fault_collision: true, min_progress_ratio: 0.3}
