#pragma once
// A nuScenes-layout dataset (real nuScenes or the project's synthetic logs): the tables of one
// version, indexed by token, with the derived links the devkit builds at load time
// (sample -> sample_data per channel, sample -> annotations) and the geometry to place boxes and
// sensor data in any frame.
//
// Lookups by token throw DatasetError naming the table and the token. Semantic problems found
// while indexing (dangling references, broken prev/next chains, count mismatches) do not stop
// the load; they are listed by problems().

#include <Eigen/Core>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/formats/image_io.hpp"
#include "core/formats/lidar_io.hpp"
#include "core/formats/nuscenes/table_io.hpp"
#include "core/formats/nuscenes/tables.hpp"
#include "core/geometry/box.hpp"
#include "core/geometry/camera.hpp"
#include "core/geometry/transform.hpp"

namespace occloop::nuscenes {

class DatasetError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Sorted token -> row index lookup for one table.
class TokenIndex {
 public:
  void build(std::vector<std::pair<Token, std::uint32_t>> entries, std::vector<Token>* duplicates);
  std::optional<std::uint32_t> find(const Token& t) const;

 private:
  std::vector<std::pair<Token, std::uint32_t>> entries_;
};

struct DatasetOptions {
  int threads = 0;  // table parsing threads, 0 = hardware
  // Stat every sample_data file: missing ones, folders, non-regular files (pipes) and .pcd.bin
  // files of a size that is not whole points are problems.
  bool check_files = false;
  // Log a warning naming the first problems (table, token, field) when there are any: every
  // reading command says it read a broken set; `info` lists them itself and turns this off.
  bool warn_problems = true;
};

// The frame to express boxes in.
enum class BoxFrame { Global, Ego, Sensor };

// Why <dataroot>/<version> is not a version folder ("" when it is): the dataroot missing, or the
// version folder absent, with the version folders that are there.
std::string versionFolderProblem(const std::filesystem::path& dataroot, const std::string& version);

class Dataset {
 public:
  // Reads <dataroot>/<version>/*.json.
  static Dataset load(const std::filesystem::path& dataroot, const std::string& version = "v1.0-mini",
                      const DatasetOptions& options = {});

  const std::filesystem::path& dataroot() const { return dataroot_; }
  const std::string& version() const { return version_; }
  const Tables& tables() const { return tables_; }
  const std::vector<std::string>& problems() const { return problems_; }  // the first 50 (and a "..." line)
  std::size_t problemCount() const { return problem_count_; }             // all of them

  // Row lookups; throw DatasetError "<table>: no row with token <t>".
  const Scene& scene(const Token& t) const;
  const Sample& sample(const Token& t) const;
  // The sample a command was given by its token text, or the first when the text is empty; throws
  // DatasetError when the token names no sample or the table has none (sample.json is empty).
  const Sample& sampleOrFirst(const std::string& token_text) const;
  const SampleData& sampleData(const Token& t) const;
  const SampleAnnotation& annotation(const Token& t) const;
  const Instance& instance(const Token& t) const;
  const Category& category(const Token& t) const;
  const EgoPose& egoPose(const Token& t) const;
  const CalibratedSensor& calibratedSensor(const Token& t) const;
  const Sensor& sensor(const Token& t) const;
  const Log& log(const Token& t) const;
  std::optional<std::uint32_t> sampleIndex(const Token& t) const { return sample_index_.find(t); }

  // Samples of a scene in time order (following `next` from first_sample_token).
  std::vector<const Sample*> samplesOf(const Scene& scene) const;
  const Scene& sceneOf(const Sample& sample) const { return scene(sample.scene_token); }
  // Key-frame sample_data of a sample, one per channel; nullptr when that channel is absent.
  const SampleData* sampleDataOf(const Sample& sample, const std::string& channel) const;
  std::vector<const SampleData*> sampleDataOf(const Sample& sample) const;
  std::vector<const SampleAnnotation*> annotationsOf(const Sample& sample) const;
  // Sensor channel and modality of a sample_data row.
  const Sensor& sensorOf(const SampleData& sd) const;
  std::vector<std::string> channels() const;
  // Up to `max_sweeps` earlier sample_data of the same channel (walking prev, newest first),
  // the devkit's sweeps before a key frame.
  std::vector<const SampleData*> sweepsBefore(const SampleData& key, int max_sweeps) const;

  // Transforms.
  SE3 globalFromEgo(const SampleData& sd) const;
  SE3 egoFromSensor(const SampleData& sd) const;
  SE3 globalFromSensor(const SampleData& sd) const { return globalFromEgo(sd) * egoFromSensor(sd); }
  PinholeCamera camera(const SampleData& sd) const;  // throws for non-camera sample_data
  // A camera's pixels (homogeneous 4 x 4: intrinsics times camera_from_frame) from points in a
  // frame whose pose is `global_from_frame`, the camera at its own time (its own ego pose).
  Eigen::Matrix4d imgFromFrame(const SampleData& camera_sd, const SE3& global_from_frame) const;

  // Boxes. velocity() is the devkit's box_velocity (global frame; NaN when it cannot be derived).
  Eigen::Vector3d velocity(const SampleAnnotation& ann, double max_time_diff_s = 1.5) const;
  Box3D box(const SampleAnnotation& ann) const;  // global frame, with velocity
  // All boxes of a sample in the given frame; `reference` names the sample_data whose ego pose /
  // sensor defines the Ego and Sensor frames (default: the sample's LIDAR_TOP).
  std::vector<Box3D> boxes(const Sample& sample, BoxFrame frame, const SampleData* reference = nullptr) const;

  // Sensor files. Missing files throw DatasetError naming the sample_data token and the path.
  std::filesystem::path pathOf(const SampleData& sd) const;
  LidarPointCloud loadLidar(const SampleData& sd) const;
  ImageRGB loadImage(const SampleData& sd) const;
  // lidarseg labels of a LiDAR key frame, nullopt when the dataset has none for it.
  std::optional<std::vector<std::uint8_t>> loadLidarseg(const SampleData& sd) const;

 private:
  void index();
  void problem(std::string text);
  void warnProblems() const;
  void checkFiles();  // DatasetOptions::check_files
  template <class Row>
  const Row& lookup(const std::vector<Row>& rows, const TokenIndex& idx, const Token& t, const char* table) const;

  std::filesystem::path dataroot_;
  std::string version_;
  Tables tables_;
  std::vector<std::string> problems_;
  std::size_t problem_count_ = 0;

  TokenIndex scene_index_, sample_index_, sample_data_index_, annotation_index_, instance_index_, category_index_,
      ego_pose_index_, calibrated_sensor_index_, sensor_index_, log_index_, lidarseg_by_sd_;
  // Per sample: key-frame sample_data indices and annotation indices.
  std::vector<std::vector<std::uint32_t>> sample_key_data_;
  std::vector<std::vector<std::uint32_t>> sample_annotations_;
};

}  // namespace occloop::nuscenes
