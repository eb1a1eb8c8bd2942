#!/usr/bin/env bash
# `ragmop study` contract (interfaces.md): runs the shipped demo grid and writes
# DIR/study.csv, DIR/study.json, one folder per case and the payoff plots; an invalid
# study exits 2 with one `JSON-POINTER: message` line per problem and runs nothing.
# Usage: bash study.sh PATH_TO_ragmop SOURCE_DIR
set -u

ragmop=${1:?usage: study.sh PATH_TO_ragmop SOURCE_DIR}
source_dir=${2:?usage: study.sh PATH_TO_ragmop SOURCE_DIR}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

failures=0
fail() {
    echo "FAIL: $*" >&2
    failures=$((failures + 1))
}

# --- the shipped demo grid ------------------------------------------------------------
"$ragmop" study "$source_dir/configs/studies/demo-grid.json" --out "$work/grid" --workers 2 >"$work/out" 2>"$work/err"
rc=$?
[ "$rc" -eq 0 ] || fail "demo grid: exit $rc, expected 0; stderr:
$(cat "$work/err")"
[ -f "$work/grid/study.csv" ] || fail "no study.csv"
[ -f "$work/grid/study.json" ] || fail "no study.json"
rows=$(($(wc -l <"$work/grid/study.csv") - 1))
[ "$rows" -eq 6 ] || fail "study.csv has $rows rows, expected 6"
converged=$(grep -c ',converged,' "$work/grid/study.csv")
[ "$converged" -eq 6 ] || fail "$converged of 6 rows converged"
for k in 1 2 3 4 5 6; do
    [ -f "$work/grid/weight-azimuth-0$k/summary.json" ] || fail "no folder for case weight-azimuth-0$k"
done
if command -v gnuplot >/dev/null 2>&1; then
    for v in liftoff_mass_kg azimuth_deg; do
        [ -s "$work/grid/payoff-vs-$v.svg" ] || fail "no payoff-vs-$v.svg"
        [ -s "$work/grid/payoff-vs-$v.png" ] || fail "no payoff-vs-$v.png"
    done
fi

# --- an invalid study: every problem with its pointer, nothing run --------------------
cat >"$work/bad.json" <<JSON
{"schema_version": 1, "name": "bad", "base": "$source_dir/configs/cases/two-stage-demo.json", "colour": 1,
 "variations": [{"name": "w", "pointer": "/launch/liftoff_mass_kg", "values": [120000.0, -1.0]},
                {"name": "az", "pointer": "/launch/nowhere/azimuth_deg", "range": {"from": 90, "to": 80, "step": 5}}]}
JSON
"$ragmop" study "$work/bad.json" --out "$work/bad" >"$work/out" 2>"$work/err"
rc=$?
[ "$rc" -eq 2 ] || fail "invalid study: exit $rc, expected 2"
for p in /colour /variations/0/values/1 /variations/1/pointer /variations/1/range/to; do
    grep -q "^$p: " "$work/err" || fail "invalid study: no line for $p; stderr:
$(cat "$work/err")"
done
[ ! -e "$work/bad" ] || fail "invalid study wrote outputs"

[ "$failures" -eq 0 ] && echo "study.sh: all checks passed"
exit $((failures > 0))
