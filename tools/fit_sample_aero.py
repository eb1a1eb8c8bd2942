#!/usr/bin/env python3
"""Reconstruct the RAGMOP manual Sec. 9.5 sample-problem tables that the manual does not print.

Reads the printout extracts in tests/data/manual/*.csv (manual units: lb, lb/ft2, m, deg) and prints,
as JSON in the SI units of configs/schema/case-format.md:
  * booster aero tables (CA0, CN0, CNalpha, CYbeta vs Mach) by least squares on piecewise-linear
    (hat-function) Mach bases with a second-difference smoothing penalty,
  * SRM sea-level thrust per motor and cumulative weight overboard vs time,
  * the orbiter engine exit area and checks.
Standard library only (numpy is not available).  Usage: python3 tools/fit_sample_aero.py
See configs/cases/shuttle-1972-sample.md for the reasoning behind every assumption.
"""
import csv, json, math, os, sys

HERE = os.path.dirname(os.path.abspath(__file__))
DATA = os.path.join(HERE, '..', 'tests', 'data', 'manual')
LB = 0.45359237            # kg per lb (mass)
LBF = 4.4482216152605      # N per lbf
FT2 = 0.09290304           # m2 per ft2
PSF = 47.880258980         # Pa per lb/ft2
P_SL = 101325.0            # Pa, US 1962 sea level

# ---- assumptions (documented in the data note) ----
S_REF_M2 = 249.909         # 2690 ft2 (049 orbiter wing area) -- the manual does not print S
S_REF_FT2 = S_REF_M2 / FT2
BASE_FORCE_LB = 1000.0     # FAA at lift-off with Q = 0 (line 4204: .99935017+03)
SRM_AE_M2 = 11.0           # per motor, estimate (not printed)
N_SRM = 2
ORB_FLBS = 450.65002 * 3097.1928 / 3.0   # lbf per engine, vacuum
ORB_TORB_SL = 1109703.5                   # lbf, 3 engines at the pad (line 4204)
MACH_GRID = [0.0, 0.25, 0.5, 0.8, 0.97, 1.03, 1.1, 1.3, 1.6, 2.5, 3.8, 4.7, 6.0]


def rows(name):
    with open(os.path.join(DATA, name)) as f:
        lines = [l for l in f if not l.startswith('#')]
    out = []
    for r in csv.DictReader(lines):
        out.append({k: (float(v) if v not in ('', None) and k not in ('label', 'corr') else v)
                    for k, v in r.items()})
    return out


def solve(A, b):
    """Gaussian elimination with partial pivoting."""
    n = len(b)
    M = [row[:] + [b[i]] for i, row in enumerate(A)]
    for c in range(n):
        p = max(range(c, n), key=lambda r: abs(M[r][c]))
        M[c], M[p] = M[p], M[c]
        for r in range(c + 1, n):
            f = M[r][c] / M[c][c]
            for k in range(c, n + 1):
                M[r][k] -= f * M[c][k]
    x = [0.0] * n
    for r in range(n - 1, -1, -1):
        x[r] = (M[r][n] - sum(M[r][k] * x[k] for k in range(r + 1, n))) / M[r][r]
    return x


def hat(m, grid):
    w = [0.0] * len(grid)
    if m <= grid[0]:
        w[0] = 1.0; return w
    if m >= grid[-1]:
        w[-1] = 1.0; return w
    for j in range(len(grid) - 1):
        if grid[j] <= m <= grid[j + 1]:
            t = (m - grid[j]) / (grid[j + 1] - grid[j])
            w[j] = 1 - t; w[j + 1] = t
            return w


def lsq(design, y, nblocks, smooth):
    """min |D x - y|^2 + smooth * sum over blocks of |first differences / dMach|^2 (non-uniform grid).
    A first-difference (not second-difference) penalty is used: it cannot ring across the sharp
    transonic drag rise, and it fills Mach ranges without data by linear interpolation."""
    n = len(design[0])
    A = [[0.0] * n for _ in range(n)]
    b = [0.0] * n
    for d, yy in zip(design, y):
        for i in range(n):
            if d[i] == 0.0: continue
            b[i] += d[i] * yy
            for j in range(n):
                A[i][j] += d[i] * d[j]
    g = MACH_GRID; ng = len(g)
    for blk in range(nblocks):
        lam = smooth[blk]
        for k in range(1, ng):
            h0 = g[k] - g[k - 1]
            c = {blk * ng + k - 1: -1 / h0, blk * ng + k: 1 / h0}
            for i, ci in c.items():
                for j, cj in c.items():
                    A[i][j] += lam * ci * cj
    for i in range(n):
        A[i][i] += 1e-9
    return solve(A, b)


