#!/usr/bin/env bash
# Submits a scenario regression to Slurm: an array of N shards (scripts/slurm/regress.sbatch,
# each `occloop regress --shard i/N`), then the merge (scripts/slurm/merge.sbatch) chained with
# --dependency=afterok. Results: OUT/shard-<i>/, OUT/merged/, Slurm's logs in OUT/slurm-logs/.
#   scripts/slurm/submit.sh --shards N --out OUT [--config FILE] [--filter TAG] [--cpus C]
#                           [--partition P] [--wait] [SCENARIOS...]
# --wait blocks until the merge has finished (and fails when it failed).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
shards=""; out=""; config="$root/configs/experiments/regress_default.yaml"; filter=""; cpus=2; partition=""; wait=0
scenarios=()
while (($#)); do
  case "$1" in
    --shards) shards="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --config) config="$2"; shift 2 ;;
    --filter) filter="$2"; shift 2 ;;
    --cpus) cpus="$2"; shift 2 ;;
    --partition) partition="$2"; shift 2 ;;
    --wait) wait=1; shift ;;
    -h|--help) sed -n '2,8p' "$0"; exit 0 ;;
    *) scenarios+=("$1"); shift ;;
  esac
done
[[ "$shards" =~ ^[1-9][0-9]*$ ]] || { echo "submit.sh: --shards N (a positive number) is required" >&2; exit 64; }
[[ -n "$out" ]] || { echo "submit.sh: --out DIR is required" >&2; exit 64; }
((${#scenarios[@]})) || scenarios=("$root/scenarios")
# Paths as the user gave them, relative to where submit.sh runs; the jobs run in the project root.
out="$(realpath -m "$out")"
config="$(realpath -m "$config")"
mkdir -p "$out/slurm-logs"
# The scenario paths one per line (paths with spaces survive), read by regress.sbatch.
printf '%s\n' "${scenarios[@]}" | while IFS= read -r p; do realpath -m "$p"; done > "$out/scenarios.list"
rm -rf "$out"/shard-* "$out/merged"  # a resubmission into OUT starts clean (the merge takes every shard-*)
common=(--parsable --chdir="$root" --output="$out/slurm-logs/%x-%A_%a.out")
[[ -z "$partition" ]] || common+=(--partition="$partition")
export OCCLOOP_ROOT="$root" OCCLOOP_BIN="${OCCLOOP_BIN:-$root/build/bin/occloop}" OCCLOOP_REGRESS_OUT="$out" \
  OCCLOOP_REGRESS_CONFIG="$config" OCCLOOP_REGRESS_FILTER="$filter" OCCLOOP_REGRESS_SHARDS="$shards"
array="$(sbatch "${common[@]}" --array=0-$((shards - 1)) --cpus-per-task="$cpus" "$root/scripts/slurm/regress.sbatch")"
# A failed shard cancels the merge (it can never run) instead of leaving it pending.
merge_args=("${common[@]}" --dependency=afterok:"$array" --kill-on-invalid-dep=yes)
((wait)) && merge_args+=(--wait)
echo "submit.sh: array job $array ($shards shards) -> $out/shard-<i>/"
merge="$(sbatch "${merge_args[@]}" "$root/scripts/slurm/merge.sbatch")"
echo "submit.sh: merge job $merge (after the array) -> $out/merged/"
