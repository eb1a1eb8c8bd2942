// The service's message payloads as plain C++ structs (Basilisk style: payloads apart
// from the transport). They mirror idl/ragmop.idl field by field; services/transport
// converts them to and from the idlc-generated C types, so no other code sees dds.h.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace ragmop::transport {

struct CaseRequest {
    std::string client_id, request_id;  // key
    std::string case_json;
};

struct CaseReply {
    std::string client_id, request_id;  // key
    bool accepted = false;
    std::string case_id;
    std::vector<std::string> messages;  // "POINTER: message" lines when rejected
    std::string kind = "case";          // "case" or "study"
    std::vector<std::string> members;   // a study's member case ids, in study order
};

struct CaseDefinition {
    std::string case_id, content_hash;  // key
    std::string case_json{};
};

struct Job {
    std::uint64_t session = 0;
    std::uint64_t job_id = 0;
    std::uint32_t attempt = 0;
    std::string case_id, content_hash;
    std::vector<double> parameters;
};

struct JobResult {
    std::uint64_t session = 0;
    std::uint64_t job_id = 0;
    std::uint32_t attempt = 0;
    std::string worker_id;
    bool ok = false;
    std::string failure;
    double payoff = 0.0;
    std::vector<double> constraints;
    std::optional<std::vector<double>> last_burn_partials;
    double wall_time_s = 0.0;
};

// One open-loop dispersion sample's outcome (idl/ragmop.idl SampleResult).
struct SampleResult {
    std::uint64_t session = 0;
    std::uint64_t job_id = 0;
    std::uint32_t attempt = 0;
    std::string worker_id;
    bool ok = false;
    std::string failure;
    std::string status, reason;
    bool flown = false, reached_orbit = false;
    double time_s = 0.0, altitude_m = 0.0, inertial_velocity_m_s = 0.0, flight_path_deg = 0.0, radius_m = 0.0;
    double inclination_deg = 0.0, perigee_altitude_m = 0.0, apogee_altitude_m = 0.0, eccentricity = 0.0;
    double final_mass_kg = 0.0, payload_kg = 0.0;
    double max_q_Pa = 0.0, max_q_alpha_Pa_deg = 0.0, max_acceleration_g = 0.0;
    std::vector<double> terminal_errors;
    double velocity_shortfall_m_s = 0.0, propellant_margin_kg = 0.0;
    std::int32_t iterations = 0;
    std::int64_t trajectories = 0;
    std::vector<double> history_time_s, history_altitude_m, history_q_Pa;
    double wall_time_s = 0.0;
    std::vector<double> history_q_alpha_Pa_deg, history_acceleration_g;
};

// The jobs of one dispatch round for one worker (idl/ragmop.idl JobBatch).
struct JobBatch {
    std::vector<Job> jobs;
};

// Results a worker finished since its last batch, with its credit state after them
// (idl/ragmop.idl ResultBatch).
struct ResultBatch {
    std::string worker_id;
    std::int32_t free_slots = 0;
    std::uint64_t jobs_received = 0;
    std::uint64_t jobs_done = 0;
    std::vector<JobResult> results;
    std::vector<SampleResult> samples;
};

struct WorkerStatus {
    std::string worker_id;  // key
    std::string host;
    std::int32_t pid = 0;
    std::int32_t slots = 0;
    std::int32_t free_slots = 0;
    std::uint64_t jobs_received = 0;
    std::uint64_t jobs_done = 0;
    // Its side of the job and result matches: a coordinator sends jobs only once both
    // directions are matched from the worker's side too (see broker.hpp).
    std::int32_t job_writers = 0;
    std::int32_t result_readers = 0;
};

struct Progress {
    std::string case_id;  // key
    std::int32_t iteration = 0;
    std::string step_kind;
    double payoff = 0.0;
    double worst_error_in_end = 0.0;
    double max_pcon = 0.0;
    double qy = 0.0;
    double e2 = 0.0;
    std::int64_t trajectories = 0;
    std::int32_t max_iterations = 0;  // NMAX (0: not known)
    bool sqp = false;                 // SQP: qy is the step length α
    double optimality = -1.0;         // SQP: first-order optimality at the iterate; < 0: none
    std::string payoff_unit{};        // the payoff's unit ("kg", ...; "" not known)
    // Multi-start (optimization.starts): 1 + the index of the start the record is of
    // (1: the case's own guess); 0: not a multi-start run.
    std::int32_t start = 0;
};

struct CaseStatus {
    std::string case_id;  // key
    std::string name;
    std::string state;  // queued | running | finished | failed | cancelled
    std::int32_t iteration = 0;
    double payoff = 0.0;
    std::string message;
    std::string study_id;  // empty for a lone case
    std::int64_t submitted_unix_s = 0;  // when the coordinator accepted it; 0 unknown
};

struct CaseResult {
    std::string case_id;  // key
    std::int32_t exit_code = 0;
    std::string status;
    std::string summary_json;
};

struct StudyStatus {
    std::string study_id;  // key
    std::string name;
    std::string state;  // queued | running | finished | failed | cancelled
    std::int32_t cases = 0, finished = 0, converged = 0;
    std::string message;
    std::int64_t submitted_unix_s = 0;  // when the coordinator accepted it; 0 unknown
};

struct StudyResult {
    std::string study_id;  // key
    std::int32_t exit_code = 0;
    std::string study_json{}, study_csv{};
};

// `ragmop cancel` (action "cancel") and `ragmop fetch` (action "files") ask the
// coordinator; it answers on ControlReply under the same key.
struct ControlRequest {
    std::string client_id, request_id;  // key
    std::string action;                 // "cancel" | "files"
    std::string target_id;              // a case or study id
};

struct ControlReply {
    std::string client_id, request_id;  // key
    bool ok = false;
    std::string message{};
    std::vector<std::string> file_names{}, file_contents{};  // "files": RESULTS/<id>/ relative names, bytes
};

// Routing alternative (bench/bench_routing.cpp only; the service uses Job in a
// per-worker partition): a job keyed by its addressee.
struct AddressedJob {
    std::string worker_id;  // key
    Job job;
};

// FNV-1a 64 of text, as 16 lower-case hex digits (CaseDefinition::content_hash).
std::string content_hash(const std::string& text);

}  // namespace ragmop::transport
