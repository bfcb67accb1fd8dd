# A bus ahead of the ego in its single lane pulls up at a stop 180 m along the road: it brakes
# (SUMO's stop, "stop at s") and stands there for the rest of the episode. The ego must brake
# behind it in time, whatever representation sees the bus.
name: bus_stop_ahead
seed: 13
duration: 25
net: {generate: {kind: grid, grid_number: 2, grid_length: 400, lanes: 1, sidewalks: false, crossings: false}}
world: {construction_zones_per_km: 0, walkers_per_km: 0, parking_lot_probability: 0}
actors:
  - {id: bus, type: bus, edge: A0B0, lane: 0, position: 75, speed: 9, stop_position: 180}
ego: {route: [A0B0], lane: 0, position: 30, speed: 8}
tags: [lead_vehicle, stopped_vehicle]
description: "a bus brakes to its stop in the ego's lane and stays (separates none; a control for braking behind a lead vehicle that stops at a position)"
criteria: {no_at_fault_collision: true, max_deceleration: 8}
