// The main of the planning and simulation benchmarks: the allocator set up as the occloop command
// sets it (core/process/allocator.hpp; OCCLOOP_SYSTEM_MALLOC=1 keeps glibc's defaults), so that
// what they measure is what a run does.

#include <benchmark/benchmark.h>

#include "core/process/allocator.hpp"

int main(int argc, char** argv) {
  occloop::keepFreedMemoryForReuse();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
