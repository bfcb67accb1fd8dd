#!/usr/bin/env bash
# Configures (once) and builds the project into build/ (BUILD_DIR to change it). Extra arguments
# go to CMake at configure time, e.g. -DTorch_DIR=/opt/libtorch/share/cmake/Torch for a CUDA libtorch.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${BUILD_DIR:-$root/build}"
if [[ ! -f "$build/build.ninja" || $# -gt 0 ]]; then
  cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release "$@"
fi
cmake --build "$build" -j "$(nproc)"
