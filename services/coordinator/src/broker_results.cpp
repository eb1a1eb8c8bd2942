// The broker's result intake: a result is accepted only for the live (session, job,
// attempt) from the participant it was sent to; a verified job waits for its second
// flight; a disputed or unchecked one goes to the referee (settle).
#include "broker_impl.hpp"

#include <cstring>

#include "ragmop/core/number_text.hpp"
#include "ragmop/dispersion_wire/sample_wire.hpp"

namespace ragmop::coordinator {

namespace {
bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
    return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
}
// What a flight computes (not who flew it, when, or how long it took).
bool same_bits(const JobResult& a, const JobResult& b) {
    return a.ok == b.ok && a.failure == b.failure && same_bits(a.payoff, b.payoff) &&
           same_bits(a.constraints, b.constraints) &&
           a.last_burn_partials.has_value() == b.last_burn_partials.has_value() &&
           (!a.last_burn_partials || same_bits(*a.last_burn_partials, *b.last_burn_partials));
}
}  // namespace

bool same_bits(const Reply& a, const Reply& b) {
    if (a.sample.has_value() != b.sample.has_value()) return false;
    if (a.sample) return dispersion_wire::same_outcome(*a.sample, *b.sample);
    return same_bits(a.job, b.job);
}

Reply reply_of(SampleResult s) {
    Reply r;
    r.job.session = s.session;
    r.job.job_id = s.job_id;
    r.job.attempt = s.attempt;
    r.job.worker_id = s.worker_id;
    r.job.ok = s.ok;
    r.job.failure = s.failure;
    r.job.wall_time_s = s.wall_time_s;
    r.sample = std::move(s);
    return r;
}

// Caller holds mutex. Hands an accepted result to its case and forgets the job.
void JobBroker::Impl::deliver(std::map<std::uint64_t, JobRecord>::iterator it, Arrival a) {
    CaseQueue* q = it->second.queue;
    a.index = it->second.index;
    a.job = it->second.job;
    q->arrived.push_back(std::move(a));
    q->cv.notify_all();
    jobs.erase(it);
    ++counters.accepted;
}

void JobBroker::Impl::on_results() {
    for (auto& s : result_reader.take()) {
        if (!s.valid) continue;
        note_credit(s.data, s.origin);
        for (auto& r : s.data.results) on_reply(Reply{std::move(r), std::nullopt}, s.origin);
        for (auto& r : s.data.samples) on_reply(reply_of(std::move(r)), s.origin);
    }
}

