# golden_outputs RAGMOP CASE DIR: the outputs the golden files keep, in DIR/simulate and
# DIR/run (summary.json with counters.wall_time_s removed, keys as written; trajectory.csv
# as written). Sourced by tests/cli/golden.sh and tests/data/golden/update.sh, so the test
# and the regeneration make the files the same way.
golden_outputs() {
    local ragmop=$1 case_file=$2 dir=$3
    mkdir -p "$dir"
    timeout 300 "$ragmop" simulate "$case_file" --out "$dir/simulate-out" --quiet >"$dir/simulate.log" 2>&1 || return 1
    # run exits 1 for a case that ends short of convergence: its outputs are kept all the same.
    timeout 600 "$ragmop" run "$case_file" --out "$dir/run-out" --workers 2 --quiet >"$dir/run.log" 2>&1
    [ $? -le 1 ] || return 1
    local kind
    for kind in simulate run; do
        mkdir -p "$dir/$kind"
        python3 - "$dir/$kind-out/summary.json" "$dir/$kind/summary.json" <<'PY' || return 1
import json, sys
with open(sys.argv[1]) as f:
    summary = json.load(f)
summary.get("counters", {}).pop("wall_time_s", None)
with open(sys.argv[2], "w") as f:
    json.dump(summary, f, indent=1, sort_keys=True)
    f.write("\n")
PY
        cp "$dir/$kind-out/trajectory.csv" "$dir/$kind/trajectory.csv"
    done
}
