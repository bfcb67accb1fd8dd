# Bologna's Pasubio quarter (SUMO's RealWorld/pasubio net, OpenStreetMap-based, with its signals):
# the ego takes a commuter route of the net's own demand through seeded random traffic.
name: bologna_pasubio
seed: 25
seeds: [25, 26, 27]
duration: 40
net: {sumo_home: tools/sumolib/scenario/scenarios/RealWorld/pasubio/pasubio_buslanes.net.xml}
random_trips: {end: 150, vehicle_period: 1.2, pedestrians: false, fringe_factor: 5}
world: {construction_zones_per_km: 0, walkers_per_km: 0}
ego: {route: ["41", "42", "2[0]", "2[1][0]", "2[1][1][0]", "2[1][1][1]"], lane: 0, position: 5, speed: 5}
tags: [real_net, dense_traffic]
description: "a commuter route through a real Bologna quarter with its signals (separates none; real geometry)"
criteria: {no_at_fault_collision: true, min_progress_ratio: 0.5, min_actor_share: 0.3}
