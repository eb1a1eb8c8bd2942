// Conversions between the C++ messages and the idlc C types, and the QoS rows of the
// table in topics.hpp.
#include "codec.hpp"

#include <type_traits>

namespace ragmop::transport::detail {

namespace {

char* borrow(const std::string& s) { return const_cast<char*>(s.c_str()); }
std::string copy(const char* s) { return s ? std::string(s) : std::string(); }
double copy(double x) { return x; }

// An idlc sequence (_maximum, _length, _buffer, _release) over storage it borrows.
template <class Seq, class T>
Seq sequence_over(T* data, std::size_t n) {
    Seq seq{};
    seq._maximum = seq._length = static_cast<uint32_t>(n);
    seq._buffer = data;
    seq._release = false;
    return seq;
}

// A sequence of doubles borrowing the vector; of strings borrowing each string's bytes
// through `pointers` (the C sample's array of char*, kept in the Scratch).
template <class Seq>
Seq borrow_sequence(const std::vector<double>& v) {
    return sequence_over<Seq>(const_cast<double*>(v.data()), v.size());
}
template <class Seq>
Seq borrow_sequence(const std::vector<std::string>& v, std::vector<char*>& pointers) {
    pointers.clear();
    for (const auto& s : v) pointers.push_back(borrow(s));
    return sequence_over<Seq>(pointers.data(), pointers.size());
}

// Its elements copied out: a std::vector<double> or a std::vector<std::string>.
template <class Seq>
auto copy_sequence(const Seq& seq) {
    using Element = std::remove_cv_t<std::remove_reference_t<decltype(*seq._buffer)>>;
    using T = std::conditional_t<std::is_same_v<Element, char*>, std::string, Element>;
    std::vector<T> out;
    out.reserve(seq._length);
    for (uint32_t i = 0; i < seq._length; ++i) out.push_back(copy(seq._buffer[i]));
    return out;
}

dds_sequence_double borrow(const std::vector<double>& v) { return borrow_sequence<dds_sequence_double>(v); }

}  // namespace

// ---- QoS rows (see the table in topics.hpp) ----
TopicQos Codec<CaseRequest>::qos() { return {true, 1, 0, false}; }
TopicQos Codec<CaseReply>::qos() { return {true, 1, 1, false}; }
TopicQos Codec<CaseDefinition>::qos() { return {true, 1, 1, false}; }
TopicQos Codec<Job>::qos() { return {false, 0, 0, false}; }
TopicQos Codec<JobResult>::qos() { return {false, 0, 0, false}; }
TopicQos Codec<SampleResult>::qos() { return Codec<JobResult>::qos(); }
TopicQos Codec<WorkerStatus>::qos() { return {true, 1, 1, true}; }
TopicQos Codec<JobBatch>::qos() { return Codec<Job>::qos(); }
TopicQos Codec<ResultBatch>::qos() { return Codec<JobResult>::qos(); }
TopicQos Codec<Progress>::qos() { return {true, 8, 64, false}; }
TopicQos Codec<CaseStatus>::qos() { return {true, 1, 1, false}; }
TopicQos Codec<CaseResult>::qos() { return {true, 1, 1, false}; }
TopicQos Codec<StudyStatus>::qos() { return {true, 1, 1, false}; }
TopicQos Codec<StudyResult>::qos() { return {true, 1, 1, false}; }
TopicQos Codec<ControlRequest>::qos() { return {true, 1, 0, false}; }
TopicQos Codec<ControlReply>::qos() { return {true, 1, 1, false}; }
TopicQos Codec<AddressedJob>::qos() { return Codec<Job>::qos(); }

// ---- conversions ----
void Codec<CaseRequest>::to_c(const CaseRequest& m, C& c, Scratch&) {
    c.client_id = borrow(m.client_id);
    c.request_id = borrow(m.request_id);
    c.case_json = borrow(m.case_json);
}
CaseRequest Codec<CaseRequest>::from_c(const C& c) { return {copy(c.client_id), copy(c.request_id), copy(c.case_json)}; }

void Codec<CaseReply>::to_c(const CaseReply& m, C& c, Scratch& s) {
    c.client_id = borrow(m.client_id);
    c.request_id = borrow(m.request_id);
    c.accepted = m.accepted;
    c.case_id = borrow(m.case_id);
    c.messages = borrow_sequence<decltype(c.messages)>(m.messages, s.strings);
    c.kind = borrow(m.kind);
    c.members = borrow_sequence<decltype(c.members)>(m.members, s.more_strings);
}
CaseReply Codec<CaseReply>::from_c(const C& c) {
    CaseReply m{copy(c.client_id),      copy(c.request_id), c.accepted, copy(c.case_id),
                copy_sequence(c.messages), copy(c.kind),       copy_sequence(c.members)};
    if (m.kind.empty()) m.kind = "case";  // from a writer that predates the field
    return m;
}

void Codec<CaseDefinition>::to_c(const CaseDefinition& m, C& c, Scratch&) {
    c.case_id = borrow(m.case_id);
    c.content_hash = borrow(m.content_hash);
    c.case_json = borrow(m.case_json);
}
CaseDefinition Codec<CaseDefinition>::from_c(const C& c) {
    return {copy(c.case_id), copy(c.content_hash), copy(c.case_json)};
}

void Codec<Job>::to_c(const Job& m, C& c, Scratch&) {
    c.session = m.session;
    c.job_id = m.job_id;
    c.attempt = m.attempt;
    c.case_id = borrow(m.case_id);
    c.content_hash = borrow(m.content_hash);
    c.parameters = borrow(m.parameters);
}
Job Codec<Job>::from_c(const C& c) {
    return {c.session, c.job_id, c.attempt, copy(c.case_id), copy(c.content_hash), copy_sequence(c.parameters)};
}

void Codec<JobResult>::to_c(const JobResult& m, C& c, Scratch&) {
    static const std::vector<double> none;
    c.session = m.session;
    c.job_id = m.job_id;
    c.attempt = m.attempt;
    c.worker_id = borrow(m.worker_id);
    c.ok = m.ok;
    c.failure = borrow(m.failure);
    c.payoff = m.payoff;
    c.constraints = borrow(m.constraints);
    c.has_last_burn_partials = m.last_burn_partials.has_value();
    c.last_burn_partials = borrow(m.last_burn_partials ? *m.last_burn_partials : none);
    c.wall_time_s = m.wall_time_s;
}
JobResult Codec<JobResult>::from_c(const C& c) {
    JobResult m;
    m.session = c.session;
    m.job_id = c.job_id;
    m.attempt = c.attempt;
    m.worker_id = copy(c.worker_id);
    m.ok = c.ok;
    m.failure = copy(c.failure);
    m.payoff = c.payoff;
    m.constraints = copy_sequence(c.constraints);
    if (c.has_last_burn_partials) m.last_burn_partials = copy_sequence(c.last_burn_partials);
    m.wall_time_s = c.wall_time_s;
    return m;
}

void Codec<SampleResult>::to_c(const SampleResult& m, C& c, Scratch&) {
    c.session = m.session;
    c.job_id = m.job_id;
    c.attempt = m.attempt;
    c.worker_id = borrow(m.worker_id);
    c.ok = m.ok;
    c.failure = borrow(m.failure);
    c.status = borrow(m.status);
    c.reason = borrow(m.reason);
    c.flown = m.flown;
    c.reached_orbit = m.reached_orbit;
    c.time_s = m.time_s;
    c.altitude_m = m.altitude_m;
    c.inertial_velocity_m_s = m.inertial_velocity_m_s;
    c.flight_path_deg = m.flight_path_deg;
    c.radius_m = m.radius_m;
    c.inclination_deg = m.inclination_deg;
    c.perigee_altitude_m = m.perigee_altitude_m;
    c.apogee_altitude_m = m.apogee_altitude_m;
    c.eccentricity = m.eccentricity;
    c.final_mass_kg = m.final_mass_kg;
    c.payload_kg = m.payload_kg;
    c.max_q_Pa = m.max_q_Pa;
    c.max_q_alpha_Pa_deg = m.max_q_alpha_Pa_deg;
    c.max_acceleration_g = m.max_acceleration_g;
    c.terminal_errors = borrow(m.terminal_errors);
    c.velocity_shortfall_m_s = m.velocity_shortfall_m_s;
    c.propellant_margin_kg = m.propellant_margin_kg;
    c.iterations = m.iterations;
    c.trajectories = m.trajectories;
    c.history_time_s = borrow(m.history_time_s);
    c.history_altitude_m = borrow(m.history_altitude_m);
    c.history_q_Pa = borrow(m.history_q_Pa);
    c.wall_time_s = m.wall_time_s;
    c.history_q_alpha_Pa_deg = borrow(m.history_q_alpha_Pa_deg);
    c.history_acceleration_g = borrow(m.history_acceleration_g);
}
SampleResult Codec<SampleResult>::from_c(const C& c) {
    SampleResult m;
    m.session = c.session;
    m.job_id = c.job_id;
    m.attempt = c.attempt;
    m.worker_id = copy(c.worker_id);
    m.ok = c.ok;
    m.failure = copy(c.failure);
    m.status = copy(c.status);
    m.reason = copy(c.reason);
    m.flown = c.flown;
    m.reached_orbit = c.reached_orbit;
    m.time_s = c.time_s;
    m.altitude_m = c.altitude_m;
    m.inertial_velocity_m_s = c.inertial_velocity_m_s;
    m.flight_path_deg = c.flight_path_deg;
    m.radius_m = c.radius_m;
    m.inclination_deg = c.inclination_deg;
    m.perigee_altitude_m = c.perigee_altitude_m;
    m.apogee_altitude_m = c.apogee_altitude_m;
    m.eccentricity = c.eccentricity;
    m.final_mass_kg = c.final_mass_kg;
    m.payload_kg = c.payload_kg;
    m.max_q_Pa = c.max_q_Pa;
    m.max_q_alpha_Pa_deg = c.max_q_alpha_Pa_deg;
    m.max_acceleration_g = c.max_acceleration_g;
    m.terminal_errors = copy_sequence(c.terminal_errors);
    m.velocity_shortfall_m_s = c.velocity_shortfall_m_s;
    m.propellant_margin_kg = c.propellant_margin_kg;
    m.iterations = c.iterations;
    m.trajectories = c.trajectories;
    m.history_time_s = copy_sequence(c.history_time_s);
    m.history_altitude_m = copy_sequence(c.history_altitude_m);
    m.history_q_Pa = copy_sequence(c.history_q_Pa);
    m.wall_time_s = c.wall_time_s;
    m.history_q_alpha_Pa_deg = copy_sequence(c.history_q_alpha_Pa_deg);
    m.history_acceleration_g = copy_sequence(c.history_acceleration_g);
    return m;
}

void Codec<WorkerStatus>::to_c(const WorkerStatus& m, C& c, Scratch&) {
    c.worker_id = borrow(m.worker_id);
    c.host = borrow(m.host);
    c.pid = m.pid;
    c.slots = m.slots;
    c.free_slots = m.free_slots;
    c.jobs_received = m.jobs_received;
    c.jobs_done = m.jobs_done;
    c.job_writers = m.job_writers;
    c.result_readers = m.result_readers;
}
WorkerStatus Codec<WorkerStatus>::from_c(const C& c) {
    return {copy(c.worker_id), copy(c.host),   c.pid,         c.slots,         c.free_slots,
            c.jobs_received,   c.jobs_done,    c.job_writers, c.result_readers};
}

// A batch's elements: each converted by its own codec into C samples the batch's
// sequence borrows (kept in the Scratch with whatever they borrow in turn).
template <class M, class Seq>
Seq borrow_elements(const std::vector<M>& v, Scratch& s) {
    using C = typename Codec<M>::C;
    auto storage = std::make_shared<std::vector<C>>(v.size());
    for (std::size_t i = 0; i < v.size(); ++i) Codec<M>::to_c(v[i], (*storage)[i], s);
    s.elements.push_back(storage);
    return sequence_over<Seq>(storage->data(), storage->size());
}
template <class M, class Seq>
std::vector<M> copy_elements(const Seq& seq) {
    std::vector<M> out;
    out.reserve(seq._length);
    for (uint32_t i = 0; i < seq._length; ++i) out.push_back(Codec<M>::from_c(seq._buffer[i]));
    return out;
}

void Codec<JobBatch>::to_c(const JobBatch& m, C& c, Scratch& s) {
    c.jobs = borrow_elements<Job, decltype(c.jobs)>(m.jobs, s);
}
JobBatch Codec<JobBatch>::from_c(const C& c) { return {copy_elements<Job>(c.jobs)}; }

void Codec<ResultBatch>::to_c(const ResultBatch& m, C& c, Scratch& s) {
    c.worker_id = borrow(m.worker_id);
    c.free_slots = m.free_slots;
    c.jobs_received = m.jobs_received;
    c.jobs_done = m.jobs_done;
    c.results = borrow_elements<JobResult, decltype(c.results)>(m.results, s);
    c.samples = borrow_elements<SampleResult, decltype(c.samples)>(m.samples, s);
}
ResultBatch Codec<ResultBatch>::from_c(const C& c) {
    ResultBatch m;
    m.worker_id = copy(c.worker_id);
    m.free_slots = c.free_slots;
    m.jobs_received = c.jobs_received;
    m.jobs_done = c.jobs_done;
    m.results = copy_elements<JobResult>(c.results);
    m.samples = copy_elements<SampleResult>(c.samples);
    return m;
}

void Codec<Progress>::to_c(const Progress& m, C& c, Scratch&) {
    c.case_id = borrow(m.case_id);
    c.iteration = m.iteration;
    c.step_kind = borrow(m.step_kind);
    c.payoff = m.payoff;
    c.worst_error_in_end = m.worst_error_in_end;
    c.max_pcon = m.max_pcon;
    c.qy = m.qy;
    c.e2 = m.e2;
    c.trajectories = m.trajectories;
    c.max_iterations = m.max_iterations;
    c.sqp = m.sqp;
    c.optimality = m.optimality;
    c.payoff_unit = borrow(m.payoff_unit);
    c.start = m.start;
}
Progress Codec<Progress>::from_c(const C& c) {
    return {copy(c.case_id), c.iteration, copy(c.step_kind), c.payoff, c.worst_error_in_end,
            c.max_pcon, c.qy, c.e2, c.trajectories, c.max_iterations, c.sqp, c.optimality,
            copy(c.payoff_unit), c.start};
}

void Codec<CaseStatus>::to_c(const CaseStatus& m, C& c, Scratch&) {
    c.case_id = borrow(m.case_id);
    c.name = borrow(m.name);
    c.state = borrow(m.state);
    c.iteration = m.iteration;
    c.payoff = m.payoff;
    c.message = borrow(m.message);
    c.study_id = borrow(m.study_id);
    c.submitted_unix_s = m.submitted_unix_s;
}
CaseStatus Codec<CaseStatus>::from_c(const C& c) {
    return {copy(c.case_id), copy(c.name),     copy(c.state),    c.iteration,
            c.payoff,        copy(c.message), copy(c.study_id), c.submitted_unix_s};
}

void Codec<CaseResult>::to_c(const CaseResult& m, C& c, Scratch&) {
    c.case_id = borrow(m.case_id);
    c.exit_code = m.exit_code;
    c.status = borrow(m.status);
    c.summary_json = borrow(m.summary_json);
}
CaseResult Codec<CaseResult>::from_c(const C& c) {
    return {copy(c.case_id), c.exit_code, copy(c.status), copy(c.summary_json)};
}

void Codec<StudyStatus>::to_c(const StudyStatus& m, C& c, Scratch&) {
    c.study_id = borrow(m.study_id);
    c.name = borrow(m.name);
    c.state = borrow(m.state);
    c.cases = m.cases;
    c.finished = m.finished;
    c.converged = m.converged;
    c.message = borrow(m.message);
    c.submitted_unix_s = m.submitted_unix_s;
}
StudyStatus Codec<StudyStatus>::from_c(const C& c) {
    return {copy(c.study_id), copy(c.name),    copy(c.state),  c.cases,
            c.finished,       c.converged,     copy(c.message), c.submitted_unix_s};
}

void Codec<StudyResult>::to_c(const StudyResult& m, C& c, Scratch&) {
    c.study_id = borrow(m.study_id);
    c.exit_code = m.exit_code;
    c.study_json = borrow(m.study_json);
    c.study_csv = borrow(m.study_csv);
}
StudyResult Codec<StudyResult>::from_c(const C& c) {
    return {copy(c.study_id), c.exit_code, copy(c.study_json), copy(c.study_csv)};
}

void Codec<ControlRequest>::to_c(const ControlRequest& m, C& c, Scratch&) {
    c.client_id = borrow(m.client_id);
    c.request_id = borrow(m.request_id);
    c.action = borrow(m.action);
    c.target_id = borrow(m.target_id);
}
ControlRequest Codec<ControlRequest>::from_c(const C& c) {
    return {copy(c.client_id), copy(c.request_id), copy(c.action), copy(c.target_id)};
}

void Codec<ControlReply>::to_c(const ControlReply& m, C& c, Scratch& s) {
    c.client_id = borrow(m.client_id);
    c.request_id = borrow(m.request_id);
    c.ok = m.ok;
    c.message = borrow(m.message);
    c.file_names = borrow_sequence<decltype(c.file_names)>(m.file_names, s.strings);
    c.file_contents = borrow_sequence<decltype(c.file_contents)>(m.file_contents, s.more_strings);
}
ControlReply Codec<ControlReply>::from_c(const C& c) {
    return {copy(c.client_id), copy(c.request_id), c.ok, copy(c.message), copy_sequence(c.file_names),
            copy_sequence(c.file_contents)};
}

void Codec<AddressedJob>::to_c(const AddressedJob& m, C& c, Scratch&) {
    c.worker_id = borrow(m.worker_id);
    c.session = m.job.session;
    c.job_id = m.job.job_id;
    c.attempt = m.job.attempt;
    c.case_id = borrow(m.job.case_id);
    c.content_hash = borrow(m.job.content_hash);
    c.parameters = borrow(m.job.parameters);
}
AddressedJob Codec<AddressedJob>::from_c(const C& c) {
    return {copy(c.worker_id),
            {c.session, c.job_id, c.attempt, copy(c.case_id), copy(c.content_hash), copy_sequence(c.parameters)}};
}

}  // namespace ragmop::transport::detail

namespace ragmop::transport {

std::string content_hash(const std::string& text) {
    std::uint64_t h = 1469598103934665603ULL;
    for (unsigned char ch : text) {
        h ^= ch;
        h *= 1099511628211ULL;
    }
    static const char* digits = "0123456789abcdef";
    std::string out(16, '0');
    for (int i = 15; i >= 0; --i, h >>= 4) out[static_cast<std::size_t>(i)] = digits[h & 0xf];
    return out;
}

}  // namespace ragmop::transport
