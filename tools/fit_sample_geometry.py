#!/usr/bin/env python3
"""Reconstruct the moment-balance geometry of the RAGMOP manual Sec. 9.5 sample problem.

The namelist page holding TBDWT/TXCG/TZCG, SRXGP/SRYGP/SRZGP, SRXCGF/SRZCGF, CM0/CMALP/CLBETA/CNBETA
is lost.  This script derives them from the printed blocks (Fig. 9-24 nominal, Fig. 9-27 converged,
/work/shared/spec/ragmop-manual.md line numbers in BLOCKS) and the surviving XGP/YGP/ZGP, XREF/ZREF, XLEN.

Derivation (see configs/cases/shuttle-1972-sample.md, section 11):
 1. SRM thrust direction (fixed in the body): LACC = (TORB cos DELPC + c_y TSRM - FAA)/W gives the axial
    cosine c_y = 0.970629 at every legible block; the lift-off CHIP (-2.3273 deg, thrust resultant vertical)
    gives the x' component.  The z' (inboard) component follows from |u| = 1.
 2. c.g.: GIMAN fixes the direction pair->c.g.; the distance r follows from the printed residual PIT M,
    which is exactly what RAGMOP leaves when it divides the balancing moment by |DY| instead of
    sqrt(DX^2+DY^2):  PIT M = -T_liq sin(DELPC-GIMAN) r (1 - cos GIMAN).
 3. SRM line: the lift-off balance M_SRM = T_liq |DY| tan(DELPC-GIMAN) places the SRM thrust line relative
    to the c.g.; it passes through (XREF, ZREF) within 5 mm, so the aim point is taken there.
 4. CM0(M), CMalpha: remaining pitch moment (DELPC balance minus SRM and force moments) / (q S l).
 5. CNbeta: yaw balance from DELYC (CLbeta kept, it cannot be separated from CNbeta).

Usage: python3 tools/fit_sample_geometry.py            (print the fit)
       python3 tools/fit_sample_geometry.py --write    (also update only the geometry keys of the case JSON)
       python3 tools/fit_sample_geometry.py --check    (run build-fit/bin/ragmop and compare with the prints)
Standard library only.
"""
import csv, json, math, os, subprocess, sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.join(HERE, '..')
CASE = os.path.join(ROOT, 'configs', 'cases', 'shuttle-1972-sample.json')
LB = 0.45359237
LBF = 4.4482216152605
PSF = 47.880258980
S = 249.909                     # m2, as in the aero fit (arbitrary, see note section 5)
L = 21.2744                     # XLEN (line 4175)
XREF, ZREF = -26.3398, -11.7348  # lines 4176, 4195
W0 = 5505000.0                  # lb
BASE_LB = -1000.0               # base force (acts aft), FAA = CA q S - F_base
CY_BETA_S = None                # side force taken from the printed FAS
CL_BETA = -0.0161               # per deg, kept from the previous estimate (not separable)
D = math.radians

# Engine pair (section 3.2.6.2): mean x', y'; z' = sum of positive z' / (n/2).  Body x' = input z, y' = input x.
ENG = [(-47.9557, 0.0, -19.5077), (-47.9552, -1.3462, -16.8402), (-47.9552, 1.3462, -16.8402)]
PY = sum(e[0] for e in ENG) / 3.0
PX = sum(e[2] for e in ENG) / 3.0
PZ = sum(e[1] for e in ENG if e[1] > 0) / 1.5

# Printed blocks.  case C = converged (Fig. 9-27), N = nominal (Fig. 9-24).  OCR repairs in 'corr'.
F = ['t', 'case', 'line', 'mach', 'q', 'alpha', 'beta', 'delpc', 'delyc', 'giman', 'pitm', 'torb', 'tsrm',
     'xmlb', 'lacc', 'faa', 'fan', 'fas', 'corr']
