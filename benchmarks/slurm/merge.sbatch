#!/usr/bin/env bash
# After the array: its shards merged into one results file and one report.
#SBATCH --job-name=stepbench-merge
#
# Runs once every task of the array has ended (submit.sh makes it depend
# on the array with afterany, so a failed task still gets its report).
# RESULTS_DIR/results.jsonl holds every shard in order, each under its own
# machine record (the report names the machines and flags comparisons
# across them); RESULTS_DIR/report is its report. A shard whose task did
# not finish with status 0 (logs/shard-i-of-n.status) is named and fails
# the job, after the report of what there is.
set -euo pipefail
: "${STEPBENCH:?}" "${RESULTS_DIR:?}" "${TASKS:?}"
shards=()
failed=0
for ((i = 1; i <= TASKS; ++i)); do
  f="$RESULTS_DIR/shard-$i-of-$TASKS.jsonl"
  status=$(cat "$RESULTS_DIR/logs/shard-$i-of-$TASKS.status" 2>/dev/null || echo "none: the task did not finish")
  [ "$status" = 0 ] || { echo "merge: shard $i of $TASKS: exit status $status (logs/shard-$i.log)" >&2; failed=1; }
  if [ -s "$f" ]; then shards+=("$f"); fi
done
((${#shards[@]})) || { echo "merge: no shard wrote results in $RESULTS_DIR" >&2; exit 1; }
cat "${shards[@]}" >"$RESULTS_DIR/results.jsonl.partial"
mv "$RESULTS_DIR/results.jsonl.partial" "$RESULTS_DIR/results.jsonl"
"$STEPBENCH" report "$RESULTS_DIR/results.jsonl" --out "$RESULTS_DIR/report"
exit "$failed"
