#!/usr/bin/env bash
# One array task: shard i of n of a suite (submit.sh submits it).
#SBATCH --job-name=stepbench-shard
#SBATCH --requeue
#
# Task i of an array of n runs `stepbench run SUITE --shard i/n` into its
# own results file, shard-i-of-n.jsonl. Always with --resume: a task that
# is requeued (preempted, node failure) runs only what its file lacks,
# under the machine record it started with. Its exit status goes to
# logs/shard-i-of-n.status for the merge job. Environment (from submit.sh):
# STEPBENCH, SUITE, RESULTS_DIR, and STEPBENCH_RUN_ARGS (more run options).
set -euo pipefail
: "${STEPBENCH:?}" "${SUITE:?}" "${RESULTS_DIR:?}" "${SLURM_ARRAY_TASK_ID:?not an array task}"
# 1-based whatever the array's first index
i=$((SLURM_ARRAY_TASK_ID - SLURM_ARRAY_TASK_MIN + 1))
n=$SLURM_ARRAY_TASK_COUNT
status=0
# shellcheck disable=SC2086  # STEPBENCH_RUN_ARGS is a list of words
"$STEPBENCH" run "$SUITE" --shard "$i/$n" --resume --out "$RESULTS_DIR/shard-$i-of-$n.jsonl" \
  --references "$RESULTS_DIR/references" ${STEPBENCH_RUN_ARGS:-} || status=$?
echo "$status" >"$RESULTS_DIR/logs/shard-$i-of-$n.status"
exit "$status"
