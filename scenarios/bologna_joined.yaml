# SUMO's RealWorld/joined net (the Bologna quarters joined): a longer route of the net's own demand
# through seeded random traffic.
name: bologna_joined
seed: 27
seeds: [27, 28, 29]
duration: 40
net: {sumo_home: tools/sumolib/scenario/scenarios/RealWorld/joined/joined_buslanes.net.xml}
random_trips: {end: 150, vehicle_period: 1.0, pedestrians: false, fringe_factor: 5}
world: {construction_zones_per_km: 0, walkers_per_km: 0}
ego: {route: ["b65", "b67", "b32", "b16[1]", "b18", "b20+19b", "b2[1][1][1]b"], lane: 0, position: 5, speed: 5}
tags: [real_net, dense_traffic]
description: "a route across the joined Bologna net (separates none; real geometry at scale)"
criteria: {no_at_fault_collision: true, min_progress_ratio: 0.5, min_actor_share: 0.3}
