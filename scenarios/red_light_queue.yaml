# A red light with three cars already queued at the line: the ego stops behind the queue and goes
# on with it at green.
name: red_light_queue
seed: 20
duration: 40
net: {generate: {kind: grid, grid_number: 3, grid_length: 200, lanes: 1, sidewalks: false, crossings: false},
      junction_type: traffic_light}
world: {construction_zones_per_km: 0, walkers_per_km: 0, parking_lot_probability: 0}
traffic_lights:
  - {id: B0, phases: [{state: r, duration: 20}, {state: G, duration: 30}]}
actors:
  - {id: queued_1, type: car, edge: A0B0, route: [A0B0, B0C0], lane: 0, position: 185, speed: 0}
  - {id: queued_2, type: bus, edge: A0B0, route: [A0B0, B0C0], lane: 0, position: 175, speed: 0}
  - {id: queued_3, type: car, edge: A0B0, route: [A0B0, B0C0], lane: 0, position: 160, speed: 0}
ego: {route: [A0B0, B0C0], lane: 0, position: 40, speed: 8}
tags: [traffic_light, junction, queue]
description: "stop behind a queue at a red light and go on with it (separates none; a bus in the queue)"
criteria: {no_at_fault_collision: true, no_red_light_violation: true, min_route_completion: 0.3}
