#!/usr/bin/env bash
# The Slurm scripts (benchmarks/slurm) on a real cluster: a one-node Slurm
# on loopback is brought up, the smoke suite runs as a 4-task array through
# submit.sh, and then the merged results must hold every case of the suite
# exactly once, under the 4 shards' machine records, with the report built.
#
#   smoke_array.sh STEPBENCH SOURCE_DIR
set -euo pipefail
stepbench=$1
slurm=$2/benchmarks/slurm
fail() { echo "smoke_array.sh: $*" >&2; exit 1; }

work=$(mktemp -d /tmp/stepbench_slurm.XXXXXX)
chmod 755 "$work"  # munged checks every directory above its socket
trap '"$slurm/local_cluster.sh" stop "$work/cluster"; rm -rf "$work"' EXIT
"$slurm/local_cluster.sh" start "$work/cluster"
export SLURM_CONF=$work/cluster/slurm.conf

timeout 400 "$slurm/submit.sh" --tasks 4 --wait --stepbench "$stepbench" smoke "$work/results" ||
  { tail -n 20 "$work"/results/logs/*.log >&2 || true; fail "submit.sh --wait failed"; }

results=$work/results/results.jsonl
expected=$("$stepbench" run smoke --list | sort)
recorded=$(sed -n 's/^{"case":"\([^"]*\)".*/\1/p' "$results" | sort)
[ -n "$expected" ] || fail "the smoke suite lists no case"
if [ "$expected" != "$recorded" ]; then
  diff <(echo "$expected") <(echo "$recorded") >&2 || true
  fail "merged results differ from the suite's cases (< only in the suite, > missing from it or twice)"
fi
machines=$(grep -c '^{"record":"machine"' "$results")
[ "$machines" -eq 4 ] || fail "expected 4 machine records (one per shard), found $machines"
for i in 1 2 3 4; do
  [ "$(cat "$work/results/logs/shard-$i-of-4.status")" = 0 ] || fail "shard $i did not finish with status 0"
done
count=$(echo "$expected" | wc -l)
grep -q "stepbench report: $count cases" "$work/results/logs/merge.log" || fail "the report was not made of $count cases"
[ -s "$work/results/report/index.html" ] || fail "no index.html in the report"
echo "smoke_array.sh: $count cases in 4 shards on Slurm, each once; report built"
