#!/usr/bin/env bash
# The numbers of report.html against summary.json (issue: every number in the report
# right): the method the run used, each thrust event's duration as flown, the launch as
# the input gave it, only the optimised parameters, and the optimality block's measure,
# multipliers and trade factors. On the three-stage example (under a second) and the
# two-stage demo with the azimuth optimised (a few seconds).
# Usage: bash report_facts.sh PATH_TO_ragmop SOURCE_DIR
set -u

ragmop=${1:?usage: report_facts.sh PATH_TO_ragmop SOURCE_DIR}
source_dir=${2:?usage: report_facts.sh PATH_TO_ragmop SOURCE_DIR}
. "$(dirname "${BASH_SOURCE[0]}")/lib/test_lib.sh"

"$ragmop" run "$source_dir/configs/cases/three-stage-example.json" --out "$work/three" --quiet --workers 1 \
    >"$work/run.out" 2>&1 || fail "run of the three-stage example failed: $(tail -3 "$work/run.out")"

python3 - "$work/three" <<'PY' || fail "three-stage report: see above"
import json, re, sys, html
d = sys.argv[1]
s = json.load(open(d + "/summary.json"))
h = open(d + "/report.html").read()
bad = 0
def table(id):
    m = re.search(r'<table[^>]*id="%s".*?</table>' % id, h, re.S)
    if not m: return None
    rows = re.findall(r"<tr>(.*?)</tr>", m.group(0), re.S)
    return [[html.unescape(re.sub("<[^>]+>", "", c)).strip() for c in re.findall(r"<t[hd]>(.*?)</t[hd]>", r, re.S)] for r in rows]
def check(ok, msg):
    global bad
    if not ok:
        print("FAIL:", msg, file=sys.stderr); bad += 1
# The method of summary.json (the default, sqp), not "gradient_projection".
m = re.search(r"<caption>Optimisation</caption><tr><th>method</th><td>([^<]*)</td>", h)
check(m and m.group(1) == s["optimality"]["method"] == "sqp", "Optimisation table method %s, summary %s" % (m and m.group(1), s["optimality"]["method"]))
# Durations as flown: from the first event of thrust event k to the first of k+1 (the
# last to injection), to the ms the table prints.
ev = s["events"]
starts = {}
for e in ev: starts.setdefault(e["thrust_event"], e["time_s"])
ks = sorted(starts)
want = [(starts[ks[i + 1]] if i + 1 < len(ks) else ev[-1]["time_s"]) - starts[k] for i, k in enumerate(ks)]
t = table("thrust-events")
check(t is not None and len(t) == len(want) + 1, "thrust-events table: %s" % t)
if t:
    got = [float(r[1]) for r in t[1:]]
    check(all(abs(g - w) <= 0.0005 for g, w in zip(got, want)), "durations as flown %s, summary events give %s" % (got, want))
    # The three-stage example's fuel-ended events 2 and 3 (input duration_s 0) flew 30.2 s and 354.1 s.
    check(got[1] > 30 and got[2] > 350, "fuel-ended events as flown: %s" % got)
# Parameters: the optimised ones only (summary.json lists every KDB value).
p = table("parameters")
names = [r[0] for r in p[1:]] if p else []
check(names == [q["name"] for q in s["parameters"] if q["optimized"]], "Parameters table lists %s" % names)
check("CYOTBL(1)" not in names and "TAUT(2)" not in names, "Parameters table lists a parameter that is not optimised")
# Optimality and multipliers (4 significant digits of summary.json's).
o = table("optimality")
measure = [r[1] for r in o if r[0] == "first-order measure"] if o else []
check(measure and abs(float(measure[0]) - s["optimality"]["measure"]) <= 5e-4 * s["optimality"]["measure"], "optimality measure %s" % measure)
mt = table("multipliers")
check(mt is not None and len(mt) == len(s["constraints"]) + 1, "multipliers table %s" % mt)
if mt:
    for row, c, m in zip(mt[1:], s["constraints"], s["optimality"]["multipliers"]):
        check(row[0] == c["name"] and abs(float(row[2]) - m["value"]) <= 5e-4 * abs(m["value"]) and
              abs(float(row[3]) - c["trade_factor"]["value"]) <= 5e-4 * abs(c["trade_factor"]["value"]), "multiplier row %s" % row)
# Targets to the digits of their values: the radius target 6563165.0 m, not "6.56316e+06".
m = re.search(r"<caption>Constraints</caption>.*?<tr><th>radius</th><td>terminal</td><td>([^<]*)</td><td>([^<]*)</td>", h, re.S)
check(m and m.group(2) == "6563165.0" and re.fullmatch(r"\d+\.\d", m.group(1)), "radius value/target cells %s" % (m and m.groups(),))
sys.exit(1 if bad else 0)
PY

# The launch under "Input" is the input's: the demo with the azimuth optimised reports
# 90 deg there and the optimised azimuth beside it.
python3 - "$source_dir/configs/cases/two-stage-demo.json" "$work/az.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
d["optimization"]["parameters"].append("AZ")
json.dump(d, open(sys.argv[2], "w"))
PY
"$ragmop" run "$work/az.json" --out "$work/az" --quiet >"$work/az.out" 2>&1 || fail "demo with AZ: $(tail -3 "$work/az.out")"
python3 - "$work/az" <<'PY' || fail "launch input table: see above"
import json, re, sys
s = json.load(open(sys.argv[1] + "/summary.json"))
h = open(sys.argv[1] + "/report.html").read()
az = [p["value"] for p in s["parameters"] if p["name"] == "AZ"][0]
m = re.search(r'id="input-launch".*?<th>azimuth_deg</th><td>([^<]*)</td><td>([^<]*)</td>', h, re.S)
if not m or m.group(1) != "90.0000" or m.group(2) != "optimised: %.4f" % az or abs(az - 90) < 1e-4:
    print("FAIL: Launch (input) azimuth row %s, optimised AZ %r" % (m and m.groups(), az), file=sys.stderr)
    sys.exit(1)
PY

[ "$failures" -eq 0 ] || exit 1
echo "report_facts: ok"
