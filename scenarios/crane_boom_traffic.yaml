# A crane lorry parked on the right verge of a two-lane road, its lowered boom reaching 3.5 m past
# the cab and over the right lane, with traffic on both lanes. The boom exists only on the project's
# side, so a lane closure keeps SUMO's drivers (and the expert) out of that stretch of the right
# lane: they change to the left lane before it, as the ego should.
name: crane_boom_traffic
seed: 17
seeds: [17, 18, 19]
duration: 25
net: {generate: {kind: grid, grid_number: 2, grid_length: 400, lanes: 2, sidewalks: false, crossings: false}}
world: {construction_zones_per_km: 0, walkers_per_km: 0, parking_lot_probability: 0, building_probability: 0,
        tree_probability: 0}
random_trips: {end: 60, vehicle_period: 4, pedestrians: false}
actors:
  - {id: crane, type: construction_crane, edge: A0B0, lane: 0, position: 170, lateral_offset: -4.6,
     heading_offset_deg: 45}
  - {id: lead_car, type: car, edge: A0B0, lane: 0, position: 80, speed: 8}
static:
  lane_closures: [{id: boom, edge: A0B0, lane: 0, from: 160, to: 180}]
ego: {route: [A0B0], lane: 0, position: 30, speed: 8}
tags: [irregular_object, parked_vehicle, lane_closure]
description: "a crane's boom overhangs the right lane of a busy two-lane road (closed for SUMO's drivers): change lanes or wait (separates boxes from occupancy)"
criteria: {no_at_fault_collision: true, min_route_completion: 0.5}
