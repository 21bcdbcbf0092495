#!/usr/bin/env bash
# The ctest labelled slurm: the tiny plan through a real single-node Slurm (tools/slurm-local.sh) against
# the same plan swept locally. The success and failure tables, the field figures and every episode
# record (less its timings) must be the same bytes; only measured times and the run directory's path
# differ, as between any two runs. Exit 77 (skipped) where the daemons cannot start.
# Usage: slurm_sweep_test.sh TUDP_BENCH PLAN SLURM_LOCAL_SH
set -euo pipefail
bin=$1 plan=$2 slurm_local=$3
work=$PWD/slurm_test
rm -rf "$work" && mkdir -p "$work"
export TUDP_SLURM_PORT=${TUDP_SLURM_PORT:-6937}
rc=0
bash "$slurm_local" start --dir "$work/daemons" >"$work/start.txt" 2>&1 || rc=$?
if [ $rc -eq 77 ]; then
  echo "skipped: $(cat "$work/start.txt")"
  exit 77
fi
[ $rc -eq 0 ] || { cat "$work/start.txt"; exit 1; }
trap 'bash "$slurm_local" stop --dir "$work/daemons" >/dev/null' EXIT
export SLURM_CONF=$work/daemons/slurm.conf

"$bin" sweep "$plan" --out "$work/local" --quiet >"$work/local.txt" 2>&1
"$bin" sweep "$plan" --out "$work/cluster" --emit-slurm --slurm-gpus 0 >/dev/null
! grep -q gres "$work/cluster/slurm/train.sbatch"
start=$(date +%s)
bash "$work/cluster/slurm/submit.sh" >"$work/submit.txt"
for _ in $(seq 1 600); do
  [ -z "$(squeue -h 2>/dev/null)" ] && break
  sleep 1
done
[ -z "$(squeue -h)" ] || { echo "the jobs did not finish in 10 min"; squeue; exit 1; }
echo "the Slurm run took $(($(date +%s) - start)) s: $(wc -l <"$work/submit.txt") stages, $(ls "$work/cluster/slurm/logs" | wc -l) tasks"
test -s "$work/cluster/report/index.html" || { echo "no report; the logs:"; tail -n 5 "$work"/cluster/slurm/logs/*.log; exit 1; }

# the files that hold measured times (or the run directory's path) differ between any two runs
excluded=(-x run.json -x summary.json -x index.html -x report.md -x training.md -x ablations.csv
  -x 'iterations_time_*' -x iterations_multi.md -x iterations_single.md)
diff -rqs "${excluded[@]}" "$work/local/report" "$work/cluster/report" >"$work/diff.txt" || true
if grep -v 'are identical$' "$work/diff.txt"; then
  echo "the Slurm run's report differs from the local sweep's"
  exit 1
fi
same=$(grep -c 'are identical$' "$work/diff.txt")
test "$same" -gt 0
records() {
  cat "$1"/eval/*/episodes.jsonl | python3 -c '
import json, sys
for line in sys.stdin:
    r = json.loads(line)
    for k in [k for k in r if k.endswith("_ms") or k.endswith("_s")]:
        del r[k]
    print(json.dumps(r, sort_keys=True))' | sort
}
records "$work/local" >"$work/local.records"
records "$work/cluster" >"$work/cluster.records"
cmp "$work/local.records" "$work/cluster.records"
test "$(wc -l <"$work/local.records")" -gt 0
echo "$(wc -l <"$work/local.records") records (less their timings) and $same report files (the success and failure tables, the field figures) are the same bytes"
