# A trailer parked on the right verge at an angle, rear towards the road: its load hangs 1.5 m past
# the trailer's rear at 1.0-2.2 m, into the ego's lane; the annotated box is the trailer alone.
name: trailer_overhang
seed: 8
duration: 20
net: {generate: {kind: grid, grid_number: 2, grid_length: 300, lanes: 1, sidewalks: false, crossings: false}}
world: {construction_zones_per_km: 0, walkers_per_km: 0, parking_lot_probability: 0, building_probability: 0,
        tree_probability: 0}
actors:
  - {id: trailer, type: trailer_overhang, edge: A0B0, lane: 0, position: 150, lateral_offset: -5.4,
     heading_offset_deg: -40}
ego: {route: [A0B0], lane: 0, position: 30, speed: 8}
tags: [irregular_object, parked_vehicle]
description: "a parked trailer's overhanging load reaches into the lane outside its box (separates boxes from occupancy)"
criteria: {no_at_fault_collision: true, min_route_completion: 0.8}
