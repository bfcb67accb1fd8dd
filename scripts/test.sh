#!/usr/bin/env bash
# The test command of README.md: installs what is missing, builds, runs every test with ctest, then
# the sanitizer tree's (scripts/sanitize.sh).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
source "$root/scripts/env.sh"
"$root/scripts/install-deps.sh"
start=$(date +%s)
"$root/scripts/build.sh"
echo "build: $(( $(date +%s) - start )) s"
(cd "${BUILD_DIR:-$root/build}" && ctest --output-on-failure -j "$(nproc)" --timeout 600)
# The core library's tests again under AddressSanitizer + UndefinedBehaviorSanitizer (clang), and
# each fuzz target for a few seconds.
start=$(date +%s)
"$root/scripts/sanitize.sh"
echo "sanitizer tree: $(( $(date +%s) - start )) s"
