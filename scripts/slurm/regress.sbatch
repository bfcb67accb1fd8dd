#!/usr/bin/env bash
#SBATCH --job-name=occloop-regress
#SBATCH --cpus-per-task=2
# One shard of `occloop regress` as a Slurm array task: shard SLURM_ARRAY_TASK_ID + 1 of
# SLURM_ARRAY_TASK_COUNT into $OCCLOOP_REGRESS_OUT/shard-<i>. scripts/slurm/submit.sh submits the
# array and the merge job after it; the variables come from there.
set -euo pipefail
: "${OCCLOOP_ROOT:?}" "${OCCLOOP_BIN:?}" "${OCCLOOP_REGRESS_OUT:?}" "${OCCLOOP_REGRESS_CONFIG:?}"
source "$OCCLOOP_ROOT/scripts/env.sh"
i=$((SLURM_ARRAY_TASK_ID + 1))
n="$SLURM_ARRAY_TASK_COUNT"
mapfile -t scenarios < "$OCCLOOP_REGRESS_OUT/scenarios.list"
filter=()
[[ -z "${OCCLOOP_REGRESS_FILTER:-}" ]] || filter=(--filter "$OCCLOOP_REGRESS_FILTER")
rc=0
"$OCCLOOP_BIN" regress "${scenarios[@]}" --config "$OCCLOOP_REGRESS_CONFIG" "${filter[@]}" \
  --jobs "${SLURM_CPUS_PER_TASK:-1}" --shard "$i/$n" --out "$OCCLOOP_REGRESS_OUT/shard-$i" || rc=$?
# Exit code 2 means cases failed or erred: a result for the merge to report, not a failed task.
[[ $rc == 0 || $rc == 2 ]] || exit "$rc"
