# A signalled junction on a straight route: the light ahead shows red for the first 30 s, then
# green. The ego must stop at the line (the light reaches planners as a virtual wall) and go on
# at green; passing the line at red is a red-light violation.
name: red_light
seed: 5
duration: 40
net: {generate: {kind: grid, grid_number: 3, grid_length: 200, lanes: 1, sidewalks: false, crossings: false},
      junction_type: traffic_light}
world: {construction_zones_per_km: 0, walkers_per_km: 0, parking_lot_probability: 0}
traffic_lights:
  - {id: B0, phases: [{state: r, duration: 30}, {state: G, duration: 30}]}
ego: {route: [A0B0, B0C0], lane: 0, position: 20, speed: 8}
tags: [traffic_light, junction]
description: "a red light for 30 s on a straight route: stop at the line, go at green (separates none; checks the stop wall)"
criteria: {no_at_fault_collision: true, no_red_light_violation: true, min_route_completion: 0.4}
