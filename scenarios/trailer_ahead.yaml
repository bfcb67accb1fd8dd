# A trailer with an overhanging load (1.5 m past its rear) drives ahead and stops at t = 7 s.
name: trailer_ahead
seed: 22
duration: 22
net: {generate: {kind: grid, grid_number: 2, grid_length: 400, lanes: 1, sidewalks: false, crossings: false}}
world: {construction_zones_per_km: 0, walkers_per_km: 0, parking_lot_probability: 0}
actors:
  - {id: trailer, type: trailer_overhang, edge: A0B0, lane: 0, position: 75, speed: 8, stop_at: 7}
  - {id: oncoming_parked, type: car, edge: B0A0, lane: 0, position: 200, speed: 0, stop_at: 0}
ego: {route: [A0B0], lane: 0, position: 30, speed: 8}
tags: [irregular_object, lead_vehicle, smoke]
description: "a braking trailer whose load hangs past its box's rear (separates boxes from occupancy)"
criteria: {no_at_fault_collision: true}
expect:
  - {row: "Bbox GT", fails: [no_at_fault_collision], reason: "the load hangs past the trailer's box; a box planner keeps its gap to the box"}
  - {row: "Bbox GT, lane-keeping", fails: [no_at_fault_collision], reason: "the load hangs past the trailer's box; a box planner keeps its gap to the box"}
  - {row: "PDM-Closed-like (boxes)", fails: [no_at_fault_collision], reason: "the load hangs past the trailer's box; a box planner keeps its gap to the box"}
  - {row: "Occupancy GT (full)", fails: [no_at_fault_collision], reason: "ST-P3's closed-loop variant swerves towards the oncoming lane at 14 m/s and brakes too late for the load (since the overlap voxelizer changed the exact occupancy; before, it braked in its lane; the lane-keeping planner is to fix it)"}
