#pragma once
// Checkpoints of the planning core's torch modules (the GRU refiner, the learned cost volume): the
// weights in `<checkpoint>` (torch::save) and the module's parameters beside them in
// `<checkpoint>.yaml`, so that a checkpoint alone rebuilds its module.

#include <torch/torch.h>

#include <filesystem>
#include <stdexcept>
#include <string>

#include "core/config/yaml_config.hpp"
#include "core/formats/file_io.hpp"

namespace occloop {

template <class Net>
void saveTorchCheckpoint(Net& net, const std::filesystem::path& checkpoint) {
  if (checkpoint.has_parent_path()) std::filesystem::create_directories(checkpoint.parent_path());
  torch::save(net, checkpoint.string());
  saveYamlFile(toYaml(net->params()), checkpoint.string() + ".yaml");
}

// Loads saved weights into `net` in place; throws std::runtime_error naming `what` and the file.
template <class Net>
void loadTorchWeights(Net& net, const std::filesystem::path& checkpoint, const std::string& what) {
  requireRegularFileIfPresent(checkpoint);
  try {
    torch::load(net, checkpoint.string());
  } catch (const c10::Error& e) {
    throw std::runtime_error(what + ": cannot load " + checkpoint.string() + ": " +
                             e.what_without_backtrace());
  }
}

// The module of a checkpoint, in evaluation mode; throws std::runtime_error naming `what` and the
// file when it is missing or unreadable.
template <class Net, class Params>
Net loadTorchCheckpoint(const std::filesystem::path& checkpoint, const std::string& what) {
  if (!std::filesystem::exists(checkpoint))
    throw std::runtime_error(what + ": checkpoint not found: " + checkpoint.string());
  Net net(loadYamlFile<Params>(checkpoint.string() + ".yaml"));
  loadTorchWeights(net, checkpoint, what);
  net->eval();
  return net;
}

}  // namespace occloop
