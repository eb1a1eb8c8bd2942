#!/usr/bin/env bash
# `ragmop import DECK` contract (interfaces.md): a legacy $INPUT ... $END namelist deck
# (manual 9.4.2) becomes case JSON on stdout, exit 0, and that JSON passes
# `ragmop validate`; a deck with problems exits 2 with one "DECK:LINE:COL: message" line
# per problem on stderr and nothing on stdout.
# Usage: bash import.sh PATH_TO_ragmop SOURCE_DIR
set -u

ragmop=${1:?usage: import.sh PATH_TO_ragmop SOURCE_DIR}
source_dir=${2:?usage: import.sh PATH_TO_ragmop SOURCE_DIR}
decks="$source_dir/tests/data/decks"
. "$(dirname "${BASH_SOURCE[0]}")/lib/test_lib.sh"

# run ARGS...: sets rc, out, err
run() {
    "$ragmop" import "$@" >"$work/out" 2>"$work/err"
    rc=$?
    out=$(cat "$work/out")
    err=$(cat "$work/err")
}

# --- the 9.5 sample deck: valid JSON that `ragmop validate` accepts --------------------
run "$decks/shuttle-1972-sample.nml"
[ "$rc" -eq 0 ] || fail "sample deck: exit $rc, expected 0; stderr:
$err"
cp "$work/out" "$work/sample.json"
"$ragmop" validate "$work/sample.json" >"$work/vout" 2>"$work/verr" ||
    fail "sample deck: the imported case does not validate:
$(cat "$work/verr")"
grep -q '^  "schema_version": 1,$' "$work/sample.json" || fail "sample deck: output is not 2-space indented JSON"
grep -q '"optimization"' "$work/sample.json" || fail "sample deck: no optimization block (KDB selects 5 parameters)"
if grep -v 'warning: ' "$work/err" | grep -q .; then fail "sample deck: non-warning lines on stderr:
$err"; fi

# --- several $INPUT groups: case 1 with a warning, --case 2 the changed case -----------
run "$decks/two-cases.nml"
[ "$rc" -eq 0 ] || fail "two cases: exit $rc, expected 0"
grep -q 'warning: the deck holds 2 cases' "$work/err" || fail "two cases: no warning about the second case: $err"
grep -q '"duration_s": 100.0' "$work/out" || fail "two cases: case 1 should have TAUT(1) = 100"
run --case 2 "$decks/two-cases.nml"
[ "$rc" -eq 0 ] || fail "two cases --case 2: exit $rc, expected 0"
grep -q '"duration_s": 120.0' "$work/out" || fail "two cases --case 2: TAUT(1) should be 120"
run --case 3 "$decks/two-cases.nml"
[ "$rc" -eq 2 ] || fail "two cases --case 3: exit $rc, expected 2"

# --- syntax errors: every one, with line and column ------------------------------------
run "$decks/bad-syntax.nml"
[ "$rc" -eq 2 ] || fail "bad deck: exit $rc, expected 2"
[ -z "$out" ] || fail "bad deck: stdout must be empty, had: $out"
for line in \
    "bad-syntax.nml:3:2: unknown variable 'TAUTT' (did you mean 'TAUT'?)" \
    "bad-syntax.nml:4:7: 'KP' is an integer variable" \
    "bad-syntax.nml:5:6: subscript out of range for 'TAUT(15)'" \
    "bad-syntax.nml:6:14: values must be separated by commas (rule 4)"; do
    grep -qF -- "$line" "$work/err" || fail "bad deck: no line '$line' on stderr:
$err"
done
n=$(grep -cE '^[^ ]*bad-syntax.nml:[0-9]+:[0-9]+: ' "$work/err")
[ "$n" -eq 4 ] || fail "bad deck: $n problem lines, expected 4:
$err"

# --- a deck that parses but is not a valid case: the variable is named ----------------
run "$decks/invalid-case.nml"
[ "$rc" -eq 2 ] || fail "invalid case: exit $rc, expected 2"
grep -qF 'invalid-case.nml:7:9: TAUT(1) (/thrust_events/0/duration_s): must be >= 0' "$work/err" ||
    fail "invalid case: TAUT(1) not named with its position:
$err"

# --- a file that does not exist --------------------------------------------------------
run "$work/no-such-deck.nml"
[ "$rc" -eq 2 ] || fail "missing deck: exit $rc, expected 2"
grep -q 'no-such-deck.nml: cannot read the deck' "$work/err" || fail "missing deck: unclear message: $err"

# --- a file that never ends (/dev/zero): refused at the 4 MiB bound, not read whole ------
start=$(date +%s)
run /dev/zero
[ "$rc" -eq 2 ] || fail "/dev/zero: exit $rc, expected 2"
grep -q '/dev/zero: the deck is more than 4194304 bytes; at most 4194304 (50 000 cards) are read' "$work/err" ||
    fail "/dev/zero: no size-limit message: $err"
[ $(( $(date +%s) - start )) -lt 20 ] || fail "/dev/zero: took more than 20 s"

if [ "$failures" -gt 0 ]; then
    echo "$failures check(s) failed" >&2
    exit 1
fi
echo "import.sh: all checks passed"
