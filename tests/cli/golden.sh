#!/usr/bin/env bash
# Golden files: every shipped case (configs/cases/*.json), flown once as `ragmop simulate`
# and optimised as `ragmop run --workers 2`, must give the summary.json (less
# counters.wall_time_s) and trajectory.csv kept under tests/data/golden/CASE/, bit for bit.
# A refactoring must leave them unchanged; a change that is meant to move a result
# regenerates them with `bash tests/data/golden/update.sh build/bin/ragmop` and says why in
# its commit.
# Usage: bash golden.sh PATH_TO_ragmop SOURCE_DIR
set -u

ragmop=${1:?usage: golden.sh PATH_TO_ragmop SOURCE_DIR}
source_dir=${2:?usage: golden.sh PATH_TO_ragmop SOURCE_DIR}
golden="$source_dir/tests/data/golden"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

source "$golden/outputs.sh"

failures=0
checked=0
for case_file in "$source_dir"/configs/cases/*.json; do
    name=$(basename "$case_file" .json)
    if [ ! -d "$golden/$name" ]; then
        echo "FAIL: $name: no golden files in tests/data/golden/$name (regenerate with tests/data/golden/update.sh)" >&2
        failures=$((failures + 1))
        continue
    fi
    golden_outputs "$ragmop" "$case_file" "$work/$name" || {
        echo "FAIL: $name: ragmop exited with an error; see $work/$name/*.log" >&2
        cat "$work/$name"/*.log >&2
        failures=$((failures + 1))
        continue
    }
    for f in simulate/summary.json simulate/trajectory.csv run/summary.json run/trajectory.csv; do
        checked=$((checked + 1))
        if ! cmp -s "$golden/$name/$f" "$work/$name/$f"; then
            echo "FAIL: $name/$f differs from tests/data/golden/$name/$f:" >&2
            diff "$golden/$name/$f" "$work/$name/$f" | head -20 >&2
            failures=$((failures + 1))
        fi
    done
done

# Every golden folder belongs to a shipped case (a renamed case leaves none behind).
for dir in "$golden"/*/; do
    name=$(basename "$dir")
    [ -f "$source_dir/configs/cases/$name.json" ] || {
        echo "FAIL: tests/data/golden/$name has no configs/cases/$name.json" >&2
        failures=$((failures + 1))
    }
done

echo "golden: $checked files compared, $failures failures"
[ "$failures" -eq 0 ]
