#!/usr/bin/env bash
# `ragmop validate` of a trade study or a dispersion analysis validates it (the file, its
# base case and every case it generates) without running anything: exit 0 with one
# line saying what it is and how many cases, exit 2 with one `POINTER: message` line per
# problem. (It said to run the file elsewhere and exited 2.)
# Usage: bash validate_files.sh PATH_TO_ragmop SOURCE_DIR
set -u
ragmop=${1:?usage: validate_files.sh PATH_TO_ragmop SOURCE_DIR}
src=${2:?usage: validate_files.sh PATH_TO_ragmop SOURCE_DIR}
. "$(dirname "${BASH_SOURCE[0]}")/lib/test_lib.sh"

expect() {  # NAME RC LINE-REGEX STREAM FILE
    local name=$1 want=$2 line=$3 stream=$4 file=$5
    timeout 60 "$ragmop" validate "$file" >"$work/$name.out" 2>"$work/$name.err"
    local rc=$?
    [ "$rc" -eq "$want" ] || fail "$name: exit $rc, expected $want; stderr: $(cat "$work/$name.err")"
    grep -Eq -- "$line" "$work/$name.$stream" || fail "$name: no line '$line' on std$stream: $(cat "$work/$name.$stream")"
}

study="$src/configs/studies/demo-grid.json"
expect study 0 "^$study: valid trade study 'demo-grid' \\(6 cases, every one valid; run it with \`ragmop study" out "$study"
disp="$src/configs/dispersions/sample-dispersions.json"
expect dispersions 0 "^$disp: valid dispersion analysis '.*' \\([0-9]+ samples of [0-9]+ dispersed inputs?, every sample's case valid" out "$disp"

# A study whose values make a generated case invalid: exit 2, the case named.
python3 - "$study" "$work/bad-study.json" "$src" <<'PY'
import json, sys, os
d = json.load(open(sys.argv[1]))
if isinstance(d.get("base"), str):
    d["base"] = os.path.abspath(os.path.join(os.path.dirname(sys.argv[1]), d["base"]))
d["variations"][0]["grid"][0]["values"][0] = -5.0
json.dump(d, open(sys.argv[2], "w"))
PY
expect bad-study 2 "^/variations/0/" err "$work/bad-study.json"
grep -q "is not a valid trade study" "$work/bad-study.err" || fail "bad study: no closing line: $(cat "$work/bad-study.err")"
[ ! -s "$work/bad-study.out" ] || fail "bad study: stdout not empty: $(cat "$work/bad-study.out")"

# A dispersion file with an unknown key: exit 2 naming it.
python3 - "$disp" "$work/bad-disp.json" <<'PY'
import json, sys, os
d = json.load(open(sys.argv[1]))
if isinstance(d.get("base"), str):
    d["base"] = os.path.abspath(os.path.join(os.path.dirname(sys.argv[1]), d["base"]))
d["no_such_key"] = 1
json.dump(d, open(sys.argv[2], "w"))
PY
expect bad-disp 2 "^/: unknown key" err "$work/bad-disp.json"

[ "$failures" -eq 0 ] || exit 1
echo "validate_files: ok"
