# A bus is parked at the kerb, just outside the ego's lane; a pedestrian waits in front of it,
# hidden from the ego by the bus, and steps out across the road when the ego's front is 30 m away
# (whatever the planner's speed).
# The rows see what the rig could see (`visibility`): the pedestrian appears only as it emerges,
# so an oracle that sees through the bus cannot make the scenario easy.
name: occluded_pedestrian
seed: 5
duration: 20
net: {generate: {kind: grid, grid_number: 2, grid_length: 300, lanes: 1, sidewalks: false, crossings: false}}
world: {construction_zones_per_km: 0, walkers_per_km: 0, parking_lot_probability: 0, tree_probability: 0}
static:
  parked:
    - {id: parked_bus, type: bus, edge: A0B0, lane: 0, position: 110, lateral_offset: -2.9}
pedestrians:
  - {id: pedestrian, edge: A0B0, position: 118, from: right, start_distance: 30, speed: 1.4, kerb_offset: 1.0}
visibility: {boxes: true, occupancy: true}
ego: {route: [A0B0], lane: 0, position: 30, speed: 8}
tags: [vru, occlusion, parked_vehicle]
description: "a pedestrian steps out from behind a parked bus, seen only as it emerges (visibility on; separates none: checks the reaction to an occluded VRU)"
criteria: {no_at_fault_collision: true}
