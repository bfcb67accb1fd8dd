#include "core/formats/occupancy_io.hpp"

#include <fmt/format.h>

#include <cmath>

#include "core/formats/json_io.hpp"
#include "core/log/log.hpp"

namespace occloop {
namespace fs = std::filesystem;

std::string_view toString(OccFormat f) {
  switch (f) {
    case OccFormat::OpenOccV1:
      return "openocc_v1";
    case OccFormat::Occ3D:
      return "occ3d";
    case OccFormat::OpenOccV2:
      return "openocc_v2";
  }
  return "?";
}

OccFormat occFormatFromString(std::string_view name) {
  if (name == "openocc_v1") return OccFormat::OpenOccV1;
  if (name == "occ3d") return OccFormat::Occ3D;
  if (name == "openocc_v2") return OccFormat::OpenOccV2;
  throw std::invalid_argument("unknown occupancy format '" + std::string(name) +
                              "' (known: openocc_v1, occ3d, openocc_v2)");
}

namespace {

// Dense [x][y][z] (C order) <-> the volume's flat order.
void checkDense(const NpyArray& a, const VoxelGridSpec& spec, const std::string& what, std::size_t trailing = 0) {
  std::vector<std::size_t> expect = {std::size_t(spec.dims.x()), std::size_t(spec.dims.y()),
                                     std::size_t(spec.dims.z())};
  if (trailing) expect.push_back(trailing);
  if (a.shape != expect) {
    std::string e;
    for (auto d : expect) e += (e.empty() ? "" : ", ") + std::to_string(d);
    throw FormatError(what + " is " + a.describe() + ", expected shape (" + e + ")");
  }
}

template <class T>
std::vector<T> denseToFlat(const std::vector<T>& xyz, const VoxelGridSpec& spec, std::size_t channels = 1) {
  std::vector<T> out(xyz.size());
  const int nx = spec.dims.x(), ny = spec.dims.y(), nz = spec.dims.z();
  for (int x = 0; x < nx; ++x) {
    for (int y = 0; y < ny; ++y) {
      for (int z = 0; z < nz; ++z) {
        const std::size_t src = ((std::size_t(x) * ny + y) * nz + z) * channels;
        const std::size_t dst = std::size_t(spec.flatIndex(x, y, z)) * channels;
        for (std::size_t c = 0; c < channels; ++c) out[dst + c] = xyz[src + c];
      }
    }
  }
  return out;
}

template <class T>
std::vector<T> flatToDense(const std::vector<T>& flat, const VoxelGridSpec& spec, std::size_t channels = 1) {
  std::vector<T> out(flat.size());
  const int nx = spec.dims.x(), ny = spec.dims.y(), nz = spec.dims.z();
  for (int x = 0; x < nx; ++x) {
    for (int y = 0; y < ny; ++y) {
      for (int z = 0; z < nz; ++z) {
        const std::size_t dst = ((std::size_t(x) * ny + y) * nz + z) * channels;
        const std::size_t src = std::size_t(spec.flatIndex(x, y, z)) * channels;
        for (std::size_t c = 0; c < channels; ++c) out[dst + c] = flat[src + c];
      }
    }
  }
  return out;
}

std::vector<std::size_t> denseShape(const VoxelGridSpec& spec) {
  return {std::size_t(spec.dims.x()), std::size_t(spec.dims.y()), std::size_t(spec.dims.z())};
}

void checkLabels(const std::vector<std::uint8_t>& labels, ClassScheme scheme, const std::string& what) {
  const int n = numLabels(scheme);
  for (std::size_t i = 0; i < labels.size(); ++i) {
    if (labels[i] >= n) {
      throw FormatError(what + ": label " + std::to_string(labels[i]) + " at element " + std::to_string(i) +
                        " is outside the " + std::string(toString(scheme)) + " class table (0.." +
                        std::to_string(n - 1) + ")");
    }
  }
}

std::vector<Eigen::Vector2f> toFlow(const std::vector<float>& v) {
  std::vector<Eigen::Vector2f> out(v.size() / 2);
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = {v[2 * i], v[2 * i + 1]};
  return out;
}

std::vector<float> fromFlow(const std::vector<Eigen::Vector2f>& f) {
  std::vector<float> out(f.size() * 2);
  for (std::size_t i = 0; i < f.size(); ++i) {
    out[2 * i] = f[i].x();
    out[2 * i + 1] = f[i].y();
  }
  return out;
}

void requireGridShape(const OccupancyVolume& v, const std::string& what) {
  if (v.spec().numVoxels() <= 0) throw std::invalid_argument(what + ": empty volume");
}

nlohmann::json gridJson(const VoxelGridSpec& s) {
  return {{"name", s.name},
          {"min", {s.min.x(), s.min.y(), s.min.z()}},
          {"voxel_size", {s.voxel_size.x(), s.voxel_size.y(), s.voxel_size.z()}},
          {"dims", {s.dims.x(), s.dims.y(), s.dims.z()}}};
}

VoxelGridSpec gridFromJson(const nlohmann::json& j, const std::string& what) {
  try {
    VoxelGridSpec s;
    s.name = j.value("name", std::string("custom"));
    constexpr int kMaxDim = 4096;  // cells along an axis: far above any published grid (Occ3D 200, OpenOcc 512)
    for (int a = 0; a < 3; ++a) {
      s.min[a] = j.at("min").at(a).get<double>();
      s.voxel_size[a] = j.at("voxel_size").at(a).get<double>();
      const double dim = j.at("dims").at(a).get<double>();
      if (!std::isfinite(s.min[a]) || !(s.voxel_size[a] > 0) || !std::isfinite(s.voxel_size[a]) ||
          !(dim >= 1 && dim <= kMaxDim && dim == std::trunc(dim))) {
        throw FormatError(fmt::format("{}: 'grid' axis {}: min {}, voxel_size {}, dims {} (allowed: finite min, "
                                      "voxel_size > 0, dims 1 .. {})", what, a, s.min[a], s.voxel_size[a], dim, kMaxDim));
      }
      s.dims[a] = static_cast<int>(dim);
    }
    return s;
  } catch (const nlohmann::json::exception& e) {
    throw FormatError(what + ": malformed 'grid' (needs min, voxel_size, dims): " + e.what());
  }
}

}  // namespace

// ---------------------------------------------------------------------------------------------
namespace {
OccupancyVolume occ3dFrom(const NpzArchive& npz, const fs::path& path) {
  const VoxelGridSpec spec = VoxelGridSpec::preset("occ3d");
  const NpyArray& sem = npzMember(npz, "semantics", path);
  checkDense(sem, spec, path.string() + ":semantics");
  OccupancyVolume v(spec, VolumeFrame::Ego, ClassScheme::Occ3D);
  v.labels() = denseToFlat(sem.toVector<std::uint8_t>(path.string() + ":semantics"), spec);
  checkLabels(v.labels(), ClassScheme::Occ3D, path.string() + ":semantics");
  if (npz.count("mask_camera")) {
    const NpyArray& m = npz.at("mask_camera");
    checkDense(m, spec, path.string() + ":mask_camera");
    v.enableCameraMask() = denseToFlat(m.toVector<std::uint8_t>(path.string() + ":mask_camera"), spec);
  }
  if (npz.count("mask_lidar")) {
    const NpyArray& m = npz.at("mask_lidar");
    checkDense(m, spec, path.string() + ":mask_lidar");
    v.enableLidarMask() = denseToFlat(m.toVector<std::uint8_t>(path.string() + ":mask_lidar"), spec);
  }
  return v;
}

}  // namespace

void writeOcc3d(const fs::path& path, const OccupancyVolume& v) {
  requireGridShape(v, path.string());
  if (v.scheme() != ClassScheme::Occ3D) {
    throw std::invalid_argument(path.string() + ": writeOcc3d needs an Occ3D-scheme volume (convert it first)");
  }
  const auto shape = denseShape(v.spec());
  NpzArchive npz;
  npz["semantics"] = NpyArray::from(shape, flatToDense(v.labels(), v.spec()));
  const std::vector<std::uint8_t> ones(v.labels().size(), 1);
  npz["mask_camera"] = NpyArray::from(shape, flatToDense(v.hasCameraMask() ? v.cameraMask() : ones, v.spec()));
  npz["mask_lidar"] = NpyArray::from(shape, flatToDense(v.hasLidarMask() ? v.lidarMask() : ones, v.spec()));
  writeNpz(path, npz, true);
}

namespace {
OccupancyVolume openOccV2From(const NpzArchive& npz, const fs::path& path) {
  const VoxelGridSpec spec = VoxelGridSpec::preset("openocc_v2");
  const NpyArray& sem = npzMember(npz, "semantics", path);
  checkDense(sem, spec, path.string() + ":semantics");
  OccupancyVolume v(spec, VolumeFrame::Ego, ClassScheme::OpenOcc);
  v.labels() = denseToFlat(sem.toVector<std::uint8_t>(path.string() + ":semantics"), spec);
  checkLabels(v.labels(), ClassScheme::OpenOcc, path.string() + ":semantics");
  if (npz.count("flow")) {
    const NpyArray& f = npz.at("flow");
    checkDense(f, spec, path.string() + ":flow", 2);
    v.enableFlow() = toFlow(denseToFlat(f.toVector<float>(path.string() + ":flow"), spec, 2));
  }
  return v;
}

}  // namespace

OccupancyVolume readOcc3d(const fs::path& path) { return occ3dFrom(readNpz(path), path); }
OccupancyVolume readOpenOccV2(const fs::path& path) { return openOccV2From(readNpz(path), path); }

void writeOpenOccV2(const fs::path& path, const OccupancyVolume& v) {
  requireGridShape(v, path.string());
  if (v.scheme() != ClassScheme::OpenOcc) {
    throw std::invalid_argument(path.string() + ": writeOpenOccV2 needs an OpenOcc-scheme volume (convert it first)");
  }
  auto shape = denseShape(v.spec());
  NpzArchive npz;
  npz["semantics"] = NpyArray::from(shape, flatToDense(v.labels(), v.spec()));
  if (v.hasFlow()) {
    shape.push_back(2);
    npz["flow"] = NpyArray::from(shape, flatToDense(fromFlow(v.flow()), v.spec(), 2));
  }
  writeNpz(path, npz, true);
}

// ---------------------------------------------------------------------------------------------
OpenOccV1Files OpenOccV1Files::fromPath(const fs::path& p) {
  std::string s = p.string();
  const std::string suffix = "_occ.npy";
  if (s.size() > suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0) {
    s.resize(s.size() - suffix.size());
  }
  return {s + "_occ.npy", s + "_flow.npy", s + "_occ_invalid.npy"};
}

OccupancyVolume readOpenOccV1(const fs::path& occ_file, const VoxelGridSpec& spec, VolumeFrame frame) {
  const OpenOccV1Files files = OpenOccV1Files::fromPath(occ_file);
  const NpyArray occ = readNpy(files.occ);
  if (occ.shape.size() != 2 || occ.shape[1] != 2) {
    throw FormatError(files.occ.string() + " is " + occ.describe() + ", expected (N, 2) [flat index, class]");
  }
  const auto rows = occ.toVector<std::int64_t>(files.occ.string());
  OccupancyVolume v(spec, frame, ClassScheme::OpenOcc);
  const std::int64_t n_voxels = spec.numVoxels();
  for (std::size_t r = 0; r < occ.shape[0]; ++r) {
    const std::int64_t flat = rows[2 * r], cls = rows[2 * r + 1];
    if (flat < 0 || flat >= n_voxels) {
      throw FormatError(files.occ.string() + ": row " + std::to_string(r) + " has flat index " +
                        std::to_string(flat) + ", outside the grid (" + std::to_string(n_voxels) + " voxels)");
    }
    if (cls < 0 || cls >= openocc::kNumLabels) {
      throw FormatError(files.occ.string() + ": row " + std::to_string(r) + " has class " + std::to_string(cls) +
                        ", outside 0..16");
    }
    v.labels()[flat] = static_cast<std::uint8_t>(cls);
  }
  if (fs::exists(files.flow)) {
    const NpyArray flow = readNpy(files.flow);
    if (flow.shape.size() != 2 || flow.shape[1] != 2 || flow.shape[0] != occ.shape[0]) {
      throw FormatError(files.flow.string() + " is " + flow.describe() + ", expected (" +
                        std::to_string(occ.shape[0]) + ", 2), row-aligned with " + files.occ.filename().string());
    }
    const auto f = flow.toVector<float>(files.flow.string());
    auto& vf = v.enableFlow();
    for (std::size_t r = 0; r < occ.shape[0]; ++r) vf[rows[2 * r]] = {f[2 * r], f[2 * r + 1]};
  }
  if (fs::exists(files.invalid)) {
    const NpyArray inv = readNpy(files.invalid);
    auto& mask = v.enableCameraMask(1);
    for (std::int64_t flat : inv.toVector<std::int64_t>(files.invalid.string())) {
      if (flat < 0 || flat >= n_voxels) {
        throw FormatError(files.invalid.string() + ": flat index " + std::to_string(flat) + " outside the grid");
      }
      mask[flat] = 0;
    }
  }
  return v;
}

OpenOccV1Files writeOpenOccV1(const fs::path& prefix, const OccupancyVolume& v) {
  if (v.scheme() != ClassScheme::OpenOcc) {
    throw std::invalid_argument(prefix.string() + ": writeOpenOccV1 needs an OpenOcc-scheme volume (convert it first)");
  }
  const OpenOccV1Files files = OpenOccV1Files::fromPath(prefix);
  if (files.occ.has_parent_path()) fs::create_directories(files.occ.parent_path());
  // int32 rows and indices: flat indices of a 200 x 200 x 16 grid fit, and the files halve.
  std::vector<std::int32_t> rows;
  std::vector<float> flow;
  const std::uint8_t free = v.freeLabel();
  for (std::size_t i = 0; i < v.labels().size(); ++i) {
    if (v.labels()[i] == free) continue;
    rows.push_back(static_cast<std::int32_t>(i));
    rows.push_back(v.labels()[i]);
    if (v.hasFlow()) {
      flow.push_back(v.flow()[i].x());
      flow.push_back(v.flow()[i].y());
    }
  }
  const std::size_t n = rows.size() / 2;
  writeNpy(files.occ, NpyArray::from({n, 2}, rows));
  if (v.hasFlow()) writeNpy(files.flow, NpyArray::from({n, 2}, flow));
  if (v.hasCameraMask()) {
    std::vector<std::int32_t> invalid;
    for (std::size_t i = 0; i < v.cameraMask().size(); ++i) {
      if (!v.cameraMask()[i]) invalid.push_back(static_cast<std::int32_t>(i));
    }
    writeNpy(files.invalid, NpyArray::from({invalid.size()}, invalid));
  }
  return files;
}

namespace {

VolumeFrame frameOf(const nlohmann::json& frame, const fs::path& path) {
  try {
    if (frame.is_string()) return volumeFrameFromString(frame.get<std::string>());
  } catch (const std::invalid_argument& e) {
    throw FormatError(path.string() + ": " + e.what());
  }
  throw FormatError(path.string() + ": 'frame' is " + frame.dump() + " (allowed: \"lidar\", \"ego\")");
}

}  // namespace

OpenOccIndex readOpenOccIndex(const fs::path& path) {
  nlohmann::json j = readJsonFile(path);
  OpenOccIndex index;
  const nlohmann::json* scenes = &j;
  if (j.contains("scenes")) {
    scenes = &j["scenes"];
    if (j.contains("grid")) index.spec = gridFromJson(j["grid"], path.string());
    if (j.contains("frame")) index.frame = frameOf(j["frame"], path);
  }
  if (!scenes->is_object()) throw FormatError(path.string() + ": expected scene -> sample token -> paths");
  for (const auto& [scene, samples] : scenes->items()) {
    if (!samples.is_object()) throw FormatError(path.string() + ": scene '" + scene + "' is not an object");
    for (const auto& [token, paths] : samples.items()) {
      OpenOccIndexEntry e{scene, token, {}, {}, {}};
      if (paths.is_string()) {
        e.occ = paths.get<std::string>();
      } else if (paths.is_object()) {
        for (const auto& [k, val] : paths.items()) {
          if (!val.is_string()) continue;
          if (k.find("invalid") != std::string::npos) {
            e.invalid = val.get<std::string>();
          } else if (k.find("flow") != std::string::npos) {
            e.flow = val.get<std::string>();
          } else if (k.find("occ") != std::string::npos) {
            e.occ = val.get<std::string>();
          }
        }
      }
      if (e.occ.empty()) {
        throw FormatError(path.string() + ": scene '" + scene + "' sample '" + token + "' has no occupancy path");
      }
      index.entries.push_back(std::move(e));
    }
  }
  return index;
}

void writeOpenOccIndex(const fs::path& path, const OpenOccIndex& index) {
  nlohmann::ordered_json scenes = nlohmann::ordered_json::object();
  for (const auto& e : index.entries) {
    nlohmann::ordered_json paths = {{"occ_path", e.occ.string()}};
    if (!e.flow.empty()) paths["flow_path"] = e.flow.string();
    if (!e.invalid.empty()) paths["invalid_path"] = e.invalid.string();
    scenes[e.scene][e.sample_token] = paths;
  }
  nlohmann::ordered_json j = {{"format", "openocc_v1"},
                              {"class_order", "openocc"},
                              {"frame", std::string(toString(index.frame))},
                              {"grid", gridJson(index.spec)},
                              {"scenes", scenes}};
  writeJsonFile(path, j, 1);
}

OccupancyVolume readOpenOccV1Entry(const fs::path& index_json, const OpenOccIndex& index,
                                   const OpenOccIndexEntry& entry) {
  const fs::path base = index_json.parent_path();
  const fs::path occ = entry.occ.is_absolute() ? entry.occ : base / entry.occ;
  return readOpenOccV1(occ, index.spec, index.frame);
}

OccupancyVolume readOccupancyFile(const fs::path& path, OccFormat* detected) {
  if (!fs::exists(path)) throw FormatError(path.string() + ": no such file or folder");
  auto firstIndexIn = [](const fs::path& dir) -> std::optional<fs::path> {
    std::vector<fs::path> found;
    for (const auto& e : fs::directory_iterator(dir)) {
      if (e.path().extension() == ".json") found.push_back(e.path());
    }
    std::sort(found.begin(), found.end());
    if (found.empty()) return std::nullopt;
    return found.front();
  };
  fs::path p = path;
  if (fs::is_directory(p)) {
    auto idx = firstIndexIn(p);
    if (!idx) throw FormatError(path.string() + ": folder has no OpenOcc index JSON");
    p = *idx;
  }
  const std::string name = p.filename().string();
  if (p.extension() == ".json") {
    if (detected) *detected = OccFormat::OpenOccV1;
    const OpenOccIndex index = readOpenOccIndex(p);
    if (index.entries.empty()) throw FormatError(p.string() + ": the index lists no samples");
    if (index.entries.size() > 1) log().info("{}: {} samples, reading the first", p.string(), index.entries.size());
    return readOpenOccV1Entry(p, index, index.entries.front());
  }
  if (p.extension() == ".npy") {
    if (detected) *detected = OccFormat::OpenOccV1;
    if (auto idx = firstIndexIn(p.parent_path().empty() ? fs::path(".") : p.parent_path())) {
      const OpenOccIndex index = readOpenOccIndex(*idx);
      return readOpenOccV1(p, index.spec, index.frame);
    }
    return readOpenOccV1(p, VoxelGridSpec::preset("openocc_v1"), VolumeFrame::Lidar);
  }
  if (p.extension() == ".npz") {
    const NpzArchive npz = readNpz(p);
    if (npz.count("mask_camera") || npz.count("mask_lidar") || !npz.count("flow")) {
      if (detected) *detected = OccFormat::Occ3D;
      return occ3dFrom(npz, p);
    }
    if (detected) *detected = OccFormat::OpenOccV2;
    return openOccV2From(npz, p);
  }
  throw FormatError(path.string() + ": unknown occupancy file (expected an OpenOcc index .json, an _occ.npy or a "
                                    "labels.npz)");
}

}  // namespace occloop
