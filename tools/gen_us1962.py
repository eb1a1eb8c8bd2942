#!/usr/bin/env python3
"""Generate the built-in U.S. Standard Atmosphere, 1962 table.

Source: U.S. Standard Atmosphere, 1962. U.S. Government Printing Office,
Washington, D.C., 1962 (COESA). The model is defined by a molecular-scale
temperature T_M made of linear segments:

  * 0 to 90 km geometric: segments linear in geopotential altitude H, with the
    bases 0, 11, 20, 32, 47, 52, 61, 79 km' and lapse rates -6.5, 0, +1.0, +2.8,
    0, -2.0, -4.0, 0 K/km'; the last (isothermal, 180.65 K) layer ends at
    88.743 km', which is Z = 90 km geometric;
  * 90 to 700 km geometric: segments linear in geometric altitude Z, bases 90,
    100, 110, 120, 150, 160, 170, 190, 230, 300, 400, 500, 600 km with lapse
    rates +3, +5, +10, +20, +15, +10, +7, +5, +4, +3.3, +2.6, +1.7, +1.1 K/km.

Pressure follows from hydrostatic equilibrium with g = g0 (r0/(r0+Z))^2, which
is the same as integrating in geopotential H = r0 Z/(r0+Z); in the geometric
layers the integral is done in closed form. Density is rho = p M0/(R* T_M),
the speed of sound C_s = sqrt(gamma R* T_M / M0). The 1962 tabulation of C_s
stops at 90 km (so does poliastro's coesa62); this generator continues the same
formula with T_M (T_M/M0 = T/M, so it is the ideal-gas sound speed of the actual
mixture) rather than holding the 90 km value.

Usage: python3 tools/gen_us1962.py [--check-only]
Writes common/src/models/us1962_table.cpp and configs/atmospheres/us1962.csv
relative to the repository root, after verifying the check values below.
Only the Python standard library is used.
"""

import math
import pathlib
import sys

G0 = 9.80665            # m/s^2
R_STAR = 8314.32        # J/(kmol K)
M0 = 28.9644            # kg/kmol
R0 = 6356766.0          # m, radius for the geopotential conversion
GAMMA = 1.4
T_SL = 288.15           # K
P_SL = 101325.0         # Pa

# (base geopotential altitude m', lapse rate K/m')
GEOPOTENTIAL_LAYERS = [
    (0.0, -6.5e-3), (11000.0, 0.0), (20000.0, 1.0e-3), (32000.0, 2.8e-3),
    (47000.0, 0.0), (52000.0, -2.0e-3), (61000.0, -4.0e-3), (79000.0, 0.0),
]
# (base geometric altitude m, lapse rate K/m)
GEOMETRIC_LAYERS = [
    (90000.0, 3.0e-3), (100000.0, 5.0e-3), (110000.0, 10.0e-3),
    (120000.0, 20.0e-3), (150000.0, 15.0e-3), (160000.0, 10.0e-3),
    (170000.0, 7.0e-3), (190000.0, 5.0e-3), (230000.0, 4.0e-3),
    (300000.0, 3.3e-3), (400000.0, 2.6e-3), (500000.0, 1.7e-3),
    (600000.0, 1.1e-3),
]
Z_GEOMETRIC_BASE = 90000.0
Z_TOP = 700000.0
K = G0 * M0 / R_STAR    # K/m


def geopotential(z):
    return R0 * z / (R0 + z)


def _geopotential_layer_state(h, h_b, lapse, t_b, p_b):
    t = t_b + lapse * (h - h_b)
    if lapse == 0.0:
        p = p_b * math.exp(-K * (h - h_b) / t_b)
    else:
        p = p_b * (t_b / t) ** (K / lapse)
    return t, p


def _geometric_layer_state(z, z_b, lapse, t_b, p_b):
    """Closed form of ln(p/p_b) = -K int r0^2 / ((r0+Z)^2 T_M(Z)) dZ."""
    t = t_b + lapse * (z - z_b)
    u_b, u = R0 + z_b, R0 + z
    if lapse == 0.0:
        integral = R0 * R0 / t_b * (1.0 / u_b - 1.0 / u)
    else:
        c = t_b - lapse * u_b           # T_M = lapse*u + c
        def primitive(w):
            return lapse / (c * c) * math.log((lapse * w + c) / w) - 1.0 / (c * w)
        integral = R0 * R0 * (primitive(u) - primitive(u_b))
    return t, p_b * math.exp(-K * integral)