BLOCKS = [dict(zip(F, r)) for r in [
    (0.0, 'C', 4693, 0.0, 0.0, 0.0, 0.0, -12.252291, 0.0, -14.493067, -1.4368650e5, 1109703.5, 7101522.9, 5505000.0, 1.4489328, 999.35, 0.0, 0.0, 'LACC from nominal 4204'),
    (2.0, 'C', 4705, 0.025492522, 0.96541, 1.3133005, None, -12.267316, None, -14.482991, -1.4236100e5, 1109985.2, 6998040.1, 5441944.7, 1.4473135, 1366.96, -23.02, 0.0164, ''),
    (4.0, 'C', 4717, 0.05091845, 3.8292, 1.2176188, None, -12.276901, None, -14.472948, -1.4080575e5, 1110851.3, 6896717.7, 5379655.2, 1.4456568, 2070.18, -165.89, 0.0301, ''),
    (6.0, 'C', 4729, 0.07629316, 8.5776, 0.92384599, None, -12.289797, None, -14.463089, -1.3951200e5, 1112021.0, 6796267.0, 5318131.3, 1.4439577, 4232.65, -852.0, -0.0827, ''),
    (8.0, 'C', 4743, 0.10163959, 15.117896, 0.58372257, None, -12.295211, None, -14.453362, -1.3871375e5, 1114777.5, 6697106.2, 5257773.0, 1.4422239, 6821.79, -2483.15, 0.4332, 'signs of DELPC/GIMAN/PIT M lost'),
    (10.0, 'C', 4755, 0.12695903, 23.371276, 0.23257718, 5.7531699e-4, -12.288003, 1.2515163e-5, -14.443767, -1.3876575e5, 1116817.2, 6599184.9, 5197380.5, 1.4404487, 10034.3, -5408.04, -1.3096, 'signs lost'),
    (40.0, 'N', 4235, 0.50001962, 248.22687, -0.99394078, 0.017448766, -11.508403, 4.1461827e-3, -14.315489, -1.8961675e5, 1204748.5, 5243978.4, 4389373.7, 1.4031889, 111364.6, -118114.69, -430.475, ''),
    (40.0, 'C', 4811, 0.50003846, 248.26237, -0.91947249, 0.017516058, -11.555946, None, -14.315449, -1.8667975e5, 1204730.9, 5243938.4, 4389373.7, 1.4031306, 111366.62, -114577.38, -432.21, 'DELYC .416+02 garbled'),
    (66.0, 'C', 4853, 0.97364947, 451.11758, 1.6528417, 0.04561245, -11.646532, 2.735816e-2, -14.217356, -1.8743050e5, 1304204.6, 5470712.9, 3763754.7, 1.64439, 198299.12, -21396.369, -2502.98, 'GIMAN -14.717->-14.217 (7/2 OCR; 68 s prints -14.210)'),
    (67.038741, 'C', 4867, 1.0, 456.33423, 1.6970962, 0.046780417, -11.646196, 2.8020635e-2, -14.213457, -1.9063650e5, 1307847.4, 5479017.7, 3738760.3, None, None, -18502.256, -2609.74, 'GIMAN 7->2; FAA illegible'),
    (68.0, 'C', 4879, 1.0250204, 461.94258, 1.7337612, 0.047865819, -11.644639, 2.8367056e-2, -14.210256, -1.8775200e5, 1311168.1, 5486588.0, 3715630.2, None, None, -14832.719, -2698.04, 'FAA garbled'),
    (69.489619, 'C', 4893, 1.0649258, 468.97181, 1.7868982, 0.04956812, -12.190125, 2.8785545e-2, -14.208655, -1.5176250e5, 1316216.3, 5498096.5, 3679810.7, None, None, -7337.3621, -2813.03, 'GIMAN 7->2'),
    (70.0, 'C', 4909, 1.0806715, 472.48535, 1.9735721, 0.044536816, -12.684860, 2.8431349e-2, -14.208110, -1.1602250e5, 1317925.2, 5501992.4, 3667505.7, None, None, 13386.978, None, ''),
    (80.506565, 'C', 4961, 1.449628, 519.46793, 4.4648406, 0.044234447, -17.246703, None, -14.179224, 2.3299750e5, 1349478.5, 5573925.7, 3330269.0, 1.8564621, 516476.91, 305238.91, -2443.58, 'PIT M sign lost (+, follows DELPC-GIMAN<0); DELYC garbled'),
    (82.0, 'C', 4987, 1.5278457, 518.49758, 4.6361808, 0.044336571, -17.426826, None, -14.162712, 2.4676100e5, 1353046.9, 5582060.9, 3296258.6, 1.8818675, 505911.85, 323851.36, -2849.97, ''),
    (84.0, 'C', 4999, 1.6133743, 517.36827, 4.830677, 0.044954064, -17.549685, None, -14.139423, 2.5765550e5, 1357402.3, 5592402.0, 3248134.0, 1.919459, 488561.57, 342180.15, -2491.69, ''),
    (125.72349, 'N', 4323, 3.8013642, 119.24281, 2.3159619, 0.07004946, -13.399624, None, -13.672876, -2.1836000e4, 1394175.9, 5675824.4, 2244172.2, None, 82784.335, 11924.687, -796.30, 'XMLB .22991723 -> converged value'),
    (125.72349, 'C', 5019, 3.7964264, 114.75807, 2.8201966, 0.06992745, -13.443109, None, -13.672876, -1.8363000e4, 1394213.5, 5675910.3, 2244172.2, 3.0232871, 80442.108, 19039.998, -777.96, 'GIMAN -.4367->-13.67'),
    (126.0, 'C', 5045, 3.8085863, 113.04998, 2.78242, 0.070127012, -13.433340, None, -13.669946, -1.8431000e4, 1394250.8, 5665407.3, 2237707.2, 3.028072, 79147.92, 18116.303, -761.15, ''),
    (128.0, 'C', 5057, 3.8398791, 101.21344, 2.5028217, 0.071604528, -13.417021, None, -13.649221, -1.8534500e4, 1394495.5, 5560538.1, 2191155.9, 3.0502214, 70146.616, 12099.858, -680.60, ''),
    (138.0, 'C', 5073, 4.5817368, 55.997161, 0.96283823, None, -13.361413, 1.4976758e-3, -13.548977, -1.4490000e4, 1395237.4, 4769755.6, 1964107.4, 3.0299473, 35605.747, -4255.0497, -387.37, ''),
    (139.87407, 'C', 5085, 4.7026702, 49.581296, 0.65477459, 0.081829796, -13.346541, 1.2253511e-3, -13.534291, -1.4491500e4, 1395318.3, 4650781.8, 1930517.1, 3.0255286, 30984.326, -5523.6025, -346.82, ''),
]]


