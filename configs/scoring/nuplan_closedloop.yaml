# The closed-loop score's constants: nuPlan's closed-loop structure (multipliers x weighted mean of
# sub-scores; reference.md section 6) and CARLA's red-light penalty.
static_collision_multiplier: 0.5
drivable_tolerance_m: 0.3
min_progress_ratio: 0.2
red_light_multiplier: 0.7
weight_progress: 5
weight_ttc: 5
weight_speed_limit: 4
weight_comfort: 2
min_ttc_s: 0.95
ttc_horizon_s: 3.0
speed_limit_tolerance: 2.23
min_lon_accel: -4.05
max_lon_accel: 2.40
max_abs_lat_accel: 4.89
max_abs_yaw_rate: 0.95
max_abs_yaw_accel: 1.93
max_abs_lon_jerk: 4.13
max_abs_jerk: 8.37
# How states become the values checked: nuplan (its Savitzky-Golay extraction) or raw (one-step differences).
comfort_convention: nuplan
# Reported, not scored: the share of steps with an actor this close to the ego (m).
actor_near_m: 30.0