def _layer_bases():
    """Base (T_M, p) of every layer, chained upward from sea level."""
    lower, t, p = [], T_SL, P_SL
    for i, (h_b, lapse) in enumerate(GEOPOTENTIAL_LAYERS):
        lower.append((h_b, lapse, t, p))
        h_top = (GEOPOTENTIAL_LAYERS[i + 1][0] if i + 1 < len(GEOPOTENTIAL_LAYERS)
                 else geopotential(Z_GEOMETRIC_BASE))
        t, p = _geopotential_layer_state(h_top, h_b, lapse, t, p)
    upper = []
    for i, (z_b, lapse) in enumerate(GEOMETRIC_LAYERS):
        upper.append((z_b, lapse, t, p))
        z_top = GEOMETRIC_LAYERS[i + 1][0] if i + 1 < len(GEOMETRIC_LAYERS) else Z_TOP
        t, p = _geometric_layer_state(z_top, z_b, lapse, t, p)
    return lower, upper


LOWER_BASES, UPPER_BASES = _layer_bases()


def state(z):
    """(T_M K, p Pa, rho kg/m3, C_s m/s) at geometric altitude z (m), z <= 700 km."""
    if z <= Z_GEOMETRIC_BASE:
        h = geopotential(z)
        base = LOWER_BASES[0]
        for b in LOWER_BASES:
            if h >= b[0]:
                base = b
        t, p = _geopotential_layer_state(h, *base)
    else:
        base = UPPER_BASES[0]
        for b in UPPER_BASES:
            if z >= b[0]:
                base = b
        t, p = _geometric_layer_state(z, *base)
    rho = p * M0 / (R_STAR * t)
    a = math.sqrt(GAMMA * R_STAR * t / M0)
    return t, p, rho, a


def geometric_from_geopotential(h):
    return R0 * h / (R0 - h)


# (segment top m, step m). The Appendix B spline is C1, so it rounds the corners that
# the layer bases put into d(ln rho)/dZ and dC_s/dZ; the steps keep that error below
# about 1e-3 in density (5e-5 in pressure) everywhere, the finest where the lapse rate
# jumps most relative to T_M (tropopause, 120 km).
GRID = [(20000.0, 250.0), (110000.0, 500.0), (130000.0, 250.0), (200000.0, 500.0),
        (300000.0, 1000.0)]


def grid():
    z = [0.0]
    for top, step in GRID:
        while z[-1] < top - 1e-6:
            z.append(round(z[-1] + step, 6))
    return z


# (what, geometric altitude m, quantity index 1=p 2=rho 3=C_s, published value, relative
# tolerance). Sources: [T1] the 1962 standard's table of layer-base values (as transcribed
# in poliastro, earth/atmosphere/coesa62.py and data/coesa62.dat); [T] the 1962 tables,
# which below 51 km' agree with the 1976 standard's to the printed digits. An exact
# recomputation with the stated constants differs from the published 1962 numbers by
# 3e-6 at 20 km' growing to 1.0e-4 at 300 km (presumably rounding in the 1962
# computation), hence tolerances of 2e-5 below 51 km' and 2e-4 above (or half a unit of
# the last printed digit if larger).
def _h(km):
    return geometric_from_geopotential(1000.0 * km)


CHECKS = [
    ("p 11 km'  [T1]", _h(11), 1, 22632.0, 2.2e-5),
    ("p 20 km'  [T1]", _h(20), 1, 5474.87, 2e-5),
    ("p 32 km'  [T1]", _h(32), 1, 868.014, 2e-5),
    ("p 47 km'  [T1]", _h(47), 1, 110.905, 2e-5),
    ("p 52 km'  [T1]", _h(52), 1, 59.0005, 2e-4),
    ("p 61 km'  [T1]", _h(61), 1, 18.2099, 2e-4),
    ("p 79 km'  [T1]", _h(79), 1, 1.0377, 2e-4),
    ("p 90 km   [T1]", 90000.0, 1, 0.16438, 2e-4),
    ("p 100 km  [T1]", 100000.0, 1, 3.0075e-2, 2e-4),
    ("p 120 km  [T1]", 120000.0, 1, 2.5217e-3, 2e-4),
    ("p 150 km  [T1]", 150000.0, 1, 5.0617e-4, 2e-4),
    ("p 230 km  [T1]", 230000.0, 1, 6.9604e-5, 2e-4),
    ("p 300 km  [T1]", 300000.0, 1, 1.8838e-5, 2e-4),
    ("rho 0 km   [T]", 0.0, 2, 1.2250, 4.1e-5),
    ("C_s 0 km   [T]", 0.0, 3, 340.29, 2e-5),
    ("p 10 km    [T]", 10000.0, 1, 26500.0, 1.9e-4),
    ("rho 10 km  [T]", 10000.0, 2, 0.41351, 2e-5),
    ("C_s 10 km  [T]", 10000.0, 3, 299.53, 2e-5),
    ("rho 11 km' [T]", _h(11), 2, 0.36392, 2e-5),
    ("C_s 11 km' [T]", _h(11), 3, 295.07, 2e-5),
    ("rho 20 km' [T]", _h(20), 2, 0.088035, 2e-5),
    ("rho 32 km' [T]", _h(32), 2, 0.013225, 3.8e-5),
    ("rho 47 km' [T]", _h(47), 2, 1.4275e-3, 3.5e-5),
    ("rho 100 km [T1]", 100000.0, 2, 4.974e-7, 2e-4),
    ("rho 300 km [T1]", 300000.0, 2, 3.585e-11, 2e-4),
]


