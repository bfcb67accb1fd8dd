#!/usr/bin/env bash
# scripts/fuzz.sh [SECONDS] [TARGET...]: runs the fuzz targets (all by default: npy,
# nuscenes_tables, openocc_index, map_expansion, yaml_config, scenario) for SECONDS each (default 600) in the sanitizer tree
# (built by scripts/sanitize.sh). The corpus grows in build-sanitize/fuzz/work/corpus/<target>; a
# crash lands in build-sanitize/fuzz/work/artifacts/<target>/ (copy it to fuzz/regressions/<target>/
# once fixed, so that ctest replays it).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${SANITIZE_BUILD_DIR:-$root/build-sanitize}"
seconds="${1:-600}"
shift || true
targets=("$@")
[ "${#targets[@]}" -gt 0 ] || targets=(npy nuscenes_tables openocc_index map_expansion yaml_config scenario)
if [[ ! -f "$build/build.ninja" ]]; then
  cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ \
    -DOCCLOOP_SANITIZE_CORE=ON -DOCCLOOP_BUILD_BENCH=OFF
fi
for t in "${targets[@]}"; do cmake --build "$build" -j "$(nproc)" --target "fuzz_$t"; done
for t in "${targets[@]}"; do
  "$root/fuzz/run_fuzzer.sh" "$build/fuzz/fuzz_$t" "$t" "$seconds" "$build/fuzz/work"
done
