#!/usr/bin/env bash
# tests/sanitize.sh [BUILD-DIR] [service]: builds the programs and the test binary with
# AddressSanitizer (with LeakSanitizer) and UndefinedBehaviorSanitizer in BUILD-DIR
# (default build-asan, a folder of its own: the normal build/ is untouched) and runs
# the unit, integration and CLI tests under them. Any report aborts the program
# (-fno-sanitize-recover=all), so a test cannot pass over one.
#   service: also builds ragmop_service_tests and runs the service tests (label
#      service; real coordinator and worker processes on loopback DDS), one at a time.
# Not run here: container (podman), python (the module would need libasan preloaded
# into python3) and browser (the time is headless Chromium's, the report it renders is
# written by the CLI tests' ragmop already).
# Prints the build and test times. Exit status: ctest's (0 = every test passed).
set -euo pipefail
src=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-build-asan}
mode=${2:-}
jobs=$(nproc)
launcher=()
if command -v ccache >/dev/null; then
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
fi
cmake -S "$src" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DRAGMOP_SANITIZE=address,undefined \
  -DRAGMOP_BUILD_BENCH=OFF -DRAGMOP_BUILD_PYTHON=OFF "${launcher[@]}"
targets=(ragmop ragmop-coordinator ragmop-worker ragmop_tests)
[ "$mode" = service ] && targets+=(ragmop_service_tests ragmop_service_scale_tests)
start=$(date +%s)
cmake --build "$build" -j"$jobs" --target "${targets[@]}"
built=$(( $(date +%s) - start ))
# detect_leaks: LeakSanitizer at exit (the default on x86-64 Linux; said so it stays on);
# print_stacktrace: where an undefined-behaviour report came from.
# alloc_dealloc_mismatch=0: valijson's CustomAllocator (Debian's valijson headers, used
# by the case and study schema checks) allocates with nothrow operator new and frees
# through a pointer to operator delete, which ASan in ragmop_tests sees as free() and
# reports as a mismatch in every test that validates a case; ASan's suppression file
# cannot silence that report, so the check is off (use-after-free, overflows and leaks
# are still caught).
export ASAN_OPTIONS="detect_leaks=1:alloc_dealloc_mismatch=0${ASAN_OPTIONS:+:$ASAN_OPTIONS}"
export UBSAN_OPTIONS="print_stacktrace=1${UBSAN_OPTIONS:+:$UBSAN_OPTIONS}"
start=$(date +%s)
status=0
ctest --test-dir "$build" -LE 'service|container|python|browser' --output-on-failure -j"$jobs" || status=$?
if [ "$mode" = service ]; then
  # One at a time: the processes' start-up under ASan is slow enough that the tests'
  # own deadlines are the machine's load beside each other.
  ctest --test-dir "$build" -L service --output-on-failure -j1 || status=$?
fi
tested=$(( $(date +%s) - start ))
echo "sanitize: build ${built} s, tests ${tested} s (load: $(cut -d' ' -f1-3 /proc/loadavg)), exit ${status}"
exit $status
