#include "ragmop/models/atmosphere.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace ragmop {
namespace {

constexpr std::size_t kLnPressure = 0;
constexpr std::size_t kLnDensity = 1;
constexpr std::size_t kSpeedOfSound = 2;

void check_column(const std::vector<double>& v, std::size_t n, const char* name) {
    if (v.size() != n) {
        throw std::invalid_argument(std::string("atmosphere table: ") + std::to_string(n) + " altitudes but " +
                                    std::to_string(v.size()) + " " + name + " values");
    }
    for (std::size_t i = 0; i < n; ++i) {
        if (!(std::isfinite(v[i]) && v[i] > 0.0)) {
            throw std::invalid_argument(std::string("atmosphere table: ") + name + "[" + std::to_string(i) +
                                        "] must be positive and finite");
        }
    }
}

std::vector<double> logs(const std::vector<double>& v) {
    std::vector<double> out(v.size());
    for (std::size_t i = 0; i < v.size(); ++i) out[i] = std::log(v[i]);
    return out;
}

SplineTable build(const AtmosphereTable& t) {
    const std::size_t n = t.altitude_m.size();
    if (n < 2) throw std::invalid_argument("atmosphere table: needs at least 2 altitudes, got " + std::to_string(n));
    check_column(t.pressure_Pa, n, "pressure_Pa");
    check_column(t.density_kg_m3, n, "density_kg_m3");
    check_column(t.speed_of_sound_m_s, n, "speed_of_sound_m_s");
    if (!(t.pressure_Pa[n - 1] < t.pressure_Pa[n - 2] && t.density_kg_m3[n - 1] < t.density_kg_m3[n - 2])) {
        throw std::invalid_argument(
            "atmosphere table: pressure and density must decrease over the top interval, which sets the "
            "scale height used above the table");
    }
    try {
        return SplineTable(t.altitude_m, {logs(t.pressure_Pa), logs(t.density_kg_m3), t.speed_of_sound_m_s},
                           t.interpolation);
    } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(std::string("atmosphere ") + e.what());
    }
}

std::shared_ptr<const SplineTable> fitted(const AtmosphereTable& table) {
    if (&table == &us_standard_atmosphere_1962()) {
        static const std::shared_ptr<const SplineTable> built_in = std::make_shared<const SplineTable>(build(table));
        return built_in;
    }
    return std::make_shared<const SplineTable>(build(table));
}

}  // namespace

Atmosphere::Atmosphere(const AtmosphereTable& table) : table_(fitted(table)), top_altitude_m_(table.altitude_m.back()) {}

AtmosphereState Atmosphere::at(double altitude_m, Cursor& cursor) const {
    double v[3];
    double dv[3];
    if (altitude_m <= top_altitude_m_) {
        table_->evaluate(altitude_m, cursor, v, dv);
    } else {
        // Exponential continuation with the top interval's scale heights (chord slopes).
        const std::vector<double>& h = table_->x();
        const std::size_t n = h.size();
        double below[3];
        table_->evaluate(h[n - 2], cursor, below);
        table_->evaluate(top_altitude_m_, cursor, v);
        const double dh = altitude_m - top_altitude_m_;
        for (std::size_t k : {kLnPressure, kLnDensity}) {
            dv[k] = (v[k] - below[k]) / (top_altitude_m_ - h[n - 2]);
            v[k] += dv[k] * dh;
        }
        dv[kSpeedOfSound] = 0.0;
    }
    AtmosphereState s;
    s.pressure_Pa = std::exp(v[kLnPressure]);
    s.density_kg_m3 = std::exp(v[kLnDensity]);
    s.speed_of_sound_m_s = v[kSpeedOfSound];
    s.density_slope_kg_m4 = s.density_kg_m3 * dv[kLnDensity];
    return s;
}

double Atmosphere::sea_level_pressure_Pa() const {
    Cursor cursor;
    return at(0.0, cursor).pressure_Pa;
}

}  // namespace ragmop