void JobBroker::Impl::on_reply(Reply reply, const std::string& origin) {
    {
        const JobResult& r = reply.job;
        auto it = jobs.find(r.job_id);
        if (r.session != session || it == jobs.end() || it->second.job.attempt != r.attempt ||
            it->second.worker.empty()) {
            ++counters.ignored;
            // Another session's results are its business; ours are late or duplicated
            // (a hung worker that woke up, a re-dispatched job answered twice).
            if (r.session == session) {
                // A late answer from the worker itself still shows it is alive: it
                // ends its probation (not its timeouts).
                auto late = workers.find(r.worker_id);
                if (late != workers.end() && (late->second.origin.empty() || late->second.origin == origin))
                    ++late->second.answered;
                const std::string why = it == jobs.end()          ? "job already answered or case over"
                                        : it->second.worker.empty() ? "job queued for re-dispatch"
                                                                    : "live attempt is " + std::to_string(it->second.job.attempt);
                log("stale result ignored: job " + std::to_string(r.job_id) + " attempt " +
                    std::to_string(r.attempt) + " from worker " + r.worker_id + " (" + why + ")");
            }
            return;
        }
        JobRecord& rec = it->second;
        auto w = workers.find(rec.worker);
        // Only the participant the job was sent to may answer it, under its own id.
        const std::string expected = w != workers.end() ? w->second.origin : std::string();
        const bool from_worker = r.worker_id == rec.worker && (expected.empty() || origin == expected);
        if (!from_worker) {
            ++counters.ignored;
            ++counters.impostor_results;
            log("result for job " + std::to_string(r.job_id) + " claiming worker " + r.worker_id +
                " from participant " + (origin.empty() ? std::string("?") : origin) +
                " refused: the job was sent to worker " + rec.worker + " (participant " +
                (expected.empty() ? std::string("?") : expected) + ")");
            return;
        }
        if (w != workers.end()) {
            w->second.in_flight.erase(r.job_id);
            w->second.timeouts = 0;
            ++w->second.answered;
        }
        note_wall_time(r.wall_time_s);
        if (rec.verify && !rec.first) {
            rec.first = reply;
            rec.first_worker = rec.worker;
            if (w != workers.end()) {
                rec.first_origin = w->second.origin;
                rec.first_host = w->second.status.host;
            }
            if (verifier_exists(rec)) {
                // The second flight, on another worker (dispatch skips first_worker).
                rec.worker.clear();
                ++rec.job.attempt;
                rec.queue->pending.push_front(r.job_id);
                return;
            }
            Arrival a;
            a.result = std::move(reply);
            a.worker = rec.first_worker;
            a.check = true;
            deliver(it, std::move(a));
            return;
        }
        Arrival a;
        if (rec.first) {
            ++counters.verified;
            a.result = *rec.first;
            a.worker = rec.first_worker;
            a.second_worker = rec.worker;
            a.check = !same_bits(*rec.first, reply);
            if (a.check) {
                ++counters.mismatches;
                log("job " + std::to_string(r.job_id) + " of case " + rec.queue->case_id + ": worker " +
                    rec.first_worker + " and worker " + rec.worker + " disagree; the coordinator referees");
            }
            a.second = std::move(reply);
        } else {
            a.result = std::move(reply);  // the last use of r
            a.worker = rec.worker;
        }
        deliver(it, std::move(a));
    }
}

// On a case's thread, without the lock: the referee's flight decides a disputed or
// unchecked job; every worker whose bits differ from it is quarantined.
Reply JobBroker::Impl::settle(Arrival& a) {
    std::optional<Reply> ref;
    if (a.result.sample) {
        if (options.sample_referee)
            if (auto s = options.sample_referee(a.job)) ref = reply_of(*s);
    } else if (options.referee) {
        if (auto r = options.referee(a.job)) ref = Reply{*r, std::nullopt};
    }
    if (!ref) {
        std::lock_guard<std::mutex> lock(mutex);
        log("job " + std::to_string(a.job.job_id) + " of case " + a.job.case_id +
            " cannot be verified (no referee for the case); the first worker's result is used");
        return a.result;
    }
    for (JobResult* h : {&ref->job}) {
        h->session = a.result.job.session;
        h->job_id = a.result.job.job_id;
        h->attempt = a.result.job.attempt;
        h->worker_id = "coordinator";
    }
    if (ref->sample) {
        ref->sample->session = a.result.job.session;
        ref->sample->job_id = a.result.job.job_id;
        ref->sample->attempt = a.result.job.attempt;
        ref->sample->worker_id = "coordinator";
    }
    std::lock_guard<std::mutex> lock(mutex);
    if (!a.second) ++counters.verified;
    auto judge = [&](const std::string& worker, const Reply& r) {
        if (same_bits(r, *ref)) return;
        if (!a.second) ++counters.mismatches;
        const std::string what =
            r.sample ? "payload " + exact_number(r.sample->payload_kg) + " kg vs " +
                           exact_number(ref->sample ? ref->sample->payload_kg : 0.0) + " kg"
                     : "payoff " + exact_number(r.job.payoff) + " vs " + exact_number(ref->job.payoff);
        quarantine(worker, "its result for job " + std::to_string(a.job.job_id) + " of case " + a.job.case_id +
                               " differs from the coordinator's own flight (" + what + ")");
    };
    judge(a.worker, a.result);
    if (a.second) judge(a.second_worker, *a.second);
    return *ref;
}

}  // namespace ragmop::coordinator
