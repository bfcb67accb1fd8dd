# SUMO's ramp net (tools/game/ramp): the ego comes up the on-ramp and merges into a two-lane
# motorway with cars arriving in the right lane, among seeded random traffic (so that the
# motorway is busy when the ego merges).
name: motorway_merge
seed: 24
seeds: [24, 25, 26]
duration: 40
net: {sumo_home: tools/game/ramp/ramp.net.xml}
random_trips: {end: 100, vehicle_period: 2, pedestrians: false, fringe_factor: 5}
world: {construction_zones_per_km: 0, walkers_per_km: 0, parking_lot_probability: 0, building_probability: 0}
actors:
  - {id: motorway_1, type: car, edge: gneE3, route: [gneE3, gneE7, gneE8], lane: 0, position: 10, speed: 20, depart: 6}
  - {id: motorway_2, type: truck, edge: gneE3, route: [gneE3, gneE7, gneE8], lane: 0, position: 10, speed: 20, depart: 10}
  - {id: motorway_3, type: car, edge: gneE3, route: [gneE3, gneE7, gneE8], lane: 1, position: 10, speed: 25, depart: 8}
ego: {route: [gneE15, gneE17, gneE18, gneE13, gneE14, gneE7, gneE8], lane: 0, position: 20, speed: 10}
tags: [merge, motorway, real_net]
description: "merge from an on-ramp into motorway traffic on SUMO's ramp net (separates none; gap acceptance at speed)"
criteria: {no_at_fault_collision: true, min_route_completion: 0.5, min_actor_share: 0.3}
