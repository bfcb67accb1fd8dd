#pragma once
// Data-parallel training over processes with torch's c10d: Gloo (CPU tensors; the only backend
// of Debian's libtorch). Processes meet through a c10d FileStore at a path they share, so nothing
// but the loopback interface is used on one machine. With a CUDA libtorch, NCCL is the faster
// backend for GPU tensors; this group moves the reduced buffer to the CPU for Gloo and back.
//
// How train-occ uses it: each process takes its share of every batch, the batch's loss divisors
// (occupied voxels, foreground voxels, BEV cells) are all-reduced so that each process divides by
// the whole batch's counts, the gradients are summed over the processes after backward, and
// every process takes the same optimizer step.

#include <torch/torch.h>

#include <filesystem>
#include <memory>
#include <vector>

namespace c10d {
class ProcessGroupGloo;
}

namespace occloop {

class DataParallelGroup {
 public:
  // Joins the group of `world` processes as `rank`, meeting at `store` (a file path that every
  // process names; the caller removes it before the first process starts). Blocks until all have
  // joined.
  DataParallelGroup(int rank, int world, const std::filesystem::path& store);
  ~DataParallelGroup();
  DataParallelGroup(const DataParallelGroup&) = delete;
  DataParallelGroup& operator=(const DataParallelGroup&) = delete;

  int rank() const { return rank_; }
  int world() const { return world_; }

  // Sums `values` over the processes (every process gets the sums).
  std::vector<double> sum(const std::vector<double>& values);
  // Sums the gradients of `parameters` over the processes, in one flat buffer.
  void sumGradients(const std::vector<torch::Tensor>& parameters);
  // Copies rank 0's values of `parameters` to every process.
  void broadcast(const std::vector<torch::Tensor>& parameters);
  void barrier();

 private:
  int rank_, world_;
  c10::intrusive_ptr<c10d::ProcessGroupGloo> group_;
};

}  // namespace occloop
