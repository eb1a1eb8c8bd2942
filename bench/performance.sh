#!/usr/bin/env bash
# bench/performance.sh RAGMOP SOURCE_DIR [REPEATS] — where RAGMOP stands on speed.
#
# For the §9.5 sample, the two-stage demo, its max-q variant and the three-stage example,
# at the case's own optimality tolerance and at 1e-7, with 1 and 2 worker slots:
#   traj      trajectories flown (summary.json counters.trajectories)
#   wall      whole-process wall time of `ragmop run CASE --quiet --out DIR` (s)
#   cpu       its user + system CPU time, children (gnuplot) included (s)
#   cpu/wall  cores kept busy on average
#   opt       the optimisation's own wall time (counters.wall_time_s, no start-up or report)
#   us/traj   opt / traj with 1 slot: the cost of one trajectory inside an optimisation
# then the 36-case study bench/studies/demo-36.json (4 lift-off masses x 9 azimuths) with
# 1 and 2 slots: wall, CPU, trajectories and the gnuplot processes it started (a
# counting wrapper first on PATH), and the speed-up of 2 slots over 1;
# finally the instructions of one trajectory of each case (callgrind: independent of the
# load): the nominal as `simulate` flies it (every print and integrator step recorded) and
# the mean over an optimisation's trajectories (`run --workers 1`, inside
# CaseProblem::evaluate: what the optimizer pays per trajectory).
# Each figure is the best (least wall) of REPEATS runs (default 3). Timed, so a bench, not
# a test: run it on an otherwise idle machine. Needs GNU time (/usr/bin/time), python3
# and gnuplot. Targets (issue: performance): study 2 slots >= 1.8x faster than 1; a single
# optimisation's cpu/wall >= 1.7 with 2 slots.
#
# 2026-12-22, this 2-core machine shared with five other engineers' builds (load average
# 10-150, so this process got 0.1-0.5 of a core: the wall times and cpu/wall figures say
# nothing about scaling then; the CPU times and the instruction counts do), REPEATS=1,
# before (main at 95e7a9a) -> after (branch s23):
#   CPU s, 1 slot      sample 0.93 -> 0.90   demo 0.22 -> 0.14   max-q 0.22 -> 0.15
#                      three-stage 0.28 -> 0.23   (the case file was read with a
#                      zero-filled 16 MiB buffer, twice per run: ~80 ms)
#   study demo-36      CPU 5.25 -> 3.48 s (1 slot), 5.33 -> 3.81 s (2 slots); gnuplot
#                      processes 38 -> 4; 2079 trajectories either way
#   instructions/traj  sample 60.71 M -> 60.47 M, demo 8.21 -> 8.10 M, max-q 8.22 -> 8.10 M,
#                      three-stage 12.18 -> 12.04 M
#   trajectories       unchanged (sample 95 / 106 at 1e-7, demo 54 / 63, max-q 57 / 72,
#                      three-stage 63 / 129): the iterates are bit-identical
#
# 2026-12-22, trajectory cost (issue: cheaper trajectories), main at cea5d13 -> branch
# s30c, callgrind instructions per trajectory (independent of the load), every result
# bit-identical (same trajectories and iterates):
#   in an optimisation  sample 72.97 M -> 51.04 M (0.70x), demo 5.84 -> 4.39 M (0.75x),
#                       max-q 5.89 -> 4.44 M (0.75x), three-stage 11.13 -> 9.09 M (0.82x)
#   simulate nominal    sample 61.13 M -> 44.39 M, demo 8.49 -> 7.50 M, max-q 8.49 ->
#                       7.50 M, three-stage 12.62 -> 11.19 M (the dense step records
#                       of simulate are output, unchanged)
# Timed runs at load average 80 (this process got about a third of a core: wall and
# cpu/wall say nothing about scaling, and CPU times are inflated by the contention),
# REPEATS=1, before -> after:
#   sample run, CPU s   1 slot 1.12 -> 0.94, 2 slots 1.12 -> 0.80 (95 trajectories)
#   study demo-36, CPU  1 slot 4.14 -> 4.06 s, 2 slots 4.44 -> 4.35 s (2241
#                       trajectories of ~0.5 ms: the study's CPU is mostly elsewhere)
# 2026-12-22, every slot busy: the CPU that is not trajectories (issue: performance, item
# 1), main at d7bb15a -> branch s31d, every output file byte-identical (the run folders
# of the demo and the sample, a 4-case study, the goldens) but the wall-time figures.
# callgrind instructions (independent of the load):
#   run two-stage-demo --workers 1   486.7 M -> 427.5 M (the optimisation's trajectories
#                                    300.3 M both); its report 84.1 M -> 47.6 M, the
#                                    three trajectory CSVs 43.4 M -> 19.0 M
#   study bench/studies/demo-4.json  1918.5 M -> 1665.8 M (ragmop, 2 slots, gnuplot not
#                                    counted); trajectories 1242.4 M both, the rest
#                                    676 M -> 423 M: run_case's outputs and reports
#                                    626 M -> 355 M (report.html 337 M -> 170 M, the dense
#                                    trajectories 160 M -> 78 M)
#   (valgrind --tool=callgrind ragmop study bench/studies/demo-4.json --workers 2 --out D)
# perf stat task-clock, children included, of the 36-case study with 2 slots at load
# average ~10 (this process got well under a core: wall and cpu/wall say nothing about
# scaling), 3 alternating pairs: 3.46 / 3.60 / 3.64 s -> 3.23 / 3.35 / 3.58 s. Left: the
# trajectories (~1.1 s) and gnuplot (~1 s: every number and string of a plot script is an
# expression gnuplot evaluates between two sigaction and one sigprocmask system calls,
# ~3 500 per case report, ~375 000 system calls in the study).
#
# 2026-12-22, trajectory cost, branch s31f (from d7bb15a), callgrind instructions per
# trajectory, every result bit-identical (cli.golden unchanged; same trajectories:
# sample 95, demo 63, max-q 72, three-stage 116):
#   in an optimisation  sample 51.95 M -> 43.55 M, demo 4.77 -> 4.00 M, max-q 4.82 ->
#                       4.03 M, three-stage 9.56 -> 7.79 M; against cea5d13 (72.97,
#                       5.84, 5.89, 11.13 M): 0.60x, 0.68x, 0.68x, 0.70x
#   simulate nominal    sample 44.95 M -> 43.89 M, demo 7.90 -> 7.03 M, max-q 7.90 ->
#                       7.03 M, three-stage 11.72 -> 10.50 M
#   where it went       golden-section samples of the step maxima evaluate only the
#                       quantity they locate (the sample's q-alpha plateau: 55 searches
#                       a trajectory); RK4 partial steps share k1, a located root
#                       keeps its iterate and its iterations evaluate only the event
#                       function located (max q and the g-limit onset need the forces); the three-stage example's per-trajectory case
#                       rebuild fits the built-in atmosphere once and looks names up in a
#                       table; alpha's branch from an approximate atan2
#   what is left        sample: the 3x3 decomposition of the moment balance (~24 %,
#                       not bit-identical to replace), CVODE itself (~25 %); RK4 cases:
#                       root location (~25 %: ~28 Illinois iterations of a partial RK4
#                       step each, to a 1e-10 s bracket), the atmosphere and aero splines;
#                       three-stage: re-validating the rebuilt case JSON (~25 %)
#
# 2026-12-22, trajectory cost: event roots and step maxima, branch s32b (from 80a5a8e),
# callgrind instructions per trajectory in an optimisation (same trajectory counts:
# sample 95, demo 63, max-q 72, three-stage 116; the RK4 results move in the last
# digits, the sample's only in its summary extremes, ~1e-13):
#   RK4 event roots     Anderson-Bjorck regula falsi (sign_change.hpp) for the Illinois
#                       iteration, which converged as a bisection: 2-7 partial steps a
#                       root instead of 26-36; demo 3.99 -> 3.17 M, max-q 4.03 -> 3.18 M,
#                       three-stage 7.78 -> 6.43 M
#   step maxima         Brent's method from the step's parabola for the golden-section
#                       search: 8-19 samples a peak instead of 31 (3 on a parabola; the
#                       last few are golden-section steps in the quantities' ~1e-13
#                       noise near the peak); demo 3.17 -> 2.80 M,
#                       max-q 3.18 -> 2.79 M, three-stage 6.43 -> 6.10 M, sample 43.55 ->
#                       40.73 M
#   against cea5d13     demo 5.84 -> 2.80 M (0.48x), max-q 5.89 -> 2.79 M (0.47x),
#                       three-stage 11.13 -> 6.10 M (0.55x), sample 72.97 -> 40.73 M (0.56x)
# 2026-12-22, trajectory cost, branch s32a (from 80a5a8e), callgrind instructions per
# trajectory in an optimisation (run --workers 1, inside CaseProblem::evaluate), every
# result bit-identical (cli.golden unchanged; same trajectories: sample 95, demo 63,
# max-q 72, three-stage 116):
#   in an optimisation  sample 43.55 M -> 41.78 M, demo 3.99 -> 3.90 M, max-q 4.03 ->
#                       3.94 M, three-stage 7.79 -> 6.08 M; against cea5d13 (72.97, 5.84,
#                       5.89, 11.13 M): 0.57x, 0.67x, 0.67x, 0.55x
#   where it went       three-stage: its pointer design variables' rebuilt case no longer
#                       runs the schema (a value strictly inside its field's range keeps
#                       the nominal's verdict; anything else is validated in full) nor
#                       fills the defaults again, and reuses its documents (1.9 -> 0.37 M
#                       of a trajectory); every case: spline lookups two columns per SSE2
#                       operation, gravity and dR/dθ reuse |r|, cos θ and R(θ); sample:
#                       the moment balance's gimbal angles (4 atan2) only at printed points
#   what is left        RK4 cases: root location (~25 %), libm (sincos, atan2, asin, exp:
#                       ~20 %), the spline lookups and the atmosphere; three-stage: the
#                       consistency checks of each rebuilt case (0.21 M); sample: CVODE
#                       (~35 %) and the moment balance's decomposition (~24 %)
# 2026-12-22, s32a and s32b merged (main), quiet machine (load < 1, every engineer's work
# done), REPEATS=3:
#   per opt trajectory  sample 38.98 M (0.53x of cea5d13), demo 2.74 M (0.47x), max-q
#                       2.74 M (0.46x), three-stage 4.45 M (0.40x); simulate nominal
#                       sample 42.27 M, demo 5.62 M, max-q 5.62 M, three-stage 8.60 M
#   sample run          1 slot 0.55 s wall / 0.60 s CPU, 2 slots 0.40 s / 0.62 s (1.55)
#   study demo-36       1 slot 1.39 s / 2.33 s CPU (1.68 cores), 2 slots 1.32 s / 2.41 s
#                       (1.83): 1.05x; with 1 slot the outputs already fill the 2nd core
#   trajectories        default / 1e-7: sample 95 / 106, demo 63 / 72, max-q 72 / 72,
#                       three-stage 116 / 129
# then branch s33a: a step whose parabola peaks within 1e-9 of the running maximum is not
# searched (the sample's q alpha plateau at its limit): sample 38.98 M -> 32.81 M per
# optimisation trajectory (0.45x of cea5d13), the RK4 cases unchanged; every iterate
# the same (one golden's summary extremes moved by 6e-16 relative)
set -u
ragmop=${1:?usage: performance.sh RAGMOP SOURCE_DIR [REPEATS]}
src=${2:?usage: performance.sh RAGMOP SOURCE_DIR [REPEATS]}
repeats=${3:-3}
ragmop=$(cd "$(dirname "$ragmop")" && pwd)/$(basename "$ragmop")
[ -x /usr/bin/time ] || { echo "GNU time (/usr/bin/time) not found (Debian: time)" >&2; exit 2; }
command -v gnuplot >/dev/null || { echo "gnuplot not found (Debian: gnuplot-nox)" >&2; exit 2; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# A gnuplot that counts its starts, first on PATH.
mkdir -p "$work/bin"
real_gnuplot=$(command -v gnuplot)
cat >"$work/bin/gnuplot" <<EOF
#!/bin/sh
echo x >>"$work/gnuplot-starts"
exec "$real_gnuplot" "\$@"
EOF
chmod +x "$work/bin/gnuplot"

# timed OUT_PREFIX COMMAND...: the best of REPEATS runs; writes OUT_PREFIX.{wall,cpu,gp}.
timed() {
    local prefix=$1 best= t
    shift
    for _ in $(seq "$repeats"); do
        : >"$work/gnuplot-starts"
        PATH="$work/bin:$PATH" /usr/bin/time -f "%e %U %S" -o "$work/time" "$@" >/dev/null 2>"$work/stderr"
        local rc=$?
        if [ "$rc" -gt 1 ]; then echo "command failed ($rc): $*" >&2; cat "$work/stderr" >&2; exit 1; fi
        read -r wall user sys <"$work/time"
        if [ -z "$best" ] || python3 -c "import sys; sys.exit(0 if $wall < $best else 1)"; then
            best=$wall
            echo "$wall" >"$prefix.wall"
            python3 -c "print($user + $sys)" >"$prefix.cpu"
            wc -l <"$work/gnuplot-starts" >"$prefix.gp"
            [ -n "${keep_summary:-}" ] && cp "$keep_summary" "$prefix.summary.json"
        fi
    done
}

field() {  # field SUMMARY KEY: counters.KEY of a summary.json
    python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['counters'][sys.argv[2]])" "$1" "$2"
}

