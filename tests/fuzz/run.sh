#!/usr/bin/env bash
# tests/fuzz/run.sh BUILD-DIR [ci | SECONDS]: runs every libFuzzer target of BUILD-DIR (a
# -DRAGMOP_FUZZ=ON clang build), seeded from the kept corpus tests/fuzz/corpus/<target>
# (read only: new inputs go to a scratch folder).
#   ci (the default; what .ci/run does): seed 1 and a fixed number of inputs per target,
#      so a run is reproducible and CI passes or fails on the code, not on luck;
#   SECONDS: exploration, a random seed for SECONDS per target (run it for minutes or
#      hours to find new inputs; add what it finds to the corpus with the fix).
# Exit 1 on the first crash, leak, timeout or sanitizer report, naming the input that
# did it (copied to BUILD-DIR/fuzz-artifacts/). Prints inputs run per target.
set -uo pipefail
build=${1:?usage: tests/fuzz/run.sh BUILD-DIR [ci | SECONDS]}
mode=${2:-ci}
src=$(cd "$(dirname "$0")/../.." && pwd)
artifacts="$build/fuzz-artifacts"
mkdir -p "$artifacts"
# Inputs per target in ci mode: about 20-40 s each on a 2-core CI machine.
declare -A ci_runs=([case_json]=40000 [study_json]=15000 [dispersions_json]=10000 [deck]=8000 [dds_messages]=2000000)
status=0
for t in case_json study_json dispersions_json deck dds_messages; do
  bin="$build/bin/fuzz_$t"
  [ -x "$bin" ] || { echo "fuzz: $bin missing (build target ragmop_fuzz)" >&2; exit 2; }
  if [ "$mode" = ci ]; then
    budget=(-seed=1 -runs="${ci_runs[$t]}")
    what="${ci_runs[$t]} inputs from seed 1"
  else
    budget=(-max_total_time="$mode")
    what="${mode} s"
  fi
  work=$(mktemp -d)
  mkdir -p "$work/corpus"
  # -timeout: an input taking 10 s is a hang; -rss_limit_mb: 2 GB is a memory blow-up.
  start=$(date +%s)
  "$bin" "${budget[@]}" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
    -artifact_prefix="$work/" "$work/corpus" "$src/tests/fuzz/corpus/$t" >"$work/log" 2>&1
  rc=$?
  took=$(( $(date +%s) - start ))
  runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$work/log" | grep -o '[0-9]*$' || true)
  if [ $rc -ne 0 ]; then
    status=1
    echo "fuzz_$t: FAILED (exit $rc) after ${runs:-?} inputs:" >&2
    grep -E 'ERROR|SUMMARY|Test unit written|==[0-9]+==' "$work/log" | head -20 >&2
    cp "$work"/crash-* "$work"/leak-* "$work"/timeout-* "$work"/oom-* "$artifacts"/ 2>/dev/null
    echo "fuzz_$t: inputs kept in $artifacts; full log $artifacts/fuzz_$t.log" >&2
    cp "$work/log" "$artifacts/fuzz_$t.log"
  else
    echo "fuzz_$t: ${runs:-?} inputs ($what) in ${took} s, no crash ($(ls "$work/corpus" | wc -l) new corpus entries)"
  fi
  rm -rf "$work"
done
exit $status
