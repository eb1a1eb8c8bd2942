#include "ragmop/trajectory/record.hpp"

namespace ragmop {

// No default labels: -Wswitch flags a new enumerator that is missing here.

const char* event_caption(EventKind kind) {
    switch (kind) {
        case EventKind::None: return "";
        case EventKind::Liftoff: return "LIFTOFF";
        case EventKind::Ignition: return "IGNITION";
        case EventKind::BeginTilt: return "BEGIN TILT";
        case EventKind::EndTilt: return "END TILT";
        case EventKind::ThrustEvent: return "THRUST EVENT";
        case EventKind::Altitude10km: return "10 KMS";
        case EventKind::Altitude14km: return "14 KMS";
        case EventKind::MachOne: return "MACH ONE";
        case EventKind::MaxQ: return "Q MAXIMUM";
        case EventKind::BeginGLimit: return "BEGIN GLIMIT";
        case EventKind::Separation: return "SEPARATION";
        case EventKind::Injection: return "INJECTION";
    }
    return "";
}

const char* event_json_name(EventKind kind) {
    switch (kind) {
        case EventKind::None: return "";
        case EventKind::Liftoff: return "liftoff";
        case EventKind::Ignition: return "ignition";
        case EventKind::BeginTilt: return "begin_tilt";
        case EventKind::EndTilt: return "end_tilt";
        case EventKind::ThrustEvent: return "thrust_event";
        case EventKind::Altitude10km: return "10_km";
        case EventKind::Altitude14km: return "14_km";
        case EventKind::MachOne: return "mach_one";
        case EventKind::MaxQ: return "max_q";
        case EventKind::BeginGLimit: return "begin_glimit";
        case EventKind::Separation: return "separation";
        case EventKind::Injection: return "injection";
    }
    return "";
}

const char* flight_status_name(FlightStatus status) {
    switch (status) {
        case FlightStatus::Completed: return "completed";
        case FlightStatus::NoLiftoff: return "no_liftoff";
        case FlightStatus::Crashed: return "crashed";
        case FlightStatus::StepLimit: return "step_limit";
        case FlightStatus::TimeLimit: return "time_limit";
        case FlightStatus::IntegratorFailure: return "integrator_failure";
        case FlightStatus::InvalidState: return "invalid_state";
        case FlightStatus::Cancelled: return "cancelled";
    }
    return "";
}

}  // namespace ragmop
