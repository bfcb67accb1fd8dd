# Rush hour on a 4 x 4 grid of two-lane roads: a vehicle every 0.6 s from the fringe, the ego
# straight through three junctions.
name: dense_grid
seed: 15
duration: 35
net: {generate: {kind: grid, grid_number: 4, grid_length: 150, lanes: 2, sidewalks: false, crossings: false}}
random_trips: {end: 150, vehicle_period: 0.6, pedestrians: false, fringe_factor: 5}
world: {construction_zones_per_km: 0, walkers_per_km: 0}
ego: {route: [A1B1, B1C1, C1D1], lane: 0, position: 20, speed: 5}
seeds: [15, 16, 17]
tags: [junction, dense_traffic]
description: "dense traffic through three junctions (separates none; interaction at scale)"
criteria: {no_at_fault_collision: true, min_route_completion: 0.6, min_actor_share: 0.3}
