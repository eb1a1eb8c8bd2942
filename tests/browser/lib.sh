# Shared by the browser tests (sourced, not a test itself): the skip rules, the scratch
# folder and failure count, headless Chromium, and the console and screenshot checks.
# Chromium is $CHROMIUM, default /usr/bin/chromium. Sets work, fail, browse, check_console,
# check_screenshot and finish for the sourcing script.

chromium=${CHROMIUM:-/usr/bin/chromium}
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

browse() {  # browse OUTPUT_STDOUT OUTPUT_STDERR ARGS...
    local out=$1 err=$2
    shift 2
    timeout 120 "$chromium" --headless --no-sandbox --disable-gpu --disable-quic --no-first-run \
        --disable-background-networking --disable-component-update --disable-sync --disable-dev-shm-usage \
        --user-data-dir="$(mktemp -d -p "$work")" --enable-logging=stderr --v=0 "$@" >"$out" 2>"$err"
}

check_console() {  # check_console CHROMIUM_STDERR: no console messages, no failed loads
    if grep -E 'CONSOLE|Uncaught|console\(' "$1" | grep -qv 'source: chrome'; then
        fail "console messages: $(grep -E 'CONSOLE|Uncaught' "$1" | head -5)"
    fi
    if grep -E 'ERR_FILE_NOT_FOUND|net::ERR' "$1" | grep -q .; then
        fail "failed loads: $(grep -E 'net::ERR' "$1" | head -3)"
    fi
}

check_screenshot() {  # check_screenshot URL WIDTH HEIGHT: a screenshot that is not blank
    browse "$work/shot.out" "$work/shot.err" --screenshot="$work/shot.png" --window-size="$2,$3" "$1" \
        || fail "chromium --screenshot exited $?: $(tail -5 "$work/shot.err")"
    if [ -s "$work/shot.png" ]; then
        python3 "$(dirname "${BASH_SOURCE[0]}")/screenshot_check.py" "$work/shot.png" "$2" "$3" \
            || fail "screenshot check failed"
    else
        fail "no screenshot written: $(tail -5 "$work/shot.err")"
    fi
}

finish() {  # finish SUCCESS_MESSAGE: the exit status of the test
    if [ "$failures" -gt 0 ]; then
        echo "$failures failure(s)" >&2
        exit 1
    fi
    echo "$1"
}
