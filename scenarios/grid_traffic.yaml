# Reactive traffic on a 3 x 3 grid of two-lane roads: seeded random trips, the ego's route straight
# through two junctions without traffic lights' priority of its own.
name: grid_traffic
seed: 11
duration: 30
net: {generate: {kind: grid, grid_number: 3, grid_length: 150, lanes: 2, sidewalks: false, crossings: false}}
random_trips: {end: 120, vehicle_period: 1.5, pedestrians: false, fringe_factor: 5}
world: {construction_zones_per_km: 0, walkers_per_km: 0}
ego: {route: [A0B0, B0C0], lane: 0, position: 20, speed: 5}
tags: [junction, dense_traffic]
description: "dense seeded traffic on a 3 x 3 grid of two-lane roads through two junctions (separates none; checks interaction and completion)"
seeds: [11, 12, 13]
criteria: {no_at_fault_collision: true, min_route_completion: 0.9, min_actor_share: 0.3}
