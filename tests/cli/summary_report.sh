#!/usr/bin/env bash
# The full summary of a run (RunSummary, common/include/ragmop/io/run_summary.hpp):
# `ragmop run --out DIR` writes it as DIR/summary.txt, `ragmop report DIR --full` prints
# the same text from DIR/summary.json and writes nothing; its last stderr line is the
# brief report. A folder without an optimisation's summary.json is refused (exit 2).
# Usage: bash summary_report.sh PATH_TO_ragmop SOURCE_DIR
set -u

ragmop=${1:?usage: summary_report.sh PATH_TO_ragmop SOURCE_DIR}
source_dir=${2:?usage: summary_report.sh PATH_TO_ragmop SOURCE_DIR}
. "$(dirname "${BASH_SOURCE[0]}")/lib/test_lib.sh"
sample="$source_dir/configs/cases/shuttle-1972-sample.json"

"$ragmop" run "$sample" --out "$work/r" --quiet >"$work/run.out" 2>"$work/run.err" \
    || fail "run of the sample failed: $(tail -3 "$work/run.err")"
tail -1 "$work/run.err" | grep -Eqx 'ragmop run: result: payload [0-9.]+ kg \([0-9.]+ kg at the targets\) from iteration [0-9]+' \
    || fail "run's last line is not the brief report: $(tail -1 "$work/run.err")"
[ -s "$work/r/summary.txt" ] || fail "run wrote no summary.txt"

ls "$work/r" >"$work/before"
"$ragmop" report "$work/r" --full >"$work/full.out" 2>"$work/err"
rc=$?
[ "$rc" -eq 0 ] || fail "report --full: exit $rc, expected 0; stderr: $(cat "$work/err")"
cmp -s "$work/full.out" "$work/r/summary.txt" || fail "report --full differs from summary.txt: $(diff "$work/full.out" "$work/r/summary.txt" | head -5)"
ls "$work/r" | cmp -s - "$work/before" || fail "report --full wrote files: $(ls "$work/r" | diff "$work/before" - )"
for want in 'RAGMOP OPTIMISATION SUMMARY' '^Status  *converged$' '^Solution usable  *yes (converged)$' \
    '^Method  *[a-z_]* (convergence test [a-z_]*)$' '^Iterations  *[0-9]' '^Trajectories  *[0-9]' '^Wall time  *[0-9.e-]* s$' \
    '^  returned point  *[0-9.]* kg, from iteration [0-9]' '^  at the targets  *[0-9.]* kg' \
    '^  first-order (reduced gradient)' '^  predicted gain' '^  constraint  *where  *value  *target / bounds  *tolerance  *residual' \
    '^Active bounds' '^Warnings'; do
    grep -q -- "$want" "$work/full.out" || fail "report --full has no line matching '$want'"
done
# Every constraint of summary.json has its row.
python3 - "$work/r/summary.json" "$work/full.out" <<'PY' || fail "report --full misses a constraint row"
import json, sys
summary = json.load(open(sys.argv[1]))
text = open(sys.argv[2]).read().splitlines()
for c in summary["constraints"]:
    if not any(l.startswith("  " + c["name"] + " ") for l in text):
        sys.exit("no row for " + c["name"])
PY

# Not an optimisation's folder: refused, exit 2, the reason named.
"$ragmop" simulate "$sample" --out "$work/s" --quiet >/dev/null 2>&1 || fail "simulate of the sample failed"
"$ragmop" report "$work/s" --full >"$work/out" 2>"$work/err"
rc=$?
[ "$rc" -eq 2 ] || fail "report --full of a simulate folder: exit $rc, expected 2"
grep -q 'summary.json has no "status" and "optimality"' "$work/err" || fail "report --full of a simulate folder: $(cat "$work/err")"
"$ragmop" report "$work/nowhere" --full >/dev/null 2>"$work/err"
[ $? -eq 2 ] || fail "report --full of a missing folder: expected exit 2"
grep -q 'holds no summary.json' "$work/err" || fail "report --full of a missing folder: $(cat "$work/err")"
"$ragmop" report "$work/r" --full --pdf >/dev/null 2>&1
[ $? -eq 2 ] || fail "report --full --pdf: expected exit 2 (usage)"

if [ "$failures" -gt 0 ]; then
    echo "$failures failure(s)" >&2
    exit 1
fi
echo "summary_report.sh: all checks passed"