def main():
    conv = rows('shuttle-1972-converged-blocks.csv')
    tab = rows('shuttle-1972-boptbl-aero.csv')
    aero = [r for r in conv if r.get('use_aero') == 1.0] + [r for r in tab if r.get('use_aero') == 1.0]
    ng = len(MACH_GRID)
    report = {}

    # ---- axial: CA*S = (FAA - base)/Q ; CA_alpha not separable from the data -> 0 ----
    D, y = [], []
    for r in aero:
        if isinstance(r.get('faa_lb'), float) and r['q_psf'] > 5.0:
            D.append(hat(r['mach'], MACH_GRID)); y.append((r['faa_lb'] - BASE_FORCE_LB) / r['q_psf'] / S_REF_FT2)
    ca0 = lsq(D, y, 1, [1e-4])
    res = [yy - sum(a * b for a, b in zip(d, ca0)) for d, yy in zip(D, y)]
    report['ca_rms'] = math.sqrt(sum(e * e for e in res) / len(res))

    # ---- normal: FAN/(Q S) = CN0(M) + CNalpha(M)*alpha ----
    D, y = [], []
    for r in aero:
        if isinstance(r.get('fan_lb'), float) and r['q_psf'] > 0.5:
            h = hat(r['mach'], MACH_GRID)
            D.append(h + [hh * r['alpha_deg'] for hh in h]); y.append(r['fan_lb'] / r['q_psf'] / S_REF_FT2)
    cn = lsq(D, y, 2, [1e-4, 1e-5])
    cn0, cna = cn[:ng], cn[ng:]
    res = [yy - sum(a * b for a, b in zip(d, cn)) for d, yy in zip(D, y)]
    report['cn_rms'] = math.sqrt(sum(e * e for e in res) / len(res))
    report['cn_max_abs_residual'] = max(abs(e) for e in res)

    # ---- side force: FAS/(Q S) = CYbeta(M)*beta ----
    D, y = [], []
    for r in aero:
        if isinstance(r.get('fas_lb'), float) and isinstance(r.get('beta_deg'), float) and r['beta_deg'] > 1e-3 and r['q_psf'] > 20:
            h = hat(r['mach'], MACH_GRID)
            D.append([hh * r['beta_deg'] for hh in h]); y.append(r['fas_lb'] / r['q_psf'] / S_REF_FT2)
    cyb = lsq(D, y, 1, [1e-5])

    # ---- SRM: TSRM = N*(T_SL + AE*(P_SL - P_am));  P_am/P_SL from the orbiter back-pressure loss ----
    orb_loss_sl = 3 * ORB_FLBS - ORB_TORB_SL           # lbf, 3 engines at P_SL
    ae_orb = orb_loss_sl / 3 * LBF / P_SL                 # m2 per engine
    srm_t, srm_f, srm_w = [], [], []
    for r in conv:
        if not isinstance(r.get('tsrm_lb'), float) or r['label'] == 'SEPARATION' or r['time_s'] > 140:
            continue
        p_ratio = max(0.0, (3 * ORB_FLBS - r['torb_lb']) / orb_loss_sl)
        t_sl = r['tsrm_lb'] * LBF / N_SRM - SRM_AE_M2 * P_SL * (1 - p_ratio)
        if srm_t and abs(r['time_s'] - srm_t[-1]) < 0.05:
            continue
        srm_t.append(r['time_s']); srm_f.append(round(t_sl, 1)); srm_w.append(round(r['dwsrm_lb'] * LB, 2))
    # the motor burns out at separation in the reconstruction: the table ends at 139.87407 s.
    out = {
        'reference_area_m2': S_REF_M2,
        'mach': MACH_GRID,
        'ca0': [round(v, 4) for v in ca0],
        'cn0': [round(v, 4) for v in cn0],
        'cn_alpha_per_deg': [round(v, 5) for v in cna],
        'cy_beta_per_deg': [round(v, 5) for v in cyb],
        'srm_time_s': srm_t, 'srm_thrust_sl_N_per_motor': srm_f, 'srm_mass_overboard_kg': srm_w,
        'orbiter_exit_area_m2_per_engine': round(ae_orb, 4),
        'orbiter_thrust_vac_N_per_engine': round(ORB_FLBS * LBF, 1),
        'orbiter_mass_flow_kg_s_per_engine': round(3097.1928 / 3 * LB, 4),
        'fit_report': report,
    }
    json.dump(out, sys.stdout, indent=1)
    print()


if __name__ == '__main__':
    main()
