#include "ragmop/optimizer/kdb.hpp"

#include <stdexcept>

namespace ragmop {

using optimizer::ParameterKind;

KdbParameter kdb_parameter(int code) {
    KdbParameter p;
    p.code = code;
    auto point = [&](const char* table, int stage, int first_code, int first_point, ParameterKind kind,
                     const char* axis) {
        const int i = first_point + (code - first_code);
        p.name = std::string(table) + "(" + std::to_string(i) + ")";
        p.kind = kind;
        p.unit = "deg";
        p.stage = stage;
        p.index = i - 1;
        p.json_pointer = "/stages/" + std::to_string(stage) + "/" + axis + "/angle_deg/" + std::to_string(i - 1);
    };
    if (code >= 1 && code <= 10) {
        p.name = "TAUT(" + std::to_string(code) + ")";
        p.kind = ParameterKind::BurnTime;
        p.unit = "s";
        p.index = code - 1;
        p.json_pointer = "/thrust_events/" + std::to_string(code - 1) + "/duration_s";
    } else if (code == 11) {
        p.name = "W01";
        p.kind = ParameterKind::LiftoffMass;
        p.unit = "kg";
        p.json_pointer = "/launch/liftoff_mass_kg";
    } else if (code == 12) {
        p.name = "AZ";
        p.kind = ParameterKind::Azimuth;
        p.unit = "deg";
        p.json_pointer = "/launch/azimuth_deg";
    } else if (code >= 13 && code <= 16) {
        point("CPTBL", 0, 13, 2, ParameterKind::BoosterPitch, "pitch");
    } else if (code >= 17 && code <= 18) {
        point("CYTBL", 0, 17, 2, ParameterKind::BoosterYaw, "yaw");
    } else if (code >= 19 && code <= 21) {
        point("CPOTBL", 1, 19, 1, ParameterKind::OrbiterPitch, "pitch");
    } else if (code >= 22 && code <= 23) {
        point("CYOTBL", 1, 22, 1, ParameterKind::OrbiterYaw, "yaw");
    } else if (code > kLastTable92Code && code <= kLastKdbCode) {
        const int event = code - kLastTable92Code + 10;  // TAUT(11..15)
        p.name = "TAUT(" + std::to_string(event) + ")";
        p.kind = ParameterKind::BurnTime;
        p.unit = "s";
        p.index = event - 1;
        p.json_pointer = "/thrust_events/" + std::to_string(event - 1) + "/duration_s";
    } else {
        throw std::invalid_argument("KDB location " + std::to_string(code) + " is not in Table 9-2 (1..23) or TAUT(11..15) (24..28)");
    }
    return p;
}

}  // namespace ragmop
