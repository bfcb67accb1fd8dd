# A spider-web town (6 arms, 4 rings) with seeded traffic: the ego drives along an arm from the
# third ring through two ring junctions to the centre.
name: spider_traffic
seed: 17
seeds: [17, 18, 19]
duration: 30
net: {generate: {kind: spider, spider_arms: 6, spider_circles: 4, spider_space: 80, lanes: 1, sidewalks: false,
                 crossings: false}}
random_trips: {end: 120, vehicle_period: 1.5, pedestrians: false, fringe_factor: 5}
world: {construction_zones_per_km: 0, walkers_per_km: 0}
ego: {route: [D1C1, C1B1, B1A1], lane: 0, position: 10, speed: 5}
tags: [junction, dense_traffic]
description: "traffic on a spider-web town's arm through ring junctions (separates none; non-grid geometry)"
criteria: {no_at_fault_collision: true, min_route_completion: 0.5, min_actor_share: 0.3}
