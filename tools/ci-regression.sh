#!/usr/bin/env bash
# What a lab's CI runs after each merge: the quick preset (or a plan) into a fresh run directory, its
# report compared with the committed one (tudp-bench compare: exit code 3 on a regression beyond the
# margin), the report kept in a history directory as <UTC date and time>_<commit>, and the dashboard
# redrawn over the committed report and every kept one, in that order (tudp-bench dashboard).
#
#   tools/ci-regression.sh [--preset quick | --plan FILE | --run DIR] [--base results/quick]
#                          [--history ci-history] [--dashboard DIR] [--bin build/tudp-bench]
#
# --run DIR takes an existing run (a sweep's or `run`'s output with its report) instead of running
# one. The dashboard goes to HISTORY/dashboard unless --dashboard says otherwise; publish that folder.
# Exit code: compare's (0 no regression, 3 a regression, 1 bad input).
set -euo pipefail

root=$(cd "$(dirname "$0")/.." && pwd)
preset=quick plan="" run="" base="$root/results/quick" history=ci-history dashboard="" bin="$root/build/tudp-bench"
while [ $# -gt 0 ]; do
  case "$1" in
    --preset) preset=$2; shift 2 ;;
    --plan) plan=$2; shift 2 ;;
    --run) run=$2; shift 2 ;;
    --base) base=$2; shift 2 ;;
    --history) history=$2; shift 2 ;;
    --dashboard) dashboard=$2; shift 2 ;;
    --bin) bin=$2; shift 2 ;;
    -h|--help) sed -n '2,12p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "ci-regression.sh: unknown argument '$1' (see --help)" >&2; exit 1 ;;
  esac
done
dashboard=${dashboard:-$history/dashboard}
[ -x "$bin" ] || { echo "ci-regression.sh: no tudp-bench binary at '$bin' (build first, or pass --bin)" >&2; exit 1; }
[ -e "$base" ] || { echo "ci-regression.sh: no committed base '$base' to compare with (--base)" >&2; exit 1; }

if [ -z "$run" ]; then
  run=$(mktemp -d "${TMPDIR:-/tmp}/tudp-ci-XXXXXX")/run
  if [ -n "$plan" ]; then
    "$bin" sweep "$plan" --out "$run"
  else
    "$bin" run --preset "$preset" --out "$run"
  fi
fi
[ -f "$run/report/summary.json" ] || { echo "ci-regression.sh: '$run' has no report (report/summary.json)" >&2; exit 1; }

commit=$(git -C "$root" rev-parse --short HEAD 2>/dev/null || echo unknown)
name="$(date -u +%Y-%m-%dT%H%M%S)_$commit"
mkdir -p "$history"
while [ -e "$history/$name" ]; do name="${name}_"; done
cp -r "$run/report" "$history/$name"

points=("$base")
names="committed"
for d in $(ls -d "$history"/*/ | sort); do
  d=${d%/}
  [ "$(basename "$d")" = "$(basename "$dashboard")" ] && continue
  [ -f "$d/summary.json" ] || continue
  points+=("$d")
  names="$names,$(basename "$d")"
done
"$bin" dashboard "${points[@]}" --names "$names" --out "$dashboard" --title "tudp-bench CI: $(basename "$base") and each run since"

rc=0
"$bin" compare "$base" "$run/report" || rc=$?
exit $rc
