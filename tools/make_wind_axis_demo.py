#!/usr/bin/env python3
"""Write configs/cases/two-stage-demo-wind-axis.json from configs/cases/two-stage-demo.json.

The demo's stage-1 body-axis tables (CA = CA0 + CAalpha*alpha, CN = CN0 + CNalpha*alpha against Mach)
become wind-axis CD(M, alpha), CL(M, alpha) tables (issue 13 item 4) with the conversion
    CD = CA cos(alpha) + CN sin(alpha),   CL = CN cos(alpha) - CA sin(alpha)
at alpha = -20..20 deg in 1 deg steps; the side force, moment coefficients and everything else stay as
they are. TAUT(2) is bounded by the stage-2 tank (25 t at 73.8925 kg/s lasts 338.33 s; bound 338.3 s),
as in the max-q demo. Standard library only.  Usage: python3 tools/make_wind_axis_demo.py
"""
import json, math, os, re

HERE = os.path.dirname(os.path.abspath(__file__))
CASES = os.path.join(HERE, '..', 'configs', 'cases')
ALPHA_DEG = [float(a) for a in range(-20, 21)]  # the demo flies |alpha| up to ~18 deg (at low q)


def main():
    with open(os.path.join(CASES, 'two-stage-demo.json')) as f:
        d = json.load(f)
    a = d['stages'][0]['aero']
    n = len(a['mach'])
    col = lambda k: a.get(k, [0.0] * n)
    ca0, caa, cn0, cna = col('ca0'), col('ca_alpha_per_deg'), col('cn0'), col('cn_alpha_per_deg')
    cd, cl = [], []
    for i in range(n):
        cd_row, cl_row = [], []
        for ad in ALPHA_DEG:
            ca = ca0[i] + caa[i] * ad
            cn = cn0[i] + cna[i] * ad
            r = math.radians(ad)
            cd_row.append(round(ca * math.cos(r) + cn * math.sin(r), 12) + 0.0)
            cl_row.append(round(cn * math.cos(r) - ca * math.sin(r), 12) + 0.0)
        cd.append(cd_row)
        cl.append(cl_row)
    for k in ('ca0', 'ca_alpha_per_deg', 'cn0', 'cn_alpha_per_deg'):
        a.pop(k, None)
    a['wind_axis'] = {'alpha_deg': ALPHA_DEG, 'cd': cd, 'cl': cl}
    d['name'] = 'two-stage-demo-wind-axis'
    d['description'] = (
        'The two-stage demo (configs/cases/two-stage-demo.json: same vehicle, orbit, constraints and '
        'optimised parameters) with its stage-1 aerodynamics given in wind axes (issue 13): drag and lift '
        'coefficients CD(M, alpha), CL(M, alpha) on the demo Mach grid and alpha = -20..20 deg in 1 deg steps, '
        'converted from the demo body-axis CA/CN tables with CD = CA cos(alpha) + CN sin(alpha), '
        'CL = CN cos(alpha) - CA sin(alpha) (tools/make_wind_axis_demo.py), so the forces are those of the '
        'demo up to the linear interpolation in alpha. TAUT(2) is bounded by the 25 t stage-2 tank '
        '(338.3 s at 73.8925 kg/s, as in the max-q demo). Method: the default.')
    d['optimization']['bounds'] = {'TAUT(2)': {'upper': 338.3}}
    out = os.path.join(CASES, 'two-stage-demo-wind-axis.json')
    text = json.dumps(d, indent=2)
    # One line per numeric array (a table row), as a person would write it.
    text = re.sub(r'\[\s*([-+0-9.eE,\s]+?)\s*\]', lambda m: '[' + ', '.join(m.group(1).split()).replace(',,', ',') + ']', text)
    with open(out, 'w') as f:
        f.write(text + '\n')
    print('wrote', os.path.normpath(out))


if __name__ == '__main__':
    main()
