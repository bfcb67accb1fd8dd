#include "core/formats/nuscenes/dataset.hpp"

#include "core/classes/class_tables.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <set>
#include <string>

#include "core/log/log.hpp"

namespace occloop::nuscenes {
namespace {
constexpr std::size_t kMaxListedProblems = 50;
}

void TokenIndex::build(std::vector<std::pair<Token, std::uint32_t>> entries, std::vector<Token>* duplicates) {
  std::sort(entries.begin(), entries.end());
  for (std::size_t i = 1; i < entries.size(); ++i) {
    if (entries[i].first == entries[i - 1].first && duplicates) duplicates->push_back(entries[i].first);
  }
  entries_ = std::move(entries);
}

std::optional<std::uint32_t> TokenIndex::find(const Token& t) const {
  auto it = std::lower_bound(entries_.begin(), entries_.end(), t,
                             [](const auto& e, const Token& key) { return e.first < key; });
  if (it == entries_.end() || !(it->first == t)) return std::nullopt;
  return it->second;
}

namespace {
template <class Row>
void buildIndex(const std::vector<Row>& rows, TokenIndex& index, const char* table,
                const std::function<void(std::string)>& report) {
  std::vector<std::pair<Token, std::uint32_t>> entries;
  entries.reserve(rows.size());
  for (std::uint32_t i = 0; i < rows.size(); ++i) {
    if (rows[i].token.empty()) report(std::string(table) + ": row " + std::to_string(i) + " has an empty token");
    entries.emplace_back(rows[i].token, i);
  }
  std::vector<Token> dups;
  index.build(std::move(entries), &dups);
  for (const auto& d : dups) report(std::string(table) + ": duplicate token " + d.str());
}
// How far a rotation's norm may be from 1 (nuScenes' quaternions are unit to ~1e-9).
constexpr double kUnitQuaternionTolerance = 1e-3;

// The largest coordinate (m) a translation can hold: 10,000 km, past any map's or sensor's extent
// (a 1e308 is finite but no position).
constexpr double kMaxCoordinate = 1e7;

const std::string kNotAPosition = fmt::format(": translation is not finite or past {:g} m", kMaxCoordinate);

// Finite and within kMaxCoordinate of the origin on each axis.
bool finiteAndBounded(const std::array<double, 3>& v) {
  return std::all_of(v.begin(), v.end(),
                     [](double x) { return std::isfinite(x) && std::abs(x) <= kMaxCoordinate; });
}

bool unitQuaternion(const Quat& q) {
  const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  return std::isfinite(n) && std::abs(n - 1.0) <= kUnitQuaternionTolerance;
}

std::string describe(const Quat& q) { return fmt::format("[{}, {}, {}, {}]", q[0], q[1], q[2], q[3]); }

// Geometry a reader would use as it is: finite translations, unit rotations, positive box sizes
// and focal lengths.
void checkGeometry(const Tables& t, const std::function<void(std::string)>& report) {
  for (const SampleAnnotation& a : t.sample_annotation) {
    const std::string row = "sample_annotation " + a.token.str();
    if (!finiteAndBounded(a.translation)) report(row + kNotAPosition);
    if (!(a.size[0] > 0 && a.size[1] > 0 && a.size[2] > 0) || !finiteAndBounded(a.size)) {
      report(fmt::format("{}: size [{}, {}, {}] (allowed: positive, finite, at most {:g} m)", row, a.size[0], a.size[1],
                         a.size[2], kMaxCoordinate));
    }
    if (!unitQuaternion(a.rotation)) report(row + ": rotation " + describe(a.rotation) + " is not a unit quaternion");
  }
  for (const EgoPose& e : t.ego_pose) {
    if (!finiteAndBounded(e.translation)) report("ego_pose " + e.token.str() + kNotAPosition);
    if (!unitQuaternion(e.rotation)) {
      report("ego_pose " + e.token.str() + ": rotation " + describe(e.rotation) + " is not a unit quaternion");
    }
  }
  for (const CalibratedSensor& c : t.calibrated_sensor) {
    const std::string row = "calibrated_sensor " + c.token.str();
    if (!finiteAndBounded(c.translation)) report(row + kNotAPosition);
    if (!unitQuaternion(c.rotation)) report(row + ": rotation " + describe(c.rotation) + " is not a unit quaternion");
    const auto& k = c.camera_intrinsic;
    if (!k.empty() && (k.size() != 9 || !(k[0] > 0 && k[4] > 0) || !std::all_of(k.begin(), k.end(), [](double v) {
          return std::isfinite(v);
        }))) {
      report(row + ": camera_intrinsic is not a 3 x 3 matrix with positive finite focal lengths");
    }
  }
}

// The small tables' references (visibility, attributes).
void checkReferences(const Tables& t, const std::function<void(std::string)>& report) {
  std::set<Token> visibility, attributes;
  for (const auto& v : t.visibility) visibility.insert(v.token);
  for (const auto& a : t.attribute) attributes.insert(a.token);
  for (const SampleAnnotation& a : t.sample_annotation) {
    const std::string row = "sample_annotation " + a.token.str();
    if (!a.visibility_token.empty() && !visibility.count(a.visibility_token)) {
      report(row + ": visibility_token " + a.visibility_token.str() + " not in visibility");
    }
    for (const Token& at : a.attribute_tokens) {
      if (!attributes.count(at)) report(row + ": attribute_token " + at.str() + " not in attribute");
    }
  }
}

// A table's prev / next links: each names a row of the same table other than its own, and the
// row it names links back (its next is this row's prev, and so on).
template <class Row>
void checkLinks(const std::vector<Row>& rows, const TokenIndex& index, const char* table,
                const std::function<void(std::string)>& report) {
  for (const Row& r : rows) {
    const auto row = [&] { return std::string(table) + " " + r.token.str(); };  // built for a problem only
    for (const auto& [name, link] : {std::pair{"prev", &r.prev}, std::pair{"next", &r.next}}) {
      if (link->empty()) continue;
      if (*link == r.token) {
        report(row() + ": " + name + " points at its own row");
        continue;
      }
      const auto other = index.find(*link);
      if (!other) {
        report(row() + ": " + name + " " + link->str() + " not in " + table);
        continue;
      }
      const bool next = name == std::string_view("next");
      const Token& back = next ? rows[*other].prev : rows[*other].next;
      if (!(back == r.token)) {
        report(row() + ": " + name + " " + link->str() + " does not point back (" + (next ? "prev" : "next") + ")");
      }
    }
  }
}

// Every sample has a LIDAR_TOP key frame (the sweep its boxes, occupancy and ego pose refer to).
template <class Channel>  // std::string(std::uint32_t sample_data row)
void checkLidarKeyFrames(const Tables& t, const std::vector<std::vector<std::uint32_t>>& key_data, const Channel& channel,
                         const std::function<void(std::string)>& report) {
  for (std::size_t i = 0; i < t.sample.size(); ++i) {
    const auto& list = key_data[i];
    if (std::none_of(list.begin(), list.end(), [&](std::uint32_t k) { return channel(k) == "LIDAR_TOP"; })) {
      report("sample " + t.sample[i].token.str() + ": no LIDAR_TOP key frame in sample_data");
    }
  }
}

// Instances name a category and a first annotation, calibrated sensors a sensor.
void checkInstancesAndSensors(const Tables& t, const TokenIndex& categories, const TokenIndex& annotations,
                              const TokenIndex& sensors, const std::function<void(std::string)>& report) {
  for (const Instance& inst : t.instance) {
    if (!categories.find(inst.category_token)) {
      report("instance " + inst.token.str() + ": category_token " + inst.category_token.str() + " not in category");
    }
    if (!annotations.find(inst.first_annotation_token)) {
      report("instance " + inst.token.str() + ": first_annotation_token not in sample_annotation");
    }
  }
  for (const CalibratedSensor& cs : t.calibrated_sensor) {
    if (!sensors.find(cs.sensor_token)) {
      report("calibrated_sensor " + cs.token.str() + ": sensor_token " + cs.sensor_token.str() + " not in sensor");
    }
  }
}

// Each sample's scene, each scene's log, and its sample chain from first to last: every link
// present, no cycle, as many samples as nbr_samples says.
void checkSceneChains(const Tables& t, const TokenIndex& samples, const TokenIndex& logs,
                      const std::function<void(std::string)>& report) {
  std::set<Token> scenes;
  for (const Scene& sc : t.scene) scenes.insert(sc.token);
  for (const Sample& s : t.sample) {
    if (!scenes.count(s.scene_token)) {
      report("sample " + s.token.str() + ": scene_token " + s.scene_token.str() + " not in scene");
    }
  }
  for (const Scene& sc : t.scene) {
    if (!logs.find(sc.log_token)) report("scene " + sc.name + ": log_token not in log");
    int n = 0;
    Token cur = sc.first_sample_token;
    std::set<Token> seen;
    while (!cur.empty()) {
      auto s = samples.find(cur);
      if (!s) {
        report("scene " + sc.name + ": sample chain reaches " + cur.str() + ", not in sample");
        break;
      }
      if (!seen.insert(cur).second) {
        report("scene " + sc.name + ": sample chain has a cycle at " + cur.str());
        break;
      }
      ++n;
      if (cur == sc.last_sample_token) break;
      cur = t.sample[*s].next;
    }
    if (n != sc.nbr_samples) {
      report("scene " + sc.name + ": nbr_samples is " + std::to_string(sc.nbr_samples) + " but the chain has " +
             std::to_string(n));
    }
  }
}

}  // namespace

std::string versionFolderProblem(const std::filesystem::path& dataroot, const std::string& version) {
  if (!std::filesystem::is_directory(dataroot)) return dataroot.string() + ": dataroot does not exist or is not a folder";
  const auto version_dir = dataroot / version;
  if (version.empty() || std::filesystem::is_directory(version_dir)) {
    return version.empty() ? dataroot.string() + ": an empty version names no folder" : "";
  }
  std::string found;
  for (const auto& e : std::filesystem::directory_iterator(dataroot)) {
    if (e.is_directory() && e.path().filename().string().rfind("v1.0", 0) == 0) {
      found += (found.empty() ? "" : ", ") + e.path().filename().string();
    }
  }
  return version_dir.string() + ": no such version folder" + (found.empty() ? std::string() : " (found: " + found + ")");
}

Dataset Dataset::load(const std::filesystem::path& dataroot, const std::string& version,
                      const DatasetOptions& options) {
  if (const std::string problem = versionFolderProblem(dataroot, version); !problem.empty()) throw DatasetError(problem);
  const auto version_dir = dataroot / version;
  Dataset ds;
  ds.dataroot_ = dataroot;
  ds.version_ = version;
  ds.tables_ = readTables(version_dir, TableReadOptions{options.threads});
  ds.index();
  if (options.check_files) ds.checkFiles();
  if (options.warn_problems) ds.warnProblems();
  return ds;
}

void Dataset::warnProblems() const {
  if (problem_count_ == 0) return;
  constexpr std::size_t kShown = 3;
  std::string shown;
  for (std::size_t i = 0; i < std::min(kShown, problems_.size()); ++i) shown += "\n  " + problems_[i];
  occloop::log().warn(
      "{}: the tables have {} problem(s); what is read from them may be wrong{}{}\n  (occloop info {} "
      "--version {} lists them)",
      (dataroot_ / version_).string(), problem_count_, shown, problem_count_ > kShown ? "\n  ..." : "",
      dataroot_.string(), version_);
}

// Every sample_data file: there, a regular file (not a folder or a pipe, which would block a
// reader), and a LiDAR .pcd.bin of whole points (5 floats of 4 bytes each).
void Dataset::checkFiles() {
  constexpr std::uintmax_t kPointBytes = 5 * sizeof(float);
  std::size_t missing = 0;
  for (const auto& sd : tables_.sample_data) {
    const std::string where = "sample_data " + sd.token.str() + ": ";
    if (sd.filename.empty()) {
      problem(where + "empty filename");
      continue;
    }
    const std::filesystem::path file = dataroot_ / sd.filename;
    std::error_code ec;
    const auto status = std::filesystem::status(file, ec);
    if (!std::filesystem::exists(status)) {
      ++missing;
      problem(where + "file missing: " + sd.filename);
    } else if (std::filesystem::is_directory(status)) {
      problem(where + "filename names a folder: " + sd.filename);
    } else if (!std::filesystem::is_regular_file(status)) {
      problem(where + "not a regular file: " + sd.filename);
    } else if (sd.filename.size() > 8 && sd.filename.compare(sd.filename.size() - 8, 8, ".pcd.bin") == 0) {
      const std::uintmax_t bytes = std::filesystem::file_size(file, ec);
      if (!ec && bytes % kPointBytes != 0) {
        problem(fmt::format("{}{} bytes, not a multiple of a point's {} bytes: {}", where, bytes, kPointBytes, sd.filename));
      }
    }
  }
  if (missing) occloop::log().warn("{} of {} sample_data files are missing", missing, tables_.sample_data.size());
}

void Dataset::problem(std::string text) {
  ++problem_count_;
  if (problems_.size() < kMaxListedProblems) {
    problems_.push_back(std::move(text));
  } else if (problems_.size() == kMaxListedProblems) {
    problems_.push_back("... further problems not listed");
  }
}

void Dataset::index() {
  auto report = [this](std::string s) { problem(std::move(s)); };
  const Tables& t = tables_;
  buildIndex(t.scene, scene_index_, "scene", report);
  buildIndex(t.sample, sample_index_, "sample", report);
  buildIndex(t.sample_data, sample_data_index_, "sample_data", report);
  buildIndex(t.sample_annotation, annotation_index_, "sample_annotation", report);
  buildIndex(t.instance, instance_index_, "instance", report);
  buildIndex(t.category, category_index_, "category", report);
  buildIndex(t.ego_pose, ego_pose_index_, "ego_pose", report);
  buildIndex(t.calibrated_sensor, calibrated_sensor_index_, "calibrated_sensor", report);
  buildIndex(t.sensor, sensor_index_, "sensor", report);
  buildIndex(t.log, log_index_, "log", report);
  {
    std::vector<std::pair<Token, std::uint32_t>> by_sd;
    for (std::uint32_t i = 0; i < t.lidarseg.size(); ++i) by_sd.emplace_back(t.lidarseg[i].sample_data_token, i);
    lidarseg_by_sd_.build(std::move(by_sd), nullptr);
  }

  sample_key_data_.assign(t.sample.size(), {});
  sample_annotations_.assign(t.sample.size(), {});
  for (std::uint32_t i = 0; i < t.sample_data.size(); ++i) {
    const SampleData& sd = t.sample_data[i];
    auto s = sample_index_.find(sd.sample_token);
    if (!s) {
      problem("sample_data " + sd.token.str() + ": sample_token " + sd.sample_token.str() + " not in sample");
    } else if (sd.is_key_frame) {
      sample_key_data_[*s].push_back(i);
    }
    if (!ego_pose_index_.find(sd.ego_pose_token)) {
      problem("sample_data " + sd.token.str() + ": ego_pose_token " + sd.ego_pose_token.str() + " not in ego_pose");
    }
    auto cs = calibrated_sensor_index_.find(sd.calibrated_sensor_token);
    if (!cs) {
      problem("sample_data " + sd.token.str() + ": calibrated_sensor_token " + sd.calibrated_sensor_token.str() +
              " not in calibrated_sensor");
    }
  }
  for (std::uint32_t i = 0; i < t.sample_annotation.size(); ++i) {
    const SampleAnnotation& a = t.sample_annotation[i];
    auto s = sample_index_.find(a.sample_token);
    if (!s) {
      problem("sample_annotation " + a.token.str() + ": sample_token " + a.sample_token.str() + " not in sample");
    } else {
      sample_annotations_[*s].push_back(i);
    }
    auto inst = instance_index_.find(a.instance_token);
    if (!inst) {
      problem("sample_annotation " + a.token.str() + ": instance_token " + a.instance_token.str() +
              " not in instance");
    }
  }
  checkInstancesAndSensors(t, category_index_, annotation_index_, sensor_index_, report);
  checkSceneChains(t, sample_index_, log_index_, report);
  checkLinks(t.sample, sample_index_, "sample", report);
  checkLinks(t.sample_data, sample_data_index_, "sample_data", report);
  checkLinks(t.sample_annotation, annotation_index_, "sample_annotation", report);
  checkGeometry(t, report);
  checkReferences(t, report);
  // Key-frame sample_data in a stable order: by channel name (a row whose sensor is missing, a
  // problem listed above, sorts first).
  const auto channel = [this](std::uint32_t k) {
    const auto cs = calibrated_sensor_index_.find(tables_.sample_data[k].calibrated_sensor_token);
    const auto sensor = cs ? sensor_index_.find(tables_.calibrated_sensor[*cs].sensor_token) : std::nullopt;
    return sensor ? tables_.sensor[*sensor].channel : std::string();
  };
  checkLidarKeyFrames(t, sample_key_data_, channel, report);
  for (auto& list : sample_key_data_) {
    std::sort(list.begin(), list.end(), [&](std::uint32_t a, std::uint32_t b) { return channel(a) < channel(b); });
  }
}

template <class Row>
const Row& Dataset::lookup(const std::vector<Row>& rows, const TokenIndex& idx, const Token& t,
                           const char* table) const {
  auto i = idx.find(t);
  if (!i) throw DatasetError(std::string(table) + ": no row with token '" + t.str() + "'");
  return rows[*i];
}

const Scene& Dataset::scene(const Token& t) const { return lookup(tables_.scene, scene_index_, t, "scene"); }
const Sample& Dataset::sample(const Token& t) const { return lookup(tables_.sample, sample_index_, t, "sample"); }
const Sample& Dataset::sampleOrFirst(const std::string& token_text) const {
  if (!token_text.empty()) return sample(Token::fromString(token_text));
  if (tables_.sample.empty()) {
    throw DatasetError((dataroot_ / version_ / "sample.json").string() +
                       ": the sample table has no rows, so there is no sample to use");
  }
  return tables_.sample.front();
}

const SampleData& Dataset::sampleData(const Token& t) const {
  return lookup(tables_.sample_data, sample_data_index_, t, "sample_data");
}
const SampleAnnotation& Dataset::annotation(const Token& t) const {
  return lookup(tables_.sample_annotation, annotation_index_, t, "sample_annotation");
}
const Instance& Dataset::instance(const Token& t) const {
  return lookup(tables_.instance, instance_index_, t, "instance");
}
const Category& Dataset::category(const Token& t) const {
  return lookup(tables_.category, category_index_, t, "category");
}
const EgoPose& Dataset::egoPose(const Token& t) const {
  return lookup(tables_.ego_pose, ego_pose_index_, t, "ego_pose");
}
const CalibratedSensor& Dataset::calibratedSensor(const Token& t) const {
  return lookup(tables_.calibrated_sensor, calibrated_sensor_index_, t, "calibrated_sensor");
}
const Sensor& Dataset::sensor(const Token& t) const { return lookup(tables_.sensor, sensor_index_, t, "sensor"); }
const Log& Dataset::log(const Token& t) const { return lookup(tables_.log, log_index_, t, "log"); }

std::vector<const Sample*> Dataset::samplesOf(const Scene& sc) const {
  std::vector<const Sample*> out;
  Token cur = sc.first_sample_token;
  while (!cur.empty() && out.size() <= tables_.sample.size()) {
    const Sample& s = sample(cur);
    out.push_back(&s);
    if (cur == sc.last_sample_token) break;
    cur = s.next;
  }
  return out;
}

const Sensor& Dataset::sensorOf(const SampleData& sd) const {
  return sensor(calibratedSensor(sd.calibrated_sensor_token).sensor_token);
}

const SampleData* Dataset::sampleDataOf(const Sample& s, const std::string& channel) const {
  const auto i = sample_index_.find(s.token);
  if (!i) throw DatasetError("sample: no row with token '" + s.token.str() + "'");
  for (std::uint32_t k : sample_key_data_[*i]) {
    if (sensorOf(tables_.sample_data[k]).channel == channel) return &tables_.sample_data[k];
  }
  return nullptr;
}

std::vector<const SampleData*> Dataset::sampleDataOf(const Sample& s) const {
  const auto i = sample_index_.find(s.token);
  if (!i) throw DatasetError("sample: no row with token '" + s.token.str() + "'");
  std::vector<const SampleData*> out;
  for (std::uint32_t k : sample_key_data_[*i]) out.push_back(&tables_.sample_data[k]);
  return out;
}

std::vector<const SampleAnnotation*> Dataset::annotationsOf(const Sample& s) const {
  const auto i = sample_index_.find(s.token);
  if (!i) throw DatasetError("sample: no row with token '" + s.token.str() + "'");
  std::vector<const SampleAnnotation*> out;
  for (std::uint32_t k : sample_annotations_[*i]) out.push_back(&tables_.sample_annotation[k]);
  return out;
}

std::vector<std::string> Dataset::channels() const {
  std::set<std::string> names;
  for (const auto& s : tables_.sensor) names.insert(s.channel);
  return {names.begin(), names.end()};
}

std::vector<const SampleData*> Dataset::sweepsBefore(const SampleData& key, int max_sweeps) const {
  std::vector<const SampleData*> out;
  Token cur = key.prev;
  while (!cur.empty() && static_cast<int>(out.size()) < max_sweeps) {
    const SampleData& sd = sampleData(cur);
    out.push_back(&sd);
    cur = sd.prev;
  }
  return out;
}

SE3 Dataset::globalFromEgo(const SampleData& sd) const {
  const EgoPose& p = egoPose(sd.ego_pose_token);
  return SE3::fromNuScenes(p.translation, p.rotation);
}

SE3 Dataset::egoFromSensor(const SampleData& sd) const {
  const CalibratedSensor& c = calibratedSensor(sd.calibrated_sensor_token);
  return SE3::fromNuScenes(c.translation, c.rotation);
}

PinholeCamera Dataset::camera(const SampleData& sd) const {
  const CalibratedSensor& c = calibratedSensor(sd.calibrated_sensor_token);
  if (c.camera_intrinsic.size() != 9) {
    throw DatasetError("sample_data " + sd.token.str() + ": not a camera (calibrated_sensor " + c.token.str() +
                       " has no camera_intrinsic)");
  }
  PinholeCamera cam;
  for (int r = 0; r < 3; ++r) {
    for (int k = 0; k < 3; ++k) cam.intrinsic(r, k) = c.camera_intrinsic[r * 3 + k];
  }
  cam.width = sd.width > 0 ? sd.width : 1600;
  cam.height = sd.height > 0 ? sd.height : 900;
  cam.ego_from_camera = SE3::fromNuScenes(c.translation, c.rotation);
  return cam;
}

Eigen::Matrix4d Dataset::imgFromFrame(const SampleData& sd, const SE3& global_from_frame) const {
  const PinholeCamera pc = camera(sd);
  Eigen::Matrix4d k = Eigen::Matrix4d::Identity();
  k.topLeftCorner<3, 3>() = pc.intrinsic;
  const SE3 camera_from_frame = (globalFromEgo(sd) * pc.ego_from_camera).inverse() * global_from_frame;
  return k * camera_from_frame.matrix();
}

Eigen::Vector3d Dataset::velocity(const SampleAnnotation& cur, double max_time_diff) const {
  const bool has_prev = !cur.prev.empty(), has_next = !cur.next.empty();
  const Eigen::Vector3d nan = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  if (!has_prev && !has_next) return nan;
  const SampleAnnotation& first = has_prev ? annotation(cur.prev) : cur;
  const SampleAnnotation& last = has_next ? annotation(cur.next) : cur;
  const Eigen::Vector3d diff = Eigen::Vector3d(last.translation[0], last.translation[1], last.translation[2]) -
                               Eigen::Vector3d(first.translation[0], first.translation[1], first.translation[2]);
  const double dt = 1e-6 * double(sample(last.sample_token).timestamp - sample(first.sample_token).timestamp);
  if (has_prev && has_next) max_time_diff *= 2;
  if (dt > max_time_diff || dt <= 0) return nan;
  return diff / dt;
}

Box3D Dataset::box(const SampleAnnotation& a) const {
  Box3D b;
  b.center = Eigen::Vector3d(a.translation[0], a.translation[1], a.translation[2]);
  b.size = Box3D::sizeFromNuScenes(a.size);
  b.rotation = quaternionFromWxyz(a.rotation);
  b.velocity = velocity(a);
  b.token = a.token.str();
  b.instance = a.instance_token.str();
  if (auto inst = instance_index_.find(a.instance_token)) {
    if (auto cat = category_index_.find(tables_.instance[*inst].category_token)) {
      b.category = tables_.category[*cat].name;
    }
  }
  return b;
}

std::vector<Box3D> Dataset::boxes(const Sample& s, BoxFrame frame, const SampleData* reference) const {
  if (frame != BoxFrame::Global && reference == nullptr) {
    reference = sampleDataOf(s, "LIDAR_TOP");
    if (!reference) {
      throw DatasetError("sample " + s.token.str() + ": no LIDAR_TOP key frame to define the " +
                         std::string(frame == BoxFrame::Ego ? "ego" : "sensor") + " frame");
    }
  }
  SE3 target_from_global;
  if (frame == BoxFrame::Ego) target_from_global = globalFromEgo(*reference).inverse();
  if (frame == BoxFrame::Sensor) target_from_global = globalFromSensor(*reference).inverse();
  std::vector<Box3D> out;
  for (const SampleAnnotation* a : annotationsOf(s)) out.push_back(box(*a).transformed(target_from_global));
  return out;
}

std::filesystem::path Dataset::pathOf(const SampleData& sd) const {
  auto p = dataroot_ / sd.filename;
  if (!std::filesystem::exists(p)) {
    throw DatasetError("sample_data " + sd.token.str() + ": file not found: " + p.string());
  }
  return p;
}

LidarPointCloud Dataset::loadLidar(const SampleData& sd) const { return readPcdBin(pathOf(sd), 5); }

ImageRGB Dataset::loadImage(const SampleData& sd) const { return readImage(pathOf(sd)); }

std::optional<std::vector<std::uint8_t>> Dataset::loadLidarseg(const SampleData& sd) const {
  auto i = lidarseg_by_sd_.find(sd.token);
  if (!i) return std::nullopt;
  const Lidarseg& l = tables_.lidarseg[*i];
  const auto path = dataroot_ / l.filename;
  if (!std::filesystem::exists(path)) {
    throw DatasetError("lidarseg " + l.token.str() + ": file not found: " + path.string());
  }
  auto labels = readLidarseg(path, loadLidar(sd).size());
  // A label is a category index of category.json (nuScenes' 32 where the table has no index field).
  std::vector<bool> known(256, false);
  bool any_index = false;
  for (const Category& c : tables_.category) {
    if (c.index >= 0 && c.index < 256) known[static_cast<std::size_t>(c.index)] = any_index = true;
  }
  if (!any_index) std::fill(known.begin(), known.begin() + lidarseg::kNumCategories, true);
  for (std::size_t p = 0; p < labels.size(); ++p) {
    if (!known[labels[p]]) {
      throw DatasetError("lidarseg " + l.token.str() + ": point " + std::to_string(p) + " of " + path.string() +
                         " has label " + std::to_string(labels[p]) + ", which no category's index holds");
    }
  }
  return labels;
}

}  // namespace occloop::nuscenes
