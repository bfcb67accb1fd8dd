#pragma once
// The nuScenes v1.0 tables (reference.md section 2), one plain struct per row, with every field
// the official schema has. Sizes are stored as in the files (w, l, h); use Box3D to convert.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/formats/nuscenes/token.hpp"

namespace occloop::nuscenes {

using Vec3 = std::array<double, 3>;
using Quat = std::array<double, 4>;  // w, x, y, z

struct Attribute {
  Token token;
  std::string name, description;
};

struct CalibratedSensor {
  Token token, sensor_token;
  Vec3 translation{};
  Quat rotation{1, 0, 0, 0};
  std::vector<double> camera_intrinsic;  // 9 values row-major, or empty for non-cameras
};

struct Category {
  Token token;
  std::string name, description;
  int index = -1;  // lidarseg index; -1 where the table has no "index" field
};

struct EgoPose {
  Token token;
  std::int64_t timestamp = 0;  // microseconds
  Vec3 translation{};
  Quat rotation{1, 0, 0, 0};
};

struct Instance {
  Token token, category_token;
  int nbr_annotations = 0;
  Token first_annotation_token, last_annotation_token;
};

struct Log {
  Token token;
  std::string logfile, vehicle, date_captured, location;
};

struct Map {
  Token token;
  std::vector<Token> log_tokens;
  std::string category, filename;
};

struct Sample {
  Token token;
  std::int64_t timestamp = 0;
  Token prev, next, scene_token;
};

struct SampleAnnotation {
  Token token, sample_token, instance_token, visibility_token;
  std::vector<Token> attribute_tokens;
  Vec3 translation{};
  Vec3 size{};  // w, l, h
  Quat rotation{1, 0, 0, 0};
  Token prev, next;
  int num_lidar_pts = 0;
  int num_radar_pts = 0;
};

struct SampleData {
  Token token, sample_token, ego_pose_token, calibrated_sensor_token;
  std::int64_t timestamp = 0;
  std::string fileformat;
  bool is_key_frame = false;
  int height = 0, width = 0;
  std::string filename;
  Token prev, next;
};

struct Scene {
  Token token, log_token;
  int nbr_samples = 0;
  Token first_sample_token, last_sample_token;
  std::string name, description;
};

struct Sensor {
  Token token;
  std::string channel, modality;
};

struct Visibility {
  Token token;
  std::string level, description;
};

struct Lidarseg {
  Token token, sample_data_token;
  std::string filename;
};

// All tables of one version folder. `lidarseg` is optional (empty when the file is absent).
struct Tables {
  std::vector<Attribute> attribute;
  std::vector<CalibratedSensor> calibrated_sensor;
  std::vector<Category> category;
  std::vector<EgoPose> ego_pose;
  std::vector<Instance> instance;
  std::vector<Log> log;
  std::vector<Map> map;
  std::vector<Sample> sample;
  std::vector<SampleAnnotation> sample_annotation;
  std::vector<SampleData> sample_data;
  std::vector<Scene> scene;
  std::vector<Sensor> sensor;
  std::vector<Visibility> visibility;
  std::vector<Lidarseg> lidarseg;
};

}  // namespace occloop::nuscenes
