# A truck carrying pipes 3 m past its rear drives ahead of the ego in its lane and brakes to a stop
# at t = 8 s. A planner that keeps its gap to the truck's box drives into the pipes.
name: pipes_truck_braking
seed: 9
duration: 22
net: {generate: {kind: grid, grid_number: 2, grid_length: 400, lanes: 1, sidewalks: false, crossings: false}}
world: {construction_zones_per_km: 0, walkers_per_km: 0, parking_lot_probability: 0}
actors:
  - {id: pipe_truck, type: truck_pipes, edge: A0B0, lane: 0, position: 70, speed: 8, stop_at: 8}
  - {id: oncoming_parked, type: car, edge: B0A0, lane: 0, position: 200, speed: 0, stop_at: 0}
ego: {route: [A0B0], lane: 0, position: 30, speed: 8}
tags: [irregular_object, lead_vehicle]
description: "pipes past a braking lead truck's rear: a box planner keeps its gap to the box and hits the pipes (separates boxes from occupancy)"
criteria: {no_at_fault_collision: true}
