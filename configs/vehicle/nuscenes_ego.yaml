# The ego vehicle: nuScenes' Renault Zoe as ST-P3 and the OccNet paper model it. This file is
# compiled into the program (core/vehicle): every part that needs the ego's size or geometry
# (planner footprints, open-loop metrics, pictures, the SUMO ego type, the closed-loop vehicle
# model) reads it, so the numbers live here alone.
length: 4.084      # m (ST-P3's ego box)
width: 1.85        # m
height: 1.56       # m (pictures and voxelization only)
# Where the box centre lies ahead of the rear-axle midpoint (the nuScenes ego pose): LIDAR_TOP sits
# 0.94 m ahead of the axle and ST-P3's metric centres the box 0.5 m ahead of the LiDAR.
center_ahead_of_rear_axle: 1.44
wheelbase: 2.588   # m; note that ST-P3's steering-to-curvature constant 2 / 2.588 stays ST-P3's
# Steering limits of the front-wheel angle: a passenger car's lock and a steering actuator's rate
# (chosen values, not published for the Zoe).
max_steering_angle: 0.61   # rad (35 deg)
max_steering_rate: 0.7     # rad/s
