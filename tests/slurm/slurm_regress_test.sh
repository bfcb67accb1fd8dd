#!/usr/bin/env bash
# The Slurm scripts on a real (one-node) Slurm: starts the local cluster (scripts/slurm/
# local-cluster.sh), submits a four-scenario suite in two shards with scripts/slurm/submit.sh,
# waits for the merge, checks that the merged summary equals a local `occloop regress --jobs 2` run
# (and the case lines, timing and folder fields excluded), and stops every daemon it started.
# Exit 77 (skipped) when Slurm is not installed or does not start, unless CI=true (then it fails).
#   tests/slurm/slurm_regress_test.sh BUILD/bin/occloop
set -euo pipefail
occloop="$(realpath "$1")"
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
source "$root/scripts/env.sh"
skip() {
  if [[ "${CI:-}" == "true" ]]; then echo "FAIL (CI=true): $*" >&2; exit 1; fi
  echo "SKIP: $*"; exit 77
}
for tool in slurmctld slurmd munged sbatch; do command -v "$tool" > /dev/null || skip "$tool is not installed (slurm-wlm, munge)"; done
[[ "$(id -u)" == 0 ]] || skip "the local cluster needs root (slurmd)"
tmp="$(mktemp -d)"
trap '"$root/scripts/slurm/local-cluster.sh" stop "$tmp/cluster" || true; rm -rf "$tmp"' EXIT
mkdir -p "$tmp/cluster" "$tmp/suite"
"$root/scripts/slurm/local-cluster.sh" start "$tmp/cluster" > "$tmp/cluster.env" || skip "the local Slurm cluster did not start"
source "$tmp/cluster.env"

world='world: {construction_zones_per_km: 0, walkers_per_km: 0, parking_lot_probability: 0, building_probability: 0, tree_probability: 0}'
net='net: {generate: {kind: grid, grid_number: 2, grid_length: 200, lanes: 1, sidewalks: false, crossings: false}}'
for i in 1 2 3 4; do
  actors=""
  ((i % 2)) && actors="actors: [{id: wall, type: truck, edge: A0B0, position: $((35 + 5 * i)), speed: 0, stop_at: 0}]"
  printf 'name: s%d\nseed: %d\nduration: 4\ntags: [slurm]\n%s\n%s\n%s\nego: {route: [A0B0], position: 20, speed: %d}\n' \
    "$i" "$i" "$net" "$world" "$actors" "$((4 + i))" > "$tmp/suite/s$i.yaml"
done
cat > "$tmp/rows.yaml" <<ROWS
rows:
  - {name: "Constant velocity", source: gt_boxes, rasterizer: boxes, planner: $root/configs/planners/constant_velocity.yaml}
  - {name: Stop, source: gt_boxes, rasterizer: boxes, planner: $root/configs/planners/stop.yaml}
params: {replan_rate_hz: 2}
scoring: $root/configs/scoring/nuplan_closedloop.yaml
ROWS

OCCLOOP_BIN="$occloop" "$root/scripts/slurm/submit.sh" --shards 2 --cpus 1 --out "$tmp/slurm" --config "$tmp/rows.yaml" \
  --wait "$tmp/suite"
"$occloop" regress "$tmp/suite" --config "$tmp/rows.yaml" --jobs 2 --out "$tmp/local" > "$tmp/local.log" 2>&1 || [[ $? == 2 ]]
[[ -f "$tmp/slurm/merged/summary.json" ]] || { echo "FAIL: no merged summary" >&2; cat "$tmp/slurm/slurm-logs/"* >&2; exit 1; }
cmp "$tmp/slurm/merged/summary.json" "$tmp/local/summary.json" || { echo "FAIL: merged summary differs from the local run" >&2; exit 1; }
cmp "$tmp/slurm/merged/summary.md" "$tmp/local/summary.md" || { echo "FAIL: merged summary.md differs" >&2; exit 1; }
strip='import json,sys
rows=[json.loads(l) for l in open(sys.argv[1])]
for r in rows:
    for k in ("wall_s","dir","log","fp"): r.pop(k, None)
print("\n".join(sorted(json.dumps(r, sort_keys=True) for r in rows)))'
diff <(python3 -c "$strip" "$tmp/slurm/merged/results.jsonl") <(python3 -c "$strip" "$tmp/local/results.jsonl") \
  || { echo "FAIL: merged case lines differ from the local run" >&2; exit 1; }
cases="$(wc -l < "$tmp/local/results.jsonl")"
[[ "$cases" == 8 ]] || { echo "FAIL: $cases cases, expected 8" >&2; exit 1; }
echo "PASS: 2 shards on Slurm merged equal the local run (8 cases)"
