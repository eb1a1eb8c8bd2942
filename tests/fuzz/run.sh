#!/usr/bin/env bash
# tests/fuzz/run.sh BUILD-DIR [SECONDS]: runs every libFuzzer target of BUILD-DIR (a
# -DRAGMOP_FUZZ=ON clang build) for SECONDS each (default 30), seeded from the kept
# corpus tests/fuzz/corpus/<target> (read only: new inputs go to a scratch folder).
# Exit 1 on the first crash, leak, timeout or sanitizer report, naming the input that
# did it (copied to BUILD-DIR/fuzz-artifacts/). Prints inputs run per target.
set -uo pipefail
build=${1:?usage: tests/fuzz/run.sh BUILD-DIR [SECONDS]}
seconds=${2:-30}
src=$(cd "$(dirname "$0")/../.." && pwd)
artifacts="$build/fuzz-artifacts"
mkdir -p "$artifacts"
status=0
for t in case_json study_json deck dds_messages; do
  bin="$build/bin/fuzz_$t"
  [ -x "$bin" ] || { echo "fuzz: $bin missing (build target ragmop_fuzz)" >&2; exit 2; }
  work=$(mktemp -d)
  mkdir -p "$work/corpus"
  # -timeout: an input taking 10 s is a hang; -rss_limit_mb: 2 GB is a memory blow-up.
  "$bin" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
    -artifact_prefix="$work/" "$work/corpus" "$src/tests/fuzz/corpus/$t" >"$work/log" 2>&1
  rc=$?
  runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$work/log" | grep -o '[0-9]*$' || true)
  if [ $rc -ne 0 ]; then
    status=1
    echo "fuzz_$t: FAILED (exit $rc) after ${runs:-?} inputs:" >&2
    grep -E 'ERROR|SUMMARY|Test unit written|==[0-9]+==' "$work/log" | head -20 >&2
    cp "$work"/crash-* "$work"/leak-* "$work"/timeout-* "$work"/oom-* "$artifacts"/ 2>/dev/null
    echo "fuzz_$t: inputs kept in $artifacts; full log $artifacts/fuzz_$t.log" >&2
    cp "$work/log" "$artifacts/fuzz_$t.log"
  else
    echo "fuzz_$t: ${runs:-?} inputs in ${seconds} s, no crash ($(ls "$work/corpus" | wc -l) new corpus entries)"
  fi
  rm -rf "$work"
done
exit $status
