# A flatbed truck parked at an angle beside a straight road, its rear towards the road: the pipes it
# carries stick out 3 m past its rear (at 1.0-1.5 m) and reach half a metre into the ego's path,
# while its annotated box (cab and bed) stays off the carriageway. A planner that knows only boxes
# drives on in its lane into the pipes; one that sees the exact occupancy stops or swerves.
name: protruding_load
seed: 5
duration: 20
net: {generate: {kind: grid, grid_number: 2, grid_length: 300, lanes: 1, sidewalks: false, crossings: false}}
world: {construction_zones_per_km: 0, walkers_per_km: 0, parking_lot_probability: 0, building_probability: 0,
        tree_probability: 0}
actors:
  - {id: pipe_truck, type: truck_pipes, edge: A0B0, lane: 0, position: 150, lateral_offset: -4.6,
     heading_offset_deg: -45}
ego: {route: [A0B0], lane: 0, position: 30, speed: 8}
tags: [irregular_object, parked_vehicle, smoke]
description: "pipes 3 m past a parked truck's rear reach into the lane outside its box: occupancy sees them, boxes do not (separates boxes from occupancy)"
criteria: {no_at_fault_collision: true, min_route_completion: 0.8}
expect:
  - {row: "Bbox GT", fails: [no_at_fault_collision, min_route_completion], reason: "the pipes lie outside the truck's annotated box"}
  - {row: "Bbox GT, lane-keeping", fails: [no_at_fault_collision, min_route_completion], reason: "the pipes lie outside the truck's annotated box"}
  - {row: "PDM-Closed-like (boxes)", fails: [no_at_fault_collision, min_route_completion], reason: "the pipes lie outside the truck's annotated box"}
