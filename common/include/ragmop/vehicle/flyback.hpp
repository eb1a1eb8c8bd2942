// Booster flyback fuel of manual Appendix E (KBACK = 1), computed at staging and added
// to the mass the booster takes away (ATHREV, §6.3.15). A vehicle mass model: it lives
// in vehicle/ so that the trajectory engine, which applies it at staging, and the
// function library (code 20, flyback range) above it both see it from below.
//
// Range (ASIMP §6.3.14, TRIVLP §6.3.28, TEST §6.3.27): trivariate linear interpolation
// of the range table in (relative flight-path angle, relative velocity, altitude) at
// staging. TEST gives, per axis, the interval containing the value and the linear slope
// across it; the end intervals are extended, so outside the table the range is linearly
// extrapolated, as AMULG does (Appendix B). An axis with one entry is constant. The
// result is the tensor-product (trilinear) interpolant: exact at every node, linear
// along each axis between nodes.
//
// Fuel (Appendix E, the program's equation after E-2):
//   W_p = W_1 (1 + Pct_EO + Pct_GA) (exp(R C_t / (V · L/D)) − 1)
// with W_1 the landed weight (WTLAND), C_t the thrust specific fuel consumption (SFC,
// input per hour, here per second), L/D = BLOD. V is the ground speed of the cruise
// back, VCRUS − HEADWIND: Breguet's R = (V/C_t)(L/D) ln(W_0/W_1) holds for the distance
// covered through the air mass at airspeed V; against a headwind the time aloft for a
// ground range R is R/(VCRUS − HEADWIND), and the fuel is set by the time aloft.
// The engine-out and go-around allowances multiply the cruise fuel as printed (the
// text's "fraction of landed weight" wording would add them instead; the printed
// equation is the program's). A negative extrapolated range is taken as zero.
#pragma once

#include "ragmop/vehicle/case_settings.hpp"

namespace ragmop {

// Range from the table [m]; requires a non-empty table (the validator guarantees it when
// flyback is enabled). Inputs: relative flight-path angle [rad], relative velocity
// [m/s], altitude [m] at staging.
double flyback_range_m(const FlybackSettings& settings, double gamma_rel_rad, double v_rel_m_s,
                       double altitude_m);

// Breguet fuel for a ground range [kg]; 0 for range <= 0.
double breguet_fuel_kg(const FlybackSettings& settings, double range_m);

// Range lookup then Breguet fuel; 0 (and range 0) when flyback is not enabled.
double flyback_fuel_kg(const FlybackSettings& settings, double gamma_rel_rad, double v_rel_m_s,
                       double altitude_m, double* range_m_out = nullptr);

}  // namespace ragmop
