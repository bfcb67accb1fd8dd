#include "perception/occnet/data_parallel.hpp"

#include <torch/csrc/distributed/c10d/FileStore.hpp>
#include <torch/csrc/distributed/c10d/ProcessGroupGloo.hpp>

#include <chrono>
#include <stdexcept>
#include <string>

namespace occloop {

namespace {
constexpr std::chrono::milliseconds kCollectiveTimeout = std::chrono::hours(24);
}  // namespace

DataParallelGroup::DataParallelGroup(int rank, int world, const std::filesystem::path& store)
    : rank_(rank), world_(world) {
  if (world < 1 || rank < 0 || rank >= world) {
    throw std::invalid_argument("data-parallel group: rank " + std::to_string(rank) + " of " + std::to_string(world));
  }
  auto file_store = c10::make_intrusive<c10d::FileStore>(store.string(), world);
  // Rank 0 validates while the others wait at a barrier: a long collective timeout (c10d's
  // default, 30 min, is shorter than a full-size validation on CPUs).
  auto options = c10d::ProcessGroupGloo::Options::create(kCollectiveTimeout);
  options->devices.push_back(c10d::ProcessGroupGloo::createDeviceForHostname("127.0.0.1"));
  group_ = c10::make_intrusive<c10d::ProcessGroupGloo>(file_store, rank, world, options);
}

DataParallelGroup::~DataParallelGroup() = default;

std::vector<double> DataParallelGroup::sum(const std::vector<double>& values) {
  std::vector<at::Tensor> t = {torch::tensor(values, torch::kFloat64)};
  group_->allreduce(t)->wait();
  const auto out = t[0].contiguous();
  return {out.data_ptr<double>(), out.data_ptr<double>() + out.numel()};
}

void DataParallelGroup::sumGradients(const std::vector<torch::Tensor>& parameters) {
  std::vector<torch::Tensor> grads;
  for (const auto& p : parameters) {
    grads.push_back(p.grad().defined() ? p.grad().reshape(-1) : torch::zeros({p.numel()}, p.options()));
  }
  std::vector<at::Tensor> flat = {torch::cat(grads).to(torch::kCPU)};
  group_->allreduce(flat)->wait();
  int64_t offset = 0;
  torch::NoGradGuard no_grad;
  for (const auto& p : parameters) {
    const auto part = flat[0].narrow(0, offset, p.numel()).view_as(p).to(p.device());
    if (p.grad().defined()) {
      p.mutable_grad().copy_(part);
    } else {
      p.mutable_grad() = part.clone();
    }
    offset += p.numel();
  }
}

void DataParallelGroup::broadcast(const std::vector<torch::Tensor>& parameters) {
  torch::NoGradGuard no_grad;
  for (const auto& p : parameters) {
    std::vector<at::Tensor> t = {p.detach().to(torch::kCPU).contiguous()};
    group_->broadcast(t)->wait();
    p.copy_(t[0]);
  }
}

void DataParallelGroup::barrier() { group_->barrier()->wait(); }

}  // namespace occloop
