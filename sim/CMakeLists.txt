# Simulation: SUMO traffic, the synthetic world and the evaluation loops.
occloop_library(occloop_sim
  SOURCES
    traffic/sumo_environment.cpp
    traffic/traffic_sim.cpp
    traffic/scenario_generation.cpp
    world/sumo_net.cpp
    world/world.cpp
    world/actor_shapes.cpp
    world/voxelizer.cpp
    sensors/sensor_rig.cpp
    sensors/ray_caster.cpp
    sensors/lidar_sim.cpp
    sensors/camera_visibility.cpp
    sensors/camera_render.cpp
    synth/synth_logs.cpp
    openloop/sample_builder.cpp
    openloop/openloop_experiment.cpp
    openloop/sweep.cpp
  PUBLIC
    occloop_core occloop_perception occloop_planning nlohmann_json::nlohmann_json
  PRIVATE
    SUMO::libsumocpp TBB::tbb pugixml::pugixml
)