tight_copy() {  # tight_copy CASE OUT: the case with optimality_tolerance 1e-7
    python3 - "$1" "$2" <<'EOF'
import json, sys
doc = json.load(open(sys.argv[1]))
conv = doc["optimization"].setdefault("convergence", {})
conv["test"] = "first_order"
conv["optimality_tolerance"] = 1e-7
json.dump(doc, open(sys.argv[2], "w"), indent=1)
EOF
}

printf '%-32s %5s %2s %6s %7s %7s %8s %7s %8s\n' case tol w traj wall cpu cpu/wall opt us/traj
for name in shuttle-1972-sample two-stage-demo two-stage-demo-max-q three-stage-example; do
    case_file="$src/configs/cases/$name.json"
    for tol in default 1e-7; do
        input=$case_file
        if [ "$tol" = 1e-7 ]; then
            input="$work/$name-tight.json"  # the shipped cases name no other file
            tight_copy "$case_file" "$input"
        fi
        for w in 1 2; do
            out="$work/run-$name-$tol-$w"
            keep_summary="$out/summary.json" timed "$out" "$ragmop" run "$input" --workers "$w" --quiet --out "$out"
            s="$out.summary.json"
            traj=$(field "$s" trajectories)
            opt=$(field "$s" wall_time_s)
            wall=$(cat "$out.wall") cpu=$(cat "$out.cpu")
            us=$([ "$w" = 1 ] && python3 -c "print(f'{$opt / $traj * 1e6:.0f}')" || echo -)
            printf '%-32s %5s %2s %6s %7.3f %7.3f %8.2f %7.3f %8s\n' "$name" "$tol" "$w" "$traj" "$wall" "$cpu" \
                "$(python3 -c "print($cpu / $wall)")" "$opt" "$us"
        done
    done
