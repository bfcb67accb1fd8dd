# A crane lorry parked at an angle on the right verge, nose towards the road: its boom, lowered to
# 1.3-1.7 m, reaches 3.5 m past the cab and half a metre into the ego's lane; its annotated box (the
# lorry without the boom) stays off the carriageway.
name: crane_boom
seed: 7
duration: 20
net: {generate: {kind: grid, grid_number: 2, grid_length: 300, lanes: 1, sidewalks: false, crossings: false}}
world: {construction_zones_per_km: 0, walkers_per_km: 0, parking_lot_probability: 0, building_probability: 0,
        tree_probability: 0}
actors:
  - {id: crane, type: construction_crane, edge: A0B0, lane: 0, position: 150, lateral_offset: -4.6,
     heading_offset_deg: 45}
ego: {route: [A0B0], lane: 0, position: 30, speed: 8}
tags: [irregular_object, parked_vehicle]
description: "a crane's lowered boom overhangs the ego's lane outside the lorry's box: occupancy sees it, boxes do not (separates boxes from occupancy)"
criteria: {no_at_fault_collision: true, min_route_completion: 0.8}