def run_checks():
    ok = True
    for what, z, q, published, tol in CHECKS:
        value = state(z)[q]
        rel = abs(value / published - 1.0)
        flag = "ok" if rel <= tol else "FAIL"
        ok = ok and rel <= tol
        print(f"{flag:4} {what:14} computed {value:.8g} published {published:.8g} "
              f"rel {rel:.1e} (tol {tol:.1e})")
    return ok


def fmt(v):
    return f"{v:.10g}"


CPP_HEADER = """\
// GENERATED by tools/gen_us1962.py -- do not edit; change the generator and rerun it.
//
// U.S. Standard Atmosphere, 1962 (U.S. Government Printing Office, Washington, D.C.,
// 1962), computed from its defining molecular-scale temperature layers: linear in
// geopotential altitude to 90 km geometric (88.743 km'), linear in geometric altitude
// from 90 km; sea level 288.15 K, 101325 Pa; g0 = 9.80665 m/s2, R* = 8314.32 J/(kmol K),
// M0 = 28.9644 kg/kmol, r0 = 6356766 m, gamma = 1.4. Above 90 km the speed of sound is
// sqrt(gamma R* T_M / M0) with the molecular-scale temperature T_M (the 1962 tabulation
// of it stops at 90 km); it is not held at the 90 km value.
//
// Grid (geometric altitude), chosen so that the spline's rounding of the layer-base
// corners stays below 1e-3 in density and 5e-5 in pressure:
// {grid}.
// Interpolated by Atmosphere with the Appendix B spline (in ln p, ln rho, C_s).
//
// Check values the generator reproduces before it writes this file (km' = geopotential
// km; [T1] the 1962 layer-base table as transcribed in poliastro's coesa62; [T] the 1962
// tables, equal to the 1976 standard's below 51 km'). Recomputing exactly from the
// constants differs from the published 1962 numbers by up to 1.0e-4 (300 km), hence the
// relative tolerances:
{checks}
"""


def write_cpp(path, rows):
    checks = "\n".join(
        f"//   {what:16} {published:<10.6g} {['', 'Pa', 'kg/m3', 'm/s'][q]:6} tol {tol:.1e}"
        for what, _z, q, published, tol in CHECKS)
    grid_text = ", ".join(f"{step:g} m to {top / 1000.0:g} km" for top, step in GRID)
    lines = [CPP_HEADER.format(checks=checks, grid=grid_text)]
    lines.append('#include "ragmop/models/atmosphere.hpp"\n')
    lines.append("#include <array>\n")
    lines.append("namespace ragmop {\nnamespace {\n")
    lines.append("struct Row {\n    double altitude_m, pressure_Pa, density_kg_m3, speed_of_sound_m_s;\n};\n")
    lines.append(f"constexpr std::array<Row, {len(rows)}> kRows{{{{")
    for z, _t, p, rho, a in rows:
        lines.append(f"    {{{fmt(z)}, {fmt(p)}, {fmt(rho)}, {fmt(a)}}},")
    lines.append("}};\n")
    lines.append("}  // namespace\n")
    lines.append("""const AtmosphereTable& us_standard_atmosphere_1962() {
    static const AtmosphereTable table = [] {
        AtmosphereTable t;
        for (const Row& r : kRows) {
            t.altitude_m.push_back(r.altitude_m);
            t.pressure_Pa.push_back(r.pressure_Pa);
            t.density_kg_m3.push_back(r.density_kg_m3);
            t.speed_of_sound_m_s.push_back(r.speed_of_sound_m_s);
        }
        return t;
    }();
    return table;
}
""")
    lines.append("}  // namespace ragmop\n")
    path.write_text("\n".join(lines))


def write_csv(path, rows):
    out = ["altitude_m,pressure_Pa,density_kg_m3,speed_of_sound_m_s"]
    out += [f"{fmt(z)},{fmt(p)},{fmt(rho)},{fmt(a)}" for z, _t, p, rho, a in rows]
    path.write_text("\n".join(out) + "\n")


def main():
    if not run_checks():
        print("check values not reproduced; nothing written", file=sys.stderr)
        return 1
    if "--check-only" in sys.argv[1:]:
        return 0
    root = pathlib.Path(__file__).resolve().parent.parent
    rows = [(z, *state(z)) for z in grid()]
    write_cpp(root / "common/src/models/us1962_table.cpp", rows)
    write_csv(root / "configs/atmospheres/us1962.csv", rows)
    print(f"wrote {len(rows)} rows")
    return 0


if __name__ == "__main__":
    sys.exit(main())
