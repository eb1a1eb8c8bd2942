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
    python3 - "$work/shot.png" <<'PY' || fail "screenshot check: $(cat "$work/shot.check" 2>/dev/null)"
import struct, sys, zlib
data = open(sys.argv[1], "rb").read()
assert data[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG"
pos, idat, width, height, ctype = 8, b"", 0, 0, 0
while pos < len(data):
    length, kind = struct.unpack(">I4s", data[pos:pos + 8])
    body = data[pos + 8:pos + 8 + length]
    if kind == b"IHDR":
        width, height, depth, ctype = struct.unpack(">IIBB", body[:10])
        assert depth == 8, f"bit depth {depth}"
    elif kind == b"IDAT":
        idat += body
    pos += 12 + length
channels = {2: 3, 6: 4, 0: 1, 4: 2}[ctype]
raw = zlib.decompress(idat)
stride = width * channels
colours = set()
prev = bytearray(stride)
for y in range(height):                      # undo the PNG row filters
    f = raw[y * (stride + 1)]
    row = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
    for i in range(stride):
        a = row[i - channels] if i >= channels else 0
        b = prev[i]
        c = prev[i - channels] if i >= channels else 0
        if f == 1: row[i] = (row[i] + a) & 255
        elif f == 2: row[i] = (row[i] + b) & 255
        elif f == 3: row[i] = (row[i] + ((a + b) >> 1)) & 255
        elif f == 4:
            p = a + b - c
            pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
            row[i] = (row[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
    if y % 7 == 0:
        for x in range(0, stride, channels * 3):
            colours.add(bytes(row[x:x + 3]))
    prev = row
print(f"screenshot {width}x{height}, {len(colours)} sampled colours")
assert width == 1200 and height == 3000, f"size {width}x{height}"
assert len(colours) > 20, f"only {len(colours)} colours: blank page?"
PY
else
    fail "no screenshot written: $(tail -5 "$work/shot.err")"
fi

if [ "$failures" -gt 0 ]; then
    echo "$failures failure(s)" >&2
    exit 1
fi
echo "browser/report.sh: $svgs plots rendered, no console errors, screenshot not blank"
