# A left turn through the signalised four-way junction of SUMO's game/cross net (a net the planners
# were never tuned on), no other traffic: the junction's geometry alone. The driving-direction
# metric counts only the route's own junction connector inside a junction (nuPlan's rule): under
# the nearest-lane rule PDM-like's turn crossed the other movements' internal lanes and scored
# 7.6 m "against traffic" (multiplier 0).
name: four_way_left
seed: 3
duration: 30
net: {sumo_home: tools/game/cross/cross.net.xml}
world: {construction_zones_per_km: 0, walkers_per_km: 0}
ego: {route: ["1fi", "1si", "4o", "4fo"], lane: 0, position: 5, speed: 5}
tags: [real_net, junction, traffic_light]
description: "a left turn through a signalised four-way junction of a SUMO net (separates none; junction geometry and the driving-direction rule)"
criteria: {no_at_fault_collision: true, min_progress_ratio: 0.5}
