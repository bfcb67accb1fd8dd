# Bologna's Andrea Costa quarter (SUMO's RealWorld/acosta net): the inner part of a route of the
# net's own demand through seeded random traffic (its first two edges, at the net's fringe, held no
# traffic: the route traffic runs through the quarter's inner edges).
name: bologna_acosta
seed: 26
seeds: [26, 27, 28]
duration: 40
net: {sumo_home: tools/sumolib/scenario/scenarios/RealWorld/acosta/acosta_buslanes.net.xml}
random_trips: {end: 150, vehicle_period: 1.2, pedestrians: false, fringe_factor: 5}
world: {construction_zones_per_km: 0, walkers_per_km: 0}
ego: {route: ["181", "18", "17", "71", "86"], lane: 0, position: 5, speed: 5}
tags: [real_net, dense_traffic]
description: "a route through a second real Bologna quarter (separates none; real geometry)"
criteria: {no_at_fault_collision: true, min_progress_ratio: 0.5, min_actor_share: 0.3}
