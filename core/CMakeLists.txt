occloop_library(occloop_core
  SOURCES
    geometry/transform.cpp
    geometry/box.cpp
    geometry/camera.cpp
    geometry/polyline.cpp
    grid/voxel_grid.cpp
    grid/occupancy_volume.cpp
    grid/camera_visibility.cpp
    classes/class_tables.cpp
    config/yaml_config.cpp
    config/config_paths.cpp
    log/log.cpp
    math/fast_trig.cpp
    math/linear_assignment.cpp
    math/savitzky_golay.cpp
    image/image.cpp
    image/canvas.cpp
    formats/file_io.cpp
    formats/file_lock.cpp
    process/external_tool.cpp
    process/allocator.cpp
    process/plugin_module.cpp
    formats/bev_segmentation_io.cpp
    formats/json_io.cpp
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
    viz/charts.cpp
    vehicle/ego_state.cpp
    vehicle/vehicle_params.cpp
  PUBLIC
    Eigen3::Eigen yaml-cpp spdlog::spdlog fmt::fmt nlohmann_json::nlohmann_json
  PRIVATE
    PkgConfig::LIBZIP PNG::PNG libjpeg-turbo::turbojpeg PkgConfig::CAIRO Threads::Threads TBB::tbb
)

# The vehicle file is compiled in (core/vehicle/vehicle_params.cpp): one home for the ego's numbers.
set(OCCLOOP_VEHICLE_YAML ${PROJECT_SOURCE_DIR}/configs/vehicle/nuscenes_ego.yaml)
file(READ ${OCCLOOP_VEHICLE_YAML} OCCLOOP_VEHICLE_YAML_TEXT)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${OCCLOOP_VEHICLE_YAML})
configure_file(vehicle/vehicle_yaml.hpp.in ${PROJECT_BINARY_DIR}/generated/core/vehicle/vehicle_yaml.hpp @ONLY)
target_include_directories(occloop_core PRIVATE ${PROJECT_BINARY_DIR}/generated)
