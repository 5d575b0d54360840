#!/usr/bin/env bash
# Runs a suite on a Slurm cluster: an array of shards, then a dependent job
# that merges them into one results file and report.
#
#   submit.sh [options] SUITE RESULTS_DIR
#     --tasks N          array tasks, one shard each (default 8)
#     --stepbench PATH   the command the tasks run (default: the one beside
#                        this script's build, else `stepbench` on the PATH)
#     --shared           let tasks share a node (default --exclusive: a timing
#                        measured with a neighbour on the cores is not one)
#     --wait             wait for the merge job; exit non-zero if a task or it failed
#     --run-args "..."   more options of `stepbench run` (e.g. "--engines core,ode")
#     -- ARGS...         more options of sbatch for both jobs (partition, account, time)
#
# RESULTS_DIR must be on a file system every node sees. Prints the two job ids.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
usage() { sed -n '5,16p' "$0" >&2; exit 2; }

tasks=8 stepbench="" exclusive=--exclusive wait=0 run_args="" sbatch_args=()
while (($#)); do
  case "$1" in
    --tasks) [[ ${2:-} =~ ^[1-9][0-9]*$ ]] || { echo "submit.sh: --tasks needs a number >= 1, got \"${2:-}\"" >&2; exit 2; }
             tasks=$2; shift 2 ;;
    --stepbench) stepbench=${2:?--stepbench needs a path}; shift 2 ;;
    --shared) exclusive=""; shift ;;
    --wait) wait=1; shift ;;
    --run-args) run_args=${2-}; shift 2 ;;
    --) shift; sbatch_args=("$@"); break ;;
    -h|--help) usage ;;
    -*) echo "submit.sh: unknown option $1" >&2; usage ;;
    *) break ;;
  esac
done
(($# == 2)) || usage
suite=$1 results=$2

if [ -z "$stepbench" ]; then
  for candidate in "$here/../../build/bin/stepbench" "$(command -v stepbench || true)"; do
    [ -n "$candidate" ] && [ -x "$candidate" ] && { stepbench=$candidate; break; }
  done
fi
[ -x "$stepbench" ] || { echo "submit.sh: no stepbench command (give --stepbench PATH)" >&2; exit 1; }
stepbench=$(cd "$(dirname "$stepbench")" && pwd)/$(basename "$stepbench")
case "$suite" in */*|*.json) suite=$(cd "$(dirname "$suite")" && pwd)/$(basename "$suite") ;; esac
# The suite must load here before anything is queued: its errors belong on this terminal.
"$stepbench" run "$suite" --list $run_args >/dev/null
mkdir -p "$results/logs"
results=$(cd "$results" && pwd)

export STEPBENCH=$stepbench SUITE=$suite RESULTS_DIR=$results TASKS=$tasks STEPBENCH_RUN_ARGS=$run_args
array=$(sbatch --parsable --export=ALL --array="1-$tasks" $exclusive --output="$results/logs/shard-%a.log" \
        "${sbatch_args[@]}" "$here/shard.sbatch")
array=${array%%;*}
merge_args=(--parsable --export=ALL --dependency="afterany:$array" --kill-on-invalid-dep=yes
            --output="$results/logs/merge.log" "${sbatch_args[@]}")
if ((wait)); then
  echo "submit.sh: array job $array ($tasks tasks), merge job after it; waiting" >&2
  # The merge job's exit code: non-zero when it or a task failed (it checks them).
  status=0
  sbatch --wait "${merge_args[@]}" "$here/merge.sbatch" >/dev/null || status=$?
  echo "submit.sh: merge job ended with status $status; results in $results/results.jsonl," \
       "report in $results/report, logs in $results/logs" >&2
  exit "$status"
fi
merge=$(sbatch "${merge_args[@]}" "$here/merge.sbatch")
echo "$array $merge"
