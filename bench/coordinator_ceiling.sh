#!/usr/bin/env bash
# bench/coordinator_ceiling.sh BIN_DIR SOURCE_DIR: the coordinator's own cost per job,
# with workers that answer at once (ragmop-worker --test-instant-answers: one flight per
# definition, then that answer for every job), so the coordinator (broker, store,
# verification, progress, the dispersion run's bookkeeping) is all that is measured.
#
# For each worker count W (one-slot worker processes, loopback, DDS domain 204 unless
# RAGMOP_DDS_DOMAIN is set) and each coordinator mode:
#   disk    the default store (RESULTS/coordinator.sqlite, WAL)
#   memory  --store :memory: (SQLite in memory: the store's disk writes off)
#   verify  the default store and --verify-fraction 0.1
# two dispersion runs of the manual's sample (open loop) are submitted, of SMALL and LARGE
# samples; the difference between them is the marginal cost of LARGE - SMALL sample jobs
# (the fixed cost of a run, its nominal flight, statistics and report, cancels):
#   jobs_per_s   (LARGE - SMALL) / (wall(LARGE) - wall(SMALL)), dispatched and collected
#   cpu_us_job   coordinator CPU (user + system, /proc/PID/stat) per marginal job
#   ceiling_jobs_per_s  1e6 / cpu_us_job: jobs per second with a core of its own
# Output: one CSV line per (mode, W) on stdout.
# Environment: WORKERS (default "1 2 4 8 16 32 64"), MODES (default "disk memory verify"),
# SMALL (default 200), LARGE (default 1200).
#
# Figures, 2026-12-22, 2-core shared VM under a load of 50 to 100, SMALL=100 LARGE=1100,
# jobs and answers in batches (JobBatch / ResultBatch, workers' default --prefetch)
# (mode,workers,jobs_per_s,cpu_us_job,ceiling_jobs_per_s):
#   disk,1,1803,110.0,9091     disk,4,2418,100.0,10000    disk,16,1475,80.0,12500
#   disk,64,191,180.0,5556     memory,16,1047,100.0,10000 verify,16,944,290.0,3448
# Before the batches (one Job, one result and two statuses per job): disk 240 / 160 /
# 280 us at 1 / 4 / 16 workers, memory 210 us at 16; 64 not measurable.
# CPU is counted in 10 ms ticks: with 1000 marginal jobs a figure is good to about 20 us.
set -euo pipefail
BIN=$(cd "${1:?usage: $0 BIN_DIR SOURCE_DIR}" && pwd)
SRC=$(cd "${2:?usage: $0 BIN_DIR SOURCE_DIR}" && pwd)
WORKERS=${WORKERS:-"1 2 4 8 16 32 64"}
MODES=${MODES:-"disk memory verify"}
SMALL=${SMALL:-200}
LARGE=${LARGE:-1200}
export RAGMOP_DDS_DOMAIN=${RAGMOP_DDS_DOMAIN:-204}
WORK=$(mktemp -d /tmp/ragmop-ceiling.XXXXXX)
PIDS=()
stop_all() {
  for p in "${PIDS[@]}"; do kill -TERM "$p" 2>/dev/null || true; done
  for p in "${PIDS[@]}"; do wait "$p" 2>/dev/null || true; done
  PIDS=()
}
trap 'stop_all; rm -rf "$WORK"' EXIT

# A dispersion file of N samples: the two-stage demo, open loop, two dispersed inputs,
# base by absolute path. Its flight is cheap: an instant worker flies the first job of
# each definition for real, and with the manual's guided sample here 64 workers flew 64
# guided trajectories at once per run on 2 cores (most of the "64 workers did not
# finish"; the rest was the wait for the workers below).
dispersions() {
  cat > "$WORK/disp-$1.json" <<JSON
{"schema_version": 1, "name": "ceiling", "base": "$SRC/configs/cases/two-stage-demo.json",
 "samples": $1, "seed": 15, "mode": "open_loop",
 "inputs": [{"name": "thrust", "group": "liquid_thrust", "distribution": {"type": "normal", "sigma": 0.01}},
            {"name": "rho", "group": "atmosphere_density", "distribution": {"type": "normal", "sigma": 0.01}}]}
JSON
  echo "$WORK/disp-$1.json"
}
# Until the coordinator has logged W workers joined (at most 120 s). `ragmop workers
# --listen 1` was the test before: a new client rarely discovers 64 and more
# participants within its 1 s listen, so that loop ran all its 60 rounds.
wait_joined() {
  for _ in $(seq 1 600); do
    [ "$(grep -c ' joined with' "$1")" -ge "$2" ] && return 0
    sleep 0.2
  done
  echo "only $(grep -c ' joined with' "$1") of $2 workers joined" >&2
}
cpu_ticks() { awk '{ print $14 + $15 }' "/proc/$1/stat"; }
now() { date +%s.%N; }

echo "mode,workers,jobs_per_s,cpu_us_job,ceiling_jobs_per_s"
small=$(dispersions "$SMALL"); large=$(dispersions "$LARGE"); warm=$(dispersions 20)
hz=$(getconf CLK_TCK)
for mode in $MODES; do
  for w in $WORKERS; do
    r="$WORK/results-$mode-$w"
    extra=()
    [ "$mode" = memory ] && extra=(--store :memory:)
    [ "$mode" = verify ] && extra=(--verify-fraction 0.1)
    "$BIN/ragmop-coordinator" --results "$r" --no-http "${extra[@]}" >"$WORK/coordinator-$mode-$w.log" 2>&1 &
    coord=$!
    PIDS+=("$coord")
    for k in $(seq 1 "$w"); do
      "$BIN/ragmop-worker" --slots 1 --test-instant-answers --id "cw$k" >"$WORK/worker-$k.log" 2>&1 &
      PIDS+=("$!")
    done
    wait_joined "$WORK/coordinator-$mode-$w.log" "$w"
    "$BIN/ragmop" submit "$warm" --wait --out "$WORK/warm" >/dev/null 2>&1 || true
    c0=$(cpu_ticks "$coord"); t0=$(now)
    "$BIN/ragmop" submit "$small" --wait --out "$WORK/small" >/dev/null 2>&1 || true
    c1=$(cpu_ticks "$coord"); t1=$(now)
    "$BIN/ragmop" submit "$large" --wait --out "$WORK/large" >/dev/null 2>&1 || true
    c2=$(cpu_ticks "$coord"); t2=$(now)
    grep -q '"samples"' "$WORK/large/statistics.json" 2>/dev/null \
      || { echo "no statistics.json for $mode/$w; coordinator log:" >&2; tail -n 20 "$WORK/coordinator-$mode-$w.log" >&2; }
    awk -v n=$(( LARGE - SMALL )) -v m="$mode" -v w="$w" -v hz="$hz" \
        -v a="$c0" -v b="$c1" -v c="$c2" -v t0="$t0" -v t1="$t1" -v t2="$t2" 'BEGIN {
      cpu = ((c - b) - (b - a)) / hz; wall = (t2 - t1) - (t1 - t0);
      us = cpu / n * 1e6; if (us <= 0) us = 0.001;
      printf "%s,%d,%.0f,%.1f,%.0f\n", m, w, n / wall, us, 1e6 / us }'
    stop_all
  done
done
