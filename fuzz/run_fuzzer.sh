#!/usr/bin/env bash
# run_fuzzer.sh FUZZER NAME SECONDS WORK: replays fuzz/regressions/NAME/* (each must pass), then
# fuzzes for SECONDS from the seeds (generated here, plus the shared fixtures' files where they
# are) into WORK/corpus/NAME. A crash is written to WORK/artifacts/NAME/ and fails the run: copy it
# to fuzz/regressions/NAME/ once fixed.
set -euo pipefail
fuzzer="$1" name="$2" seconds="$3" work="$4"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(dirname "$here")"
fixtures="$root/../shared/fixtures"
corpus="$work/corpus/$name" seeds="$work/seeds/$name" artifacts="$work/artifacts/$name"
mkdir -p "$corpus" "$seeds" "$artifacts"
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:allocator_may_return_null=0}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"

# Seeds: small valid inputs made here, and the fixtures' real files.
python3 "$here/make_seeds.py" "$name" "$seeds"
case "$name" in
  nuscenes_tables) [ -d "$fixtures" ] && cp "$fixtures"/nuscenes-1frame/v1.0-mini/*.json "$seeds"/ 2>/dev/null || true ;;
  npy) [ -d "$fixtures" ] && find "$fixtures/occ3d-1frame" -name '*.npz' -exec cp {} "$seeds"/ \; || true ;;
  yaml_config) cp "$root"/configs/synth/*.yaml "$root"/scenarios/*.yaml "$seeds"/ ;;
  scenario) cp "$root"/scenarios/*.yaml "$seeds"/ ;;
esac

shopt -s nullglob
regressions=("$here/regressions/$name"/*)
if [ "${#regressions[@]}" -gt 0 ]; then
  echo "fuzz $name: replaying ${#regressions[@]} regression inputs"
  "$fuzzer" "${regressions[@]}" > "$work/$name.regressions.log" 2>&1 || { cat "$work/$name.regressions.log"; exit 1; }
fi
echo "fuzz $name: $seconds s from $(ls "$seeds" | wc -l) seeds"
status=0
"$fuzzer" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=65536 -print_final_stats=1 \
  -artifact_prefix="$artifacts/" "$corpus" "$seeds" > "$work/$name.log" 2>&1 || status=$?
# The last coverage line (executions, edges covered, features, corpus), then the end of the log
# (a crash's report, or the final statistics).
grep -E '^#[0-9]+[[:space:]]+(DONE|pulse|NEW|REDUCE)' "$work/$name.log" | tail -n 1 || true
tail -n 25 "$work/$name.log"
exit "$status"
