#!/usr/bin/env bash
# The sanitizer and fuzzing tree: configures (once) and builds build-sanitize/ with clang
# (OCCLOOP_SANITIZE_CORE: the core library, its unit tests under AddressSanitizer +
# UndefinedBehaviorSanitizer, the libFuzzer targets of fuzz/), then runs its ctest (each fuzz
# target for OCCLOOP_FUZZ_SECONDS, 5 by default). SANITIZE_BUILD_DIR changes the folder.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${SANITIZE_BUILD_DIR:-$root/build-sanitize}"
if [[ ! -f "$build/build.ninja" ]]; then
  # -O1 and line tables: what ASan's reports need (file:line stacks), about a third less compile time
  # than RelWithDebInfo's -O2 -g.
  cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -gline-tables-only -DNDEBUG" \
    -DOCCLOOP_SANITIZE_CORE=ON -DOCCLOOP_BUILD_BENCH=OFF -DOCCLOOP_FUZZ_SECONDS="${OCCLOOP_FUZZ_SECONDS:-5}"
fi
cmake --build "$build" -j "$(nproc)"
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:allocator_may_return_null=0:strict_string_checks=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
export LSAN_OPTIONS="${LSAN_OPTIONS:-suppressions=$root/scripts/lsan-suppressions.txt}"
cd "$build"
ctest --output-on-failure -j "$(nproc)" --timeout 600