def derive():
    out = {}
    # 1. SRM axial cosine from LACC (thrust-only body y' force, FAA acts aft)
    cys = []
    for b in BLOCKS:
        if b['lacc'] is None or b['faa'] is None:
            continue
        cy = (b['lacc'] * b['xmlb'] + b['faa'] - b['torb'] * math.cos(D(b['delpc']))) / b['tsrm']
        b['srm_cy'] = cy
        if abs(cy - 0.97063) < 2e-4:
            cys.append(cy)
    cy = sorted(cys)[len(cys) // 2]
    # lift-off: CHIP = atan2(-Fx', Fy') = -2.3273438 deg
    b0 = BLOCKS[0]
    fy = b0['torb'] * math.cos(D(b0['delpc'])) + cy * b0['tsrm']
    fx = math.tan(D(2.3273438)) * fy
    cx = (fx - b0['torb'] * math.sin(D(-b0['delpc']))) / b0['tsrm']
    cz = math.sqrt(1.0 - cx * cx - cy * cy)
    out['srm_unit'] = (cx, cy, cz)
    # 2. c.g. from GIMAN + residual PIT M (|DY| division)
    for b in BLOCKS:
        dl = b['delpc'] - b['giman']
        tl = b['torb'] * LBF
        b['delta'] = dl
        b['arm'] = b['pitm'] / (tl * math.sin(D(dl)))
        b['r'] = abs(b['arm']) / (1.0 - math.cos(D(b['giman'])))
        u = (-math.sin(D(b['giman'])), math.cos(D(b['giman'])))
        b['cgx'] = PX + b['r'] * u[0]    # body x' = input z
        b['cgy'] = PY + b['r'] * u[1]    # body y' = input x
        b['Mb'] = tl * b['r'] * math.cos(D(b['giman'])) * math.tan(D(dl))   # RAGMOP's |DY| tan(delta) balance
    # 3. SRM line through lift-off c.g. offset; report where it crosses x = XREF
    n = math.hypot(cx, cy)
    ux, uy = cx / n, cy / n
    lo = [b for b in BLOCKS if b['t'] <= 10.0]
    consts = []
    for b in lo:
        d_off = b['Mb'] / (b['tsrm'] * LBF * n)
        consts.append(d_off + b['cgx'] * uy - b['cgy'] * ux)
    c = sum(consts) / len(consts)
    z_at_xref = (c + XREF * ux) / uy
    out['srm_line_const'] = c
    out['srm_line_z_at_xref'] = z_at_xref
    return out


def cg_nodes(geo):
    """c.g. table nodes (delta mass kg, x_in, z_in, n).  Low-q blocks (0 s, 10 s): the point on the GIMAN ray
    whose offset from the SRM line gives the printed balance exactly (mm accuracy needed: 1 cm of c.g. z is
    0.15 deg of DELPC).  Other phases: GIMAN ray at the |DY|-residual distance r, averaged over the group."""
    cx, cy, cz = geo['srm_unit']
    n = math.hypot(cx, cy)
    ux, uy = cx / n, cy / n
    c = geo['srm_line_const']
    nodes = []
    for t in (0.0, 10.0):
        b = [b for b in BLOCKS if b['t'] == t and b['case'] == 'C'][0]
        u = (-math.sin(D(b['giman'])), math.cos(D(b['giman'])))
        # offset(r) = c - cgx*uy + cgy*ux must equal Mb(r)/(Ts n);  Mb = T r cos(rho) tan(delta) (linear in r)
        k = b['torb'] * LBF * math.cos(D(b['giman'])) * math.tan(D(b['delta'])) / (b['tsrm'] * LBF * n)
        # c - (PX + r u0) uy + (PY + r u1) ux = k r
        r = (c - PX * uy + PY * ux) / (k + u[0] * uy - u[1] * ux)
        b['r_line'] = r
        nodes.append(((W0 - b['xmlb']) * LB, PY + r * u[1], PX + r * u[0], 1))
    pick = [[40.0], [66.0, 67.038741, 68.0, 69.489619], [80.506565, 82.0, 84.0],
            [125.72349, 126.0, 128.0], [138.0, 139.87407]]
    for ts in pick:
        bs = [b for b in BLOCKS if b['t'] in ts and b['case'] == 'C']
        dm = sum(W0 - b['xmlb'] for b in bs) / len(bs) * LB
        x = sum(b['cgy'] for b in bs) / len(bs)
        z = sum(b['cgx'] for b in bs) / len(bs)
        nodes.append((dm, x, z, len(bs)))
    return nodes


def interp(xs, ys, x):
    if x <= xs[0]:
        return ys[0] + (ys[1] - ys[0]) / (xs[1] - xs[0]) * (x - xs[0])
    for i in range(1, len(xs)):
        if x <= xs[i] or i == len(xs) - 1:
            return ys[i - 1] + (ys[i] - ys[i - 1]) / (xs[i] - xs[i - 1]) * (x - xs[i - 1])


def fit_moments(geo, nodes, aim, gimbal):
    """CM0 per Mach node (hat functions) + one CMalpha by least squares; CNbeta from DELYC."""
    cx, cy, cz = geo['srm_unit']
    dms = [nd[0] for nd in nodes]
    rows = []
    for b in BLOCKS:
        if b['q'] < 20.0 or b['faa'] is None and b['fan'] is None:
            continue
        dm = (W0 - b['xmlb']) * LB
        cgx_in = interp(dms, [nd[1] for nd in nodes], dm)
        cgz_in = interp(dms, [nd[2] for nd in nodes], dm)
        # SRM moment (body z'), both motors: (g - cg) x F
        gx, gy = gimbal[2], gimbal[0]        # body x', y'
        ts = b['tsrm'] * LBF
        m_srm = ts * ((gx - cgz_in) * cy - (gy - cgx_in) * cx)
        # aero force moment about the c.g. (force at XREF/ZREF): CA qS (x'cg - x'ref) - CN qS (y'cg - y'ref)
        qs_ca = (b['faa'] - 1000.0) * LBF if b['faa'] is not None else None
        fn = b['fan'] * LBF
        m_f = (qs_ca * (cgz_in - ZREF) if qs_ca is not None else 0.0) - fn * (cgx_in - XREF)
        qsl = b['q'] * PSF * S * L
        cm = (b['Mb'] - m_srm - m_f) / qsl
        b['cm'] = cm
        rows.append((b['mach'], b['alpha'], cm, b))
    grid = [0.0, 0.25, 0.5, 0.8, 0.97, 1.03, 1.1, 1.3, 1.6, 2.5, 3.8, 4.7, 6.0]

    def hat(m):
        w = [0.0] * len(grid)
        if m <= grid[0]:
            w[0] = 1.0
            return w
        for i in range(1, len(grid)):
            if m <= grid[i]:
                f = (m - grid[i - 1]) / (grid[i] - grid[i - 1])
                w[i - 1], w[i] = 1 - f, f
                return w
        w[-1] = 1.0
        return w
    nb = len(grid) + 1
    A = [[0.0] * nb for _ in range(nb)]
    y = [0.0] * nb
    for m, a, cm, _ in rows:
        v = hat(m) + [a]
        for i in range(nb):
            y[i] += v[i] * cm
            for j in range(nb):
                A[i][j] += v[i] * v[j]
    lam = 1e-2   # first-difference smoothing of CM0 over the Mach grid
    for i in range(len(grid) - 1):
        for (p, s1), (q_, s2) in [((i, 1), (i, 1)), ((i + 1, 1), (i + 1, 1)), ((i, 1), (i + 1, -1)), ((i + 1, -1), (i, 1))]:
            A[p][q_] += lam * s1 * s2
    # tiny ridge
    for i in range(nb):
        A[i][i] += 1e-9
    sol = solve(A, y)
    cm0 = sol[:-1]
    cma = sol[-1]
    res = [(b['t'], b['case'], m, a, cm, cm - (sum(h * c for h, c in zip(hat(m), cm0)) + cma * a)) for m, a, cm, b in rows]
    # CNbeta from DELYC: T r tan(dy) = M_x' - M_y' tan(rho) (yaw/roll of the G frame)
    num = den = 0.0
    cnb_pts = []
    for b in BLOCKS:
        if b['delyc'] is None or b['beta'] is None or b['q'] < 20.0:
            continue
        dm = (W0 - b['xmlb']) * LB
        cgx_in = interp(dms, [nd[1] for nd in nodes], dm)
        qsl = b['q'] * PSF * S * L
        need = b['torb'] * LBF * b['r'] * math.tan(D(b['delyc']))
        side = (XREF - cgx_in) * b['fas'] * LBF if b['fas'] is not None else 0.0
        roll = CL_BETA * b['beta'] * qsl
        rho = math.tan(D(b['giman']))
        cnb = (need - side + roll * rho) / (qsl * b['beta'])
        cnb_pts.append((b['t'], cnb))
    return grid, cm0, cma, res, cnb_pts


def solve(A, b):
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


def fit_grid():
    return [0.0, 0.25, 0.5, 0.8, 0.97, 1.03, 1.1, 1.3, 1.6, 2.5, 3.8, 4.7, 6.0]


def cnb_table(pts, grid):
    """CNbeta(M): piecewise-linear through the per-block values (mean per Mach cluster), flat outside."""
    mach = {b['t']: b['mach'] for b in BLOCKS}
    cl = {}
    for t, v in pts:
        m = round(mach[t], 1)
        cl.setdefault(m, []).append(v)
    ms = sorted(cl)
    vs = [sum(cl[m]) / len(cl[m]) for m in ms]
    return [vs[0] if g <= ms[0] else vs[-1] if g >= ms[-1] else interp(ms, vs, g) for g in grid]


def fit():
    geo = derive()
    cx, cy, cz = geo['srm_unit']
    nodes = cg_nodes(geo)
    aim = (XREF, ZREF)
    # gimbal point: on the SRM line, at the liquid engines' station x = XGP(1) (only the line matters)
    gx_in = ENG[0][0]
    dy = aim[0] - gx_in
    gimbal = (gx_in, cz / cy * dy, aim[1] - cx / cy * dy)
    grid, cm0, cma, res, cnb_pts = fit_moments(geo, nodes, aim, gimbal)
    cnb = cnb_table(cnb_pts, fit_grid())
    return dict(geo=geo, nodes=nodes, aim=aim, gimbal=gimbal, grid=grid, cm0=cm0, cma=cma, res=res,
                cnb_pts=cnb_pts, cnb=cnb)


def report(f):
    g = f['geo']
    print('SRM unit vector (x\', y\', |z\'|) = (%.6f, %.6f, %.6f); angle to y\' %.3f deg' %
          (g['srm_unit'] + (math.degrees(math.acos(g['srm_unit'][1])),)))
    print('SRM line crosses x = XREF at z = %.4f (ZREF %.4f)' % (g['srm_line_z_at_xref'], ZREF))
    print('gimbal point (x, y, z) = (%.4f, +-%.4f, %.4f), aim (%.4f, %.4f)' % (f['gimbal'] + f['aim']))
    print('\n  t     case  delta   arm(m)   r(m)   cg x_in  cg z_in  SRM c_y')
    for b in BLOCKS:
        print('%9.3f %s %7.4f %7.4f %7.3f %8.3f %8.3f  %s' % (b['t'], b['case'], b['delta'], b['arm'], b['r'],
              b['cgy'], b['cgx'], ('%.6f' % b['srm_cy']) if 'srm_cy' in b else '-'))
    print('\nc.g. nodes (delta mass kg, x_in, z_in, n blocks):')
    for nd in f['nodes']:
        print('  %12.1f %9.4f %9.4f %d' % nd)
    print('\nCMalpha = %.6f /deg; CM0(M):' % f['cma'], ' '.join('%.5f' % c for c in f['cm0']))
    print('CM residuals (t, case, M, alpha, CM_needed, fit residual):')
    for r in f['res']:
        print('  %9.3f %s %6.3f %7.3f %9.5f %9.5f' % r)
    print('CNbeta points:', ' '.join('%.1f:%.5f' % p for p in f['cnb_pts']))
    print('CNbeta(M):', ' '.join('%.5f' % v for v in f['cnb']))
    for b in BLOCKS:
        if 'r_line' in b:
            print('r at %.0f s: SRM-line solve %.3f m vs |DY|-residual %.3f m' % (b['t'], b['r_line'], b['r']))


def write(f):
    with open(CASE) as fh:           # re-read immediately before writing; only geometry keys change
        case = json.load(fh)
    st = case['stages'][0]
    st['cg'] = {'delta_mass_kg': [round(n[0], 1) for n in f['nodes']],
                'x_m': [round(n[1], 4) for n in f['nodes']],
                'z_m': [round(n[2], 4) for n in f['nodes']]}
    nm = len(st['aero']['mach'])
    assert st['aero']['mach'] == f['grid']
    st['aero']['cm0'] = [round(c, 5) for c in f['cm0']]
    st['aero']['cm_alpha_per_deg'] = [round(f['cma'], 6)] * nm
    st['aero']['cn_beta_per_deg'] = [round(v, 5) for v in f['cnb']]
    st['aero']['cl_beta_per_deg'] = [CL_BETA] * nm
    st['aero_reference_point_m'] = {'x': XREF, 'z': ZREF}
    case['stages'][1]['engines'] = []     # XGP(.,2) = 0: no moment balance in the orbiter stage
    gx, gy, gz = f['gimbal']
    case['srm']['gimbal_points'] = [{'x_m': round(gx, 4), 'y_m': -round(gy, 4), 'z_m': round(gz, 4)},
                                    {'x_m': round(gx, 4), 'y_m': round(gy, 4), 'z_m': round(gz, 4)}]
    case['srm']['aim_point_m'] = {'x': f['aim'][0], 'z': f['aim'][1]}
    case['control']['moment_balance'] = 1
    case['control']['q_alpha_limit_Pa_deg'] = 143640.777
    with open(CASE, 'w') as fh:
        json.dump(case, fh, indent=2)
        fh.write('\n')
    print('updated', CASE)


def check():
    exe = os.path.join(ROOT, 'build-fit', 'bin', 'ragmop')
    out = '/tmp/fit_geometry_check'
    # fly a temporary copy without the blocks an older binary may not know yet (payload, flyback, optimization)
    with open(CASE) as fh:
        case = json.load(fh)
    for k in ('payload', 'flyback', 'optimization'):
        case.pop(k, None)
    os.makedirs(out, exist_ok=True)
    tmp = os.path.join(out, 'case.json')
    with open(tmp, 'w') as fh:
        json.dump(case, fh)
    p = subprocess.run([exe, 'simulate', tmp, '--out', out], check=False, capture_output=True, text=True)
    print(p.stdout.strip().splitlines()[-1] if p.stdout.strip() else '', p.stderr.strip()[-300:])
    with open(os.path.join(out, 'trajectory.csv')) as fh:
        rows = list(csv.DictReader(fh))
    ts = [float(r['time_s']) for r in rows]
    print('\n  t     case  DELPC man/ours   GIMAN man/ours   CHIP ours  alpha man/ours  PITM man/ours')
    for b in BLOCKS:
        i = min(range(len(ts)), key=lambda k: abs(ts[k] - b['t']))
        r = rows[i]
        print('%9.3f %s %9.4f %9.4f %9.4f %9.4f %9.4f %7.3f %7.3f %10.0f %10.0f' % (
            b['t'], b['case'], b['delpc'], float(r['pitch_gimbal_deg']), b['giman'], float(r['zero_moment_gimbal_deg']),
            float(r['chi_pitch_deg']), b['alpha'], float(r['alpha_deg']), b['pitm'], float(r['pitch_moment_Nm'])))


if __name__ == '__main__':
    f = fit()
    report(f)
    if '--write' in sys.argv:
        write(f)
    if '--check' in sys.argv:
        check()
