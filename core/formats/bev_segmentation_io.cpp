#include "core/formats/bev_segmentation_io.hpp"

#include <nlohmann/json.hpp>

#include "core/formats/json_io.hpp"
#include "core/formats/npy.hpp"

namespace occloop {

void writeBevSegmentationIndex(const std::filesystem::path& json, const BevSegmentationIndex& index) {
  nlohmann::ordered_json j;
  j["format"] = kBevSegmentationFormat;
  j["frame"] = index.frame;
  j["layers"] = index.layers;
  j["grid"] = {{"min", {index.grid.min_x, index.grid.min_y}},
               {"resolution", index.grid.resolution},
               {"dims", {index.grid.nx, index.grid.ny}}};
  nlohmann::ordered_json samples = nlohmann::ordered_json::object();
  for (const auto& [token, e] : index.samples) {
    const Eigen::Matrix4d m = e.ego_from_frame.matrix();
    std::vector<double> flat;
    for (int r = 0; r < 4; ++r) {
      for (int c = 0; c < 4; ++c) flat.push_back(m(r, c));
    }
    samples[token] = {{"scene", e.scene}, {"file", e.file.generic_string()}, {"ego_from_frame", flat}};
  }
  j["samples"] = std::move(samples);
  writeJsonFile(json, j, 1);
}

BevSegmentationIndex readBevSegmentationIndex(const std::filesystem::path& json) {
  const nlohmann::json j = readJsonFile(json);
  const std::string what = json.string();
  auto need = [&](const nlohmann::json& node, const char* key, const std::string& where) -> const nlohmann::json& {
    if (!node.is_object() || !node.contains(key)) throw FormatError(what + ": " + where + "missing key '" + key + "'");
    return node.at(key);
  };
  try {
    if (need(j, "format", "").get<std::string>() != kBevSegmentationFormat) {
      throw FormatError(what + ": format is not " + std::string(kBevSegmentationFormat));
    }
    BevSegmentationIndex index;
    index.frame = need(j, "frame", "").get<std::string>();
    index.layers = need(j, "layers", "").get<std::vector<std::string>>();
    const auto& g = need(j, "grid", "");
    const auto min = need(g, "min", "grid: ").get<std::vector<double>>();
    const auto dims = need(g, "dims", "grid: ").get<std::vector<int>>();
    index.grid.resolution = need(g, "resolution", "grid: ").get<double>();
    if (min.size() != 2 || dims.size() != 2 || dims[0] < 1 || dims[1] < 1 || !(index.grid.resolution > 0)) {
      throw FormatError(what + ": grid: min [x, y], dims [nx, ny] >= 1 and a positive resolution needed");
    }
    index.grid.min_x = min[0], index.grid.min_y = min[1], index.grid.nx = dims[0], index.grid.ny = dims[1];
    for (const auto& [token, e] : need(j, "samples", "").items()) {
      const std::string where = "samples." + token + ": ";
      const auto m = need(e, "ego_from_frame", where).get<std::vector<double>>();
      if (m.size() != 16) throw FormatError(what + ": " + where + "ego_from_frame needs 16 numbers (4 x 4, row-major)");
      Eigen::Matrix4d mat;
      for (int r = 0; r < 4; ++r) {
        for (int c = 0; c < 4; ++c) mat(r, c) = m[static_cast<std::size_t>(r * 4 + c)];
      }
      index.samples[token] = {need(e, "scene", where).get<std::string>(), need(e, "file", where).get<std::string>(),
                              SE3(Eigen::Isometry3d(mat))};
    }
    return index;
  } catch (const nlohmann::json::exception& e) {
    throw FormatError(what + ": " + e.what());
  }
}

std::vector<std::vector<float>> readBevSegmentationLayers(const std::filesystem::path& index_json,
                                                          const BevSegmentationIndex& index,
                                                          const BevSegmentationEntry& entry,
                                                          const std::vector<std::string>& names) {
  const std::filesystem::path file = index_json.parent_path() / entry.file;
  const NpzArchive npz = readNpz(file);
  const BevGridSpec& g = index.grid;
  std::vector<std::vector<float>> layers;
  for (const auto& name : names) {
    const NpyArray& a = npzMember(npz, name, file);
    if (a.shape.size() != 2 || a.shape[0] != static_cast<std::size_t>(g.ny) || a.shape[1] != static_cast<std::size_t>(g.nx)) {
      throw FormatError(file.string() + ": " + name + " is not the index's " + std::to_string(g.ny) + " x " +
                        std::to_string(g.nx) + " grid");
    }
    layers.push_back(a.toVector<float>(file.string() + ":" + name));
  }
  return layers;
}

}  // namespace occloop
