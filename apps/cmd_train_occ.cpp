// occloop train-occ --config configs/perception/X.yaml: trains an OccNet-family model on a
// dataroot's occupancy labels (sim/learn/occnet_training.hpp), alone or over --processes workers.

#include <fmt/format.h>

#include <iostream>
#include <memory>
#include <optional>
#include <thread>

#include "apps/cli_checks.hpp"
#include "apps/commands.hpp"
#include "apps/dataset_args.hpp"
#include "apps/torch_args.hpp"
#include "core/config/yaml_config.hpp"
#include "core/formats/file_io.hpp"
#include "core/formats/file_lock.hpp"
#include "core/log/log.hpp"
#include "perception/occnet/data_parallel.hpp"
#include "sim/learn/occnet_training.hpp"
#include "sim/pipeline/process_pool.hpp"
#include "sim/pipeline/run_info.hpp"

namespace occloop::apps {
namespace fs = std::filesystem;

namespace {

struct TrainOccArgs {
  std::string config = "configs/perception/occnet_tiny.yaml";
  DatasetArgs dataset;
  std::string out = "results/train_occ";
  TorchArgs torch;
  bool restart = false;
  int64_t stop_after_steps = 0;
  int processes = 1;
  std::string backend = "gloo";   // of --processes: gloo or nccl
  int rank = -1, world_size = 1;  // a worker of --processes
  std::string rendezvous;
};

// The training run of one process (sim/learn/occnet_training.hpp); the first (or only) one writes
// the results folder.
int trainProcess(const TrainOccArgs& args, const OccExperimentConfig& cfg, const fs::path& dataroot, DataParallelGroup* group) {
  const bool writer = !group || group->rank() == 0;
  const torch::Device device = torchDevice(args.torch, group ? group->rank() : 0);  // one GPU a process
  std::optional<OutputFolderLock> lock;
  if (writer) {
    lock.emplace(args.out, "train-occ");
    saveYamlFile(toYaml(cfg), fs::path(args.out) / "config.resolved.yaml");
    writeRunInfo(args.out, "train-occ");
  }
  requireVersionFolder(dataroot, cfg.data.version, args.config);
  const auto ds = nuscenes::Dataset::load(dataroot, cfg.data.version);
  trainOccNet({args.config, args.out, args.restart, args.stop_after_steps}, cfg, ds, dataroot, device, group);
  return 0;
}

// --processes N: N copies of this command, each told its rank, meeting at <out>/.rendezvous, each
// logging to <out>/rank<r>.log (rank 0's is the run's report, printed at the end).
int launchProcesses(const TrainOccArgs& args, const fs::path& dataroot) {
  const fs::path out = args.out, store = out / ".rendezvous";
  fs::create_directories(out);
  fs::remove(store);
  const int threads = args.torch.threads > 0
                          ? args.torch.threads
                          : std::max(1, static_cast<int>(std::thread::hardware_concurrency()) / args.processes);
  std::vector<ChildJob> jobs;
  for (int rank = 0; rank < args.processes; ++rank) {
    ChildJob job;
    job.argv = {currentExecutable().string(), "train-occ", "--config", args.config, "--dataroot", dataroot.string(),
                "--out", args.out, "--device", args.torch.device, "--threads", std::to_string(threads), "--backend", args.backend,
                "--rank", std::to_string(rank), "--world-size", std::to_string(args.processes),
                "--rendezvous", store.string()};
    if (args.restart) job.argv.push_back("--restart");
    if (args.stop_after_steps > 0) job.argv.insert(job.argv.end(), {"--stop-after-steps", std::to_string(args.stop_after_steps)});
    job.log = out / fmt::format("rank{}.log", rank);
    jobs.push_back(std::move(job));
  }
  std::cout << fmt::format("train-occ: {} processes of {} torch threads; rank 0 reports to {}\n", args.processes, threads,
                           jobs[0].log.string());
  std::vector<std::string> failures;
  runChildProcesses(jobs, args.processes, [&](std::size_t rank, const ChildOutcome& o) {
    if (!o.ok) failures.push_back(fmt::format("rank {}: {} (see {})", rank, o.describe(), jobs[rank].log.string()));
  });
  fs::remove(store);
  std::cout << readFileText(jobs[0].log);
  for (const auto& f : failures) std::cerr << "train-occ: " << f << "\n";
  return failures.empty() ? 0 : 1;
}

int runTrainOcc(const TrainOccArgs& args) {
  const auto cfg = loadOccExperimentConfig(args.config);
  const CollectiveBackend backend = collectiveBackendNamed(args.backend);
  if (backend == CollectiveBackend::nccl && !ncclAvailable()) {
    throw std::runtime_error("train-occ --backend nccl: this build has no NCCL (configure a CUDA libtorch build with -DOCCLOOP_NCCL=ON)");
  }
  if (backend == CollectiveBackend::nccl && args.torch.device != "cuda") {
    throw std::runtime_error("train-occ --backend nccl: NCCL reduces GPU tensors; add --device cuda");
  }
  if (backend == CollectiveBackend::nccl && args.processes > static_cast<int>(torch::cuda::device_count())) {
    throw std::runtime_error("train-occ --backend nccl: " + std::to_string(args.processes) + " processes, " +
                             std::to_string(torch::cuda::device_count()) + " GPUs (NCCL needs one GPU a process)");
  }
  DatasetArgs dataset = args.dataset;
  if (dataset.synth_config.empty()) dataset.synth_config = cfg.data.synth_config;
  const fs::path dataroot = resolveDataroot(dataset);  // once, before any worker starts
  if (args.processes > 1 && args.rank < 0) return launchProcesses(args, dataroot);
  std::unique_ptr<DataParallelGroup> group;
  if (args.world_size > 1) {
    group = std::make_unique<DataParallelGroup>(args.rank, args.world_size, args.rendezvous, backend,
                                                torchDevice(args.torch, args.rank));
  }
  return trainProcess(args, cfg, dataroot, group.get());
}

}  // namespace

Command addTrainOccCommand(CLI::App& app) {
  auto args = std::make_shared<TrainOccArgs>();
  args->dataset.synth_config.clear();  // the config's data.synth_config unless given
  CLI::App* sub = app.add_subcommand("train-occ", "Train an OccNet-family model on occupancy labels; validate per epoch");
  sub->add_option("--config", args->config, "Model and training config (configs/perception/)")
      ->capture_default_str()
      ->check(CLI::ExistingFile);
  addDatasetOptions(sub, args->dataset);
  sub->add_option("--out", args->out, "Results folder")->capture_default_str();
  addTorchOptions(sub, args->torch);
  sub->add_flag("--restart", args->restart, "Start again even where resume.pt exists");
  sub->add_option("--stop-after-steps", args->stop_after_steps,
                  "Stop after this many steps, writing a resume point (time-sliced training; 0: run to the end)")
      ->capture_default_str()
      ->check(inDomain(Domain::closed(0, 100000000)));
  sub->add_option("--processes", args->processes, "Data-parallel training over this many processes")
      ->capture_default_str()
      ->check(inDomain(Domain::closed(1, 64)));
  sub->add_option("--backend", args->backend, "Their collectives: gloo (CPU) or nccl (GPUs; a -DOCCLOOP_NCCL=ON build)")
      ->capture_default_str()
      ->check(CLI::IsMember({"gloo", "nccl"}));
  // Set by --processes for each worker it starts.
  sub->add_option("--rank", args->rank)->group("")->check(inDomain(Domain::closed(0, 63)));
  sub->add_option("--world-size", args->world_size)->group("")->check(inDomain(Domain::closed(1, 64)));
  sub->add_option("--rendezvous", args->rendezvous)->group("");
  return {sub, [args] { return runTrainOcc(*args); }};
}

}  // namespace occloop::apps
