#!/usr/bin/env bash
# Regenerates the golden files of tests/cli/golden.sh from the given build:
#   bash tests/data/golden/update.sh build/bin/ragmop
# Only for a change that is meant to move a shipped case's result; say why in the commit.
set -euo pipefail
ragmop=$(realpath "${1:?usage: update.sh PATH_TO_ragmop}")
golden=$(cd "$(dirname "$0")" && pwd)
source_dir=$(cd "$golden/../../.." && pwd)
source "$golden/outputs.sh"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for case_file in "$source_dir"/configs/cases/*.json; do
    name=$(basename "$case_file" .json)
    golden_outputs "$ragmop" "$case_file" "$work/$name" || { cat "$work/$name"/*.log >&2; exit 1; }
    rm -rf "${golden:?}/$name"
    mkdir -p "$golden/$name/simulate" "$golden/$name/run"
    for f in simulate/summary.json simulate/trajectory.csv run/summary.json run/trajectory.csv; do
        cp "$work/$name/$f" "$golden/$name/$f"
    done
    echo "update: $name"
done
