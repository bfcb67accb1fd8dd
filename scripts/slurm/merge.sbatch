#!/usr/bin/env bash
#SBATCH --job-name=occloop-regress-merge
#SBATCH --cpus-per-task=1
# Merges the shards of a regression array (scripts/slurm/regress.sbatch) into
# $OCCLOOP_REGRESS_OUT/merged: one summary.md / summary.json / junit.xml, as the unsharded run's.
set -euo pipefail
: "${OCCLOOP_ROOT:?}" "${OCCLOOP_BIN:?}" "${OCCLOOP_REGRESS_OUT:?}" "${OCCLOOP_REGRESS_SHARDS:?}"
source "$OCCLOOP_ROOT/scripts/env.sh"
shards=()
for ((i = 1; i <= OCCLOOP_REGRESS_SHARDS; ++i)); do shards+=("$OCCLOOP_REGRESS_OUT/shard-$i"); done
rc=0
"$OCCLOOP_BIN" merge "${shards[@]}" --out "$OCCLOOP_REGRESS_OUT/merged" || rc=$?
[[ $rc == 0 || $rc == 2 ]] || exit "$rc"
echo "merged: $OCCLOOP_REGRESS_OUT/merged/summary.md"
