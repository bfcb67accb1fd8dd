# A town with sidewalks, crossings and walkers from randomTrips: the ego turns right across a
# crosswalk busy with pedestrians (SUMO's walkers cross at crossings).
name: crosswalk_pedestrians
seed: 23
seeds: [23, 24, 25]
duration: 35
net: {generate: {kind: grid, grid_number: 3, grid_length: 150, lanes: 1, sidewalks: true, crossings: true}}
random_trips: {end: 150, vehicle_period: 4, pedestrians: true, pedestrian_period: 0.5, fringe_factor: 5}
world: {construction_zones_per_km: 0, walkers_per_km: 0}
ego: {route: [A1B1, B1B0], lane: 1, position: 80, speed: 6}
tags: [junction, vru]
description: "a right turn across a crosswalk busy with pedestrians (separates none; VRUs)"
criteria: {no_at_fault_collision: true, min_route_completion: 0.3}
