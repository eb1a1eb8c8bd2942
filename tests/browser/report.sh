#!/usr/bin/env bash
# Opens a run's report.html (issue 7) in headless Chromium from the file system and
# checks that it renders: every plot present (<svg> elements in the dumped DOM), no
# console errors, and a screenshot that is not a single colour. Skips (exit 77, CTest
# SKIP_RETURN_CODE) when /usr/bin/chromium or gnuplot is missing; docker/install-deps.sh
# installs both.
# Usage: bash report.sh PATH_TO_ragmop SOURCE_DIR
set -u

ragmop=${1:?usage: report.sh PATH_TO_ragmop SOURCE_DIR}
source_dir=${2:?usage: report.sh PATH_TO_ragmop SOURCE_DIR}
chromium=${CHROMIUM:-/usr/bin/chromium}
expected_plots=13   # 11 trajectory plots + 2 convergence plots

if [ ! -x "$chromium" ]; then
    echo "SKIP: $chromium not found; install Debian's chromium package (docker/install-deps.sh does)"
    exit 77
fi
if ! command -v gnuplot >/dev/null; then
    echo "SKIP: gnuplot not found; install gnuplot-nox (docker/install-deps.sh does)"
    exit 77
fi

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failures=0
fail() {
    echo "FAIL: $*" >&2
    failures=$((failures + 1))
}

"$ragmop" run "$source_dir/configs/cases/shuttle-1972-sample.json" --out "$work/r" --quiet >"$work/run.out" 2>&1 \
    || { echo "FAIL: run of the sample failed: $(tail -3 "$work/run.out")" >&2; exit 1; }
"$ragmop" report "$work/r" >/dev/null 2>"$work/report.err" \
    || { echo "FAIL: ragmop report: $(cat "$work/report.err")" >&2; exit 1; }
url="file://$work/r/report.html"

browse() {  # browse OUTPUT_STDOUT OUTPUT_STDERR ARGS...
    local out=$1 err=$2
    shift 2
    timeout 120 "$chromium" --headless --no-sandbox --disable-gpu --disable-quic --no-first-run \
        --disable-background-networking --disable-component-update --disable-sync --disable-dev-shm-usage \
        --user-data-dir="$(mktemp -d -p "$work")" --enable-logging=stderr --v=0 "$@" >"$out" 2>"$err"
}

# --- the DOM: every plot present, no console errors ---------------------------------------
browse "$work/dom.html" "$work/dom.err" --dump-dom "$url" || fail "chromium --dump-dom exited $?: $(tail -5 "$work/dom.err")"
svgs=$(grep -o '<svg' "$work/dom.html" | wc -l)
[ "$svgs" -eq "$expected_plots" ] || fail "dumped DOM has $svgs <svg> elements, expected $expected_plots"
grep -q 'Convergence history' "$work/dom.html" || fail "dumped DOM has no convergence history"
if grep -E 'CONSOLE|Uncaught|console\(' "$work/dom.err" | grep -qv 'source: chrome'; then
    fail "console messages: $(grep -E 'CONSOLE|Uncaught' "$work/dom.err" | head -5)"
fi
if grep -E 'ERR_FILE_NOT_FOUND|net::ERR' "$work/dom.err" | grep -q .; then
    fail "failed loads: $(grep -E 'net::ERR' "$work/dom.err" | head -3)"
fi

# --- the screenshot: not blank -------------------------------------------------------------
browse "$work/shot.out" "$work/shot.err" --screenshot="$work/shot.png" --window-size=1200,3000 "$url" \
    || fail "chromium --screenshot exited $?: $(tail -5 "$work/shot.err")"
if [ -s "$work/shot.png" ]; then
    python3 "$(dirname "$0")/screenshot_check.py" "$work/shot.png" 1200 3000 || fail "screenshot check failed"
else
    fail "no screenshot written: $(tail -5 "$work/shot.err")"
fi

if [ "$failures" -gt 0 ]; then
    echo "$failures failure(s)" >&2
    exit 1
fi
echo "browser/report.sh: $svgs plots rendered, no console errors, screenshot not blank"
