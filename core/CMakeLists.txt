occloop_library(occloop_core
  SOURCES
    geometry/transform.cpp
    geometry/box.cpp
    geometry/camera.cpp
    grid/voxel_grid.cpp
    grid/occupancy_volume.cpp
    classes/class_tables.cpp
    config/yaml_config.cpp
    log/log.cpp
    image/image.cpp
    image/canvas.cpp
    formats/npy.cpp
    formats/image_io.cpp
    formats/lidar_io.cpp
    formats/occupancy_io.cpp
    formats/nuscenes/token.cpp
    formats/nuscenes/table_io.cpp
    formats/nuscenes/dataset.cpp
    formats/nuscenes/can_bus.cpp
    formats/nuscenes/map_expansion.cpp
    viz/bev_render.cpp
  PUBLIC
    Eigen3::Eigen yaml-cpp spdlog::spdlog fmt::fmt
  PRIVATE
    nlohmann_json::nlohmann_json PkgConfig::LIBZIP PNG::PNG libjpeg-turbo::turbojpeg PkgConfig::CAIRO Threads::Threads
)
