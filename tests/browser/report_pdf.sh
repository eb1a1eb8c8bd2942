#!/usr/bin/env bash
# `ragmop report DIR --pdf`: DIR/report.pdf through headless Chromium's print-to-PDF, one
# page at least per report section (the print stylesheet breaks the page before each
# h2); without a browser, exit 1 naming it, report.html still written. On the
# three-stage example (under a second to run). Skips (exit 77) without Chromium.
# Usage: bash report_pdf.sh PATH_TO_ragmop SOURCE_DIR
set -u

ragmop=${1:?usage: report_pdf.sh PATH_TO_ragmop SOURCE_DIR}
source_dir=${2:?usage: report_pdf.sh PATH_TO_ragmop SOURCE_DIR}

# shellcheck source=lib.sh
source "$(dirname "$0")/lib.sh"

"$ragmop" run "$source_dir/configs/cases/three-stage-example.json" --out "$work/r" --quiet >"$work/run.out" 2>&1 \
    || { echo "FAIL: run failed: $(tail -3 "$work/run.out")" >&2; exit 1; }
CHROMIUM="$chromium" timeout 180 "$ragmop" report "$work/r" --pdf >"$work/out" 2>"$work/err"
rc=$?
[ "$rc" -eq 0 ] || fail "report --pdf: exit $rc: $(cat "$work/err")"
grep -qx "$work/r/report.pdf" "$work/out" || fail "report --pdf does not name report.pdf: $(cat "$work/out")"
python3 - "$work/r/report.pdf" "$work/r/report.html" <<'PY' || fail "report.pdf: see above"
import re, sys
pdf = open(sys.argv[1], "rb").read()
sections = open(sys.argv[2]).read().count("<h2>")
pages = len(re.findall(rb"/Type\s*/Page[^s]", pdf))
if not pdf.startswith(b"%PDF-") or pages < sections:
    print("FAIL: report.pdf: %d pages for %d sections (%r)" % (pages, sections, pdf[:8]), file=sys.stderr)
    sys.exit(1)
PY

CHROMIUM=/nonexistent/chromium "$ragmop" report "$work/r" --pdf >/dev/null 2>"$work/none.err"
rc=$?
[ "$rc" -eq 1 ] || fail "report --pdf without a browser: exit $rc, expected 1"
grep -q "^ragmop report: --pdf: cannot start '/nonexistent/chromium'" "$work/none.err" ||
    fail "report --pdf without a browser: $(cat "$work/none.err")"
[ -s "$work/r/report.html" ] || fail "report --pdf without a browser left no report.html"

finish "browser/report_pdf.sh: report.pdf printed, a missing browser said"
