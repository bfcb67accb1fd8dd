#!/usr/bin/env bash
# The main job of README.md: installs what is missing, builds, generates (or reuses) the embedded
# default synthetic set, trains the GRU refiner on its training split (results/train_gru), and shows
# it: the open-loop comparison table of box, occupancy and segmentation inputs with its report
# (results/main/compare/{summary.md, report/}), the normalization ablation
# (results/main/ablation_normalization), the closed-loop comparison in SUMO (results/main/closedloop),
# nuPlan's non-reactive closed loop and NAVSIM's PDMS on the validation logs (results/main/closedloop_logs,
# results/main/pdms_logs), the results browser over them (results/main/site/index.html), `occloop info`, a render of its first key frame (LiDAR
# BEV), the exact occupancy of that frame and one plan on it. Output goes to results/main/.
#   scripts/main.sh                  the embedded default (configs/synth/default.yaml)
#   scripts/main.sh DATAROOT [VER]   a nuScenes-layout dataroot of your own instead
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
source "$root/scripts/env.sh"
"$root/scripts/install-deps.sh"
"$root/scripts/build.sh"
occloop="${BUILD_DIR:-$root/build}/bin/occloop"
out="$root/results/main"
mkdir -p "$out"
cd "$root"
if [[ $# -ge 1 ]]; then
  dataroot="$1"
  version="${2:-v1.0-mini}"
else
  # Generates (or reuses) the default set in the cache, keyed by its resolved config, and runs the
  # open-loop comparison of box, occupancy and segmentation inputs.
  export OCCLOOP_CACHE="${OCCLOOP_CACHE:-$root/.cache}"
  # The GRU row of the comparison uses the refiner trained here (results/train_gru/gru.pt).
  "$occloop" train-gru --out "$root/results/train_gru" | tee "$out/train_gru.log"
  "$occloop" compare --out "$out/compare" | tee "$out/compare.log"
  "$occloop" sweep --config configs/experiments/ablation_normalization.yaml --out "$out/ablation_normalization" \
    | tee "$out/ablation_normalization.log"
  # The closed loop: the same planner on boxes, occupancy and segmentation driving through SUMO
  # traffic that reacts to it, the PDM-Closed-like anchor and a constant-speed baseline, with the
  # open-loop comparison's rows ranked against the closed loop's (results/main/closedloop/).
  "$occloop" closedloop --config configs/experiments/closedloop_default.yaml --out "$out/closedloop" \
    --open-loop-summary "$out/compare/summary.json" | tee "$out/closedloop.log"
  dataroot="$(sed -n 's/^default set \(.*\): .* key frames.*/\1/p' "$out/compare.log")"
  version="v1.0-synth"
  # nuPlan's non-reactive closed loop on the same validation scenes' logs (the ego at its
  # simulated pose, the agents replayed from the log), ranked against the open loop on those scenes
  # (results/main/closedloop_logs/).
  "$occloop" closedloop --config configs/experiments/closedloop_logs.yaml --dataroot "$dataroot" \
    --out "$out/closedloop_logs" --open-loop-summary "$out/compare/summary.json" | tee "$out/closedloop_logs.log"
  # NAVSIM's PDM score on the same logs (one plan per key frame, tracked 3 s), ranked the same way
  # (results/main/pdms_logs/): open loop, PDMS and closed loop on one set of scenes.
  "$occloop" closedloop --config configs/experiments/pdms_logs.yaml --dataroot "$dataroot" \
    --out "$out/pdms_logs" --open-loop-summary "$out/compare/summary.json" \
    --rank-against "$out/closedloop_logs/summary.json" | tee "$out/pdms_logs.log"
  # The results browser over all of it: open results/main/site/index.html in a browser.
  "$occloop" report "$out/compare" "$out/ablation_normalization" "$out/closedloop" "$out/closedloop_logs" \
    "$out/pdms_logs" --title "OccLoop main job" --out "$out/site"
fi
"$occloop" info "$dataroot" --version "$version"
"$occloop" render "$dataroot" --version "$version" --out "$out"
if [[ -f "$dataroot/occupancy/openocc_v1/occ_gt_train.json" ]]; then
  "$occloop" render-occ "$dataroot/occupancy/openocc_v1/occ_gt_train.json" --out "$out/occupancy_bev.png"
fi
"$occloop" plan-viz --dataroot "$dataroot" --version "$version" --out "$out/plan.png"
echo "pictures and tables in $out"
