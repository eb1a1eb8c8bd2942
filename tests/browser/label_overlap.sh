#!/usr/bin/env bash
# No plot of report.html has a label over another one (the right-axis label into the
# event legend, tick labels into the key): Chromium lays the page out, a script measures
# every <text> box of every inline SVG (getBoundingClientRect) and lists the pairs of one
# plot that overlap by 3 px or more both across and along (a box holds the font's line
# gap, so boxes of labels set edge to edge share a pixel or two); the list must be empty. On the three-stage
# example (under a second to run) and the §9.5 sample. Skips (exit 77) without Chromium
# or gnuplot.
# Usage: bash label_overlap.sh PATH_TO_ragmop SOURCE_DIR
set -u

ragmop=${1:?usage: label_overlap.sh PATH_TO_ragmop SOURCE_DIR}
source_dir=${2:?usage: label_overlap.sh PATH_TO_ragmop SOURCE_DIR}

# shellcheck source=lib.sh
source "$(dirname "$0")/lib.sh"

measure='<script>
addEventListener("load", () => {
  const out = [];
  document.querySelectorAll("figure svg").forEach((svg, i) => {
    const title = "plot " + (i + 1);
    const boxes = [...svg.querySelectorAll("text")]
      .filter(t => t.textContent.trim() !== "")
      .map(t => ({t: t.textContent.trim(), r: t.getBoundingClientRect()}))
      .filter(b => b.r.width > 0 && b.r.height > 0);
    for (let a = 0; a < boxes.length; ++a)
      for (let b = a + 1; b < boxes.length; ++b) {
        const p = boxes[a].r, q = boxes[b].r;
        const w = Math.min(p.right, q.right) - Math.max(p.left, q.left);
        const h = Math.min(p.bottom, q.bottom) - Math.max(p.top, q.top);
        if (w >= 3 && h >= 3) out.push(title + ": \"" + boxes[a].t + "\" over \"" + boxes[b].t + "\" (" + Math.round(w) + " x " + Math.round(h) + " px)");
      }
  });
  const pre = document.createElement("pre");
  pre.id = "overlaps";
  pre.textContent = JSON.stringify(out);
  document.body.appendChild(pre);
});
</script>'

check_case() {  # NAME CASE
    "$ragmop" run "$2" --out "$work/$1" --quiet >"$work/$1.out" 2>&1 \
        || { fail "$1: run failed: $(tail -3 "$work/$1.out")"; return; }
    python3 - "$work/$1/report.html" "$work/$1/measured.html" "$measure" <<'PY'
import sys
html = open(sys.argv[1]).read()
open(sys.argv[2], "w").write(html.replace("</body>", sys.argv[3] + "</body>"))
PY
    browse "$work/$1.dom" "$work/$1.err" --window-size=1200,900 --virtual-time-budget=5000 --dump-dom \
        "file://$work/$1/measured.html" || { fail "$1: chromium exited $?"; return; }
    python3 - "$work/$1.dom" "$1" <<'PY' || fail "$1: labels overlap (above)"
import html, json, re, sys
m = re.search(r'<pre id="overlaps">(.*?)</pre>', open(sys.argv[1]).read(), re.S)
if not m:
    print("FAIL: %s: the measuring script did not run" % sys.argv[2], file=sys.stderr); sys.exit(1)
overlaps = json.loads(html.unescape(m.group(1)))
for o in overlaps: print("FAIL: %s: %s" % (sys.argv[2], o), file=sys.stderr)
sys.exit(1 if overlaps else 0)
PY
}

check_case three "$source_dir/configs/cases/three-stage-example.json"
check_case sample "$source_dir/configs/cases/shuttle-1972-sample.json"

finish "browser/label_overlap.sh: no label of any plot over another"
