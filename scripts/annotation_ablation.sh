#!/usr/bin/env bash
# The annotation pipeline's ablation (configs/annotation/ablation/): each variant's labels for a
# split of a synthetic set, scored against the set's exact occupancy by eval-occ, in one table.
#   scripts/annotation_ablation.sh DATAROOT OUT [SPLIT]   (SPLIT default synth_val)
# Each variant's folder resumes; the table is OUT/ablation.md.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
source "$root/scripts/env.sh"
dataroot="$1" out="$2" split="${3:-synth_val}"
occloop="${OCCLOOP_BIN:-$root/build/bin/occloop}"
gt="$dataroot/occupancy/openocc_v1/occ_gt_${split#synth_}.json"
[[ -f "$gt" ]] || { echo "no exact occupancy index $gt" >&2; exit 2; }
variants=(full keyframe_only keyframes_accumulated no_split no_object_accumulation no_label_propagation no_hole_filling)
for v in "${variants[@]}"; do
  echo "== $v"
  "$occloop" annotate-occ "$dataroot" --split "$split" --config "$root/configs/annotation/ablation/$v.yaml" --out "$out/$v"
  "$occloop" eval-occ --gt "$gt" --pred "$out/$v/openocc_v1/occ_gt_$split.json" --out "$out/$v/eval" > /dev/null
done
python3 - "$out" "${variants[@]}" <<'PY'
import json, sys
out, variants = sys.argv[1], sys.argv[2:]
rows = ["| variant | IoU_geo (camera mask) | mIoU (camera mask) | foreground mIoU | IoU_geo (all voxels) | mIoU (all voxels) | relative density (all voxels) | flow EPE (m/s) |",
        "|---|---|---|---|---|---|---|---|"]
for v in variants:
    j = json.load(open(f"{out}/{v}/eval/occupancy_metrics.json"))
    m, a = j["camera_mask"], j["all_voxels"]
    epe = j.get("flow_epe", {}).get("mean_m_per_s", float("nan"))
    rows.append(f"| {v} | {m['iou_geo']:.2f} | {m['miou']:.2f} | {m['foreground_miou']:.2f} | {a['iou_geo']:.2f} | {a['miou']:.2f} | {a['relative_density']:.3f} | {epe:.3f} |")
open(f"{out}/ablation.md", "w").write("\n".join(rows) + "\n")
print("\n".join(rows))
PY