done

echo
printf '%-10s %2s %7s %7s %8s %6s %8s\n' study w wall cpu cpu/wall traj gnuplots
for w in 1 2; do
    out="$work/study-$w"
    timed "$out" "$ragmop" study "$src/bench/studies/demo-36.json" --workers "$w" --out "$out" --force
    traj=$(python3 -c "import json; print(json.load(open('$out/study.json'))['counters']['trajectories'])")
    printf '%-10s %2s %7.3f %7.3f %8.2f %6s %8s\n' demo-36 "$w" "$(cat "$out.wall")" "$(cat "$out.cpu")" \
        "$(python3 -c "print($(cat "$out.cpu") / $(cat "$out.wall"))")" "$traj" "$(cat "$out.gp")"
done
echo "study speed-up, 2 slots over 1: $(python3 -c "print(f'{$(cat "$work/study-1.wall") / $(cat "$work/study-2.wall"):.2f}')")x"

# The cost of one trajectory independent of the machine's load: instructions executed
# inside TrajectoryEngine::fly for `ragmop simulate` (one flight of the nominal, its
# points recorded), counted by callgrind. Skipped without valgrind.
if command -v valgrind >/dev/null; then
    echo
    printf '%-32s %14s %14s\n' case simulate per-opt-traj
    for name in shuttle-1972-sample two-stage-demo two-stage-demo-max-q three-stage-example; do
        valgrind --tool=callgrind --callgrind-out-file="$work/cg.out" "--toggle-collect=ragmop::TrajectoryEngine::fly*" \
            "$ragmop" simulate "$src/configs/cases/$name.json" --out "$work/sim-$name" >/dev/null 2>"$work/cg.log"
        sim=$(sed -n 's/.*Collected : \([0-9]*\).*/\1/p' "$work/cg.log")
        valgrind --tool=callgrind --callgrind-out-file="$work/cg.out" "--toggle-collect=ragmop::CaseProblem::evaluate*" \
            "$ragmop" run "$src/configs/cases/$name.json" --workers 1 --quiet --out "$work/cg-run-$name" >/dev/null 2>"$work/cg.log"
        total=$(sed -n 's/.*Collected : \([0-9]*\).*/\1/p' "$work/cg.log")
        traj=$(field "$work/cg-run-$name/summary.json" trajectories)
        printf '%-32s %14s %14s\n' "$name" "$sim" "$((total / traj))"
    done
fi
