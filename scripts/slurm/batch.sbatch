#!/usr/bin/env bash
# Slurm job array running one shard of a fivebar-plan batch per array task (README "Beyond one
# machine"). Any contiguous --array range works; the shard is the task's rank in it.
#   PROBLEMS=problems.yaml OUT=/shared/out sbatch --array=1-16 scripts/slurm/batch.sbatch
#   ... then: bash scripts/slurm/merge.sh /shared/out
# Optional: FIVEBAR_PLAN (binary, default fivebar-plan on PATH), BATCH_ARGS (e.g. "--simulate
# --trials 100"). --resume makes a requeued or restarted task skip what it already finished.
#SBATCH --job-name=fivebar-batch
#SBATCH --cpus-per-task=1
#SBATCH --output=fivebar-batch-%A_%a.out
set -euo pipefail
: "${PROBLEMS:?set PROBLEMS to the problem file}" "${OUT:?set OUT to the output directory}"
: "${SLURM_ARRAY_TASK_ID:?run this script as a Slurm job array (sbatch --array=...)}"
bin=${FIVEBAR_PLAN:-fivebar-plan}
min=${SLURM_ARRAY_TASK_MIN:-1}
k=$((SLURM_ARRAY_TASK_ID - min + 1))
n=${SLURM_ARRAY_TASK_COUNT:?}
# Exit 1 means "some problems failed" (listed in the summary), not a failed task.
set +e
# shellcheck disable=SC2086
"$bin" --batch "$PROBLEMS" --out-dir "$OUT" --shard "$k/$n" --jobs "${SLURM_CPUS_PER_TASK:-1}" --resume ${BATCH_ARGS:-}
code=$?
set -e
[ "$code" = 0 ] || [ "$code" = 1 ] || exit "$code"
