# A construction zone takes the right half of the ego's lane on a two-lane road for 30 m: a taper
# of cones, then barriers. The road narrows; the ego must move left into the next lane or wait.
# For SUMO's drivers the zone closes the lane (a stopped stand-in covers it), so the car ahead of
# the ego and the traffic behind change lanes before the taper instead of driving through it.
name: construction_zone
seed: 31
duration: 25
net: {generate: {kind: grid, grid_number: 2, grid_length: 400, lanes: 2, sidewalks: false, crossings: false}}
world: {construction_zones_per_km: 0, walkers_per_km: 0, parking_lot_probability: 0}
static:
  construction_zones:
    - {id: works, edge: A0B0, lane: 0, from: 150, to: 180, width: 1.6, taper: 10}
actors:
  - {id: lead_car, type: car, edge: A0B0, lane: 0, position: 70, speed: 8}
  - {id: left_lane_car, type: car, edge: A0B0, lane: 1, position: 20, speed: 9, depart: 2}
ego: {route: [A0B0], lane: 0, position: 30, speed: 8}
tags: [construction_zone, static_obstacle]
description: "cones and barriers take half the ego's lane (SUMO's drivers see the lane closed): pass them in the next lane or wait (separates class sets: ST-P3's vehicle and pedestrian classes hold no cones, the full occupancy does)"
criteria: {no_at_fault_collision: true}
expect:
  - {row: "Bbox GT, lane-keeping", fails: [no_at_fault_collision], reason: "ST-P3's box classes (vehicles, pedestrians) hold no cones or barriers"}
  - {row: "PDM-Closed-like (boxes)", fails: [no_at_fault_collision], reason: "ST-P3's box classes (vehicles, pedestrians) hold no cones or barriers"}
  - {row: "Segmentation GT, lane-keeping", fails: [no_at_fault_collision], reason: "ST-P3's segmentation classes (vehicles, pedestrians) hold no cones or barriers"}
  - {row: "PDM-Closed-like (segmentation)", fails: [no_at_fault_collision], reason: "ST-P3's segmentation classes (vehicles, pedestrians) hold no cones or barriers"}
