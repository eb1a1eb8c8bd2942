// Typed writers and readers for the service topics, and the QoS each topic runs with.
//
// QoS table (all RELIABLE; max blocking time 10 s; types in idl/ragmop.idl):
//
// | topic                  | durability      | history (writer / reader) | other                          |
// |------------------------|-----------------|---------------------------|--------------------------------|
// | ragmop_CaseRequest     | TRANSIENT_LOCAL | KEEP_LAST 1 / KEEP_ALL    | a submit that starts before the coordinator is still heard |
// | ragmop_CaseReply       | TRANSIENT_LOCAL | KEEP_LAST 1 / KEEP_LAST 1 | client filters on client_id    |
// | ragmop_CaseDefinition  | TRANSIENT_LOCAL | KEEP_LAST 1 / KEEP_LAST 1 | late workers get live cases; disposed at case end |
// | ragmop_Job             | VOLATILE        | KEEP_ALL / KEEP_ALL       | PARTITION "ragmop.worker.<id>": one writer per worker |
// | ragmop_JobResult       | VOLATILE        | KEEP_ALL / KEEP_ALL       |                                |
// | ragmop_SampleResult    | VOLATILE        | KEEP_ALL / KEEP_ALL       | open-loop dispersion samples |
// | ragmop_JobBatch        | VOLATILE        | KEEP_ALL / KEEP_ALL       | what the service sends: the jobs of one dispatch round, partition as ragmop_Job |
// | ragmop_ResultBatch     | VOLATILE        | KEEP_ALL / KEEP_ALL       | what workers answer: results and samples, with the credit state |
// | ragmop_WorkerStatus    | TRANSIENT_LOCAL | KEEP_LAST 1 / KEEP_LAST 1 | LIVELINESS AUTOMATIC, lease 3 s (dead worker -> NOT_ALIVE) |
// | ragmop_Progress        | TRANSIENT_LOCAL | KEEP_LAST 8 / KEEP_LAST 64| a late watcher sees the last lines |
// | ragmop_CaseStatus      | TRANSIENT_LOCAL | KEEP_LAST 1 / KEEP_LAST 1 | `ragmop cases`                 |
// | ragmop_CaseResult      | TRANSIENT_LOCAL | KEEP_LAST 1 / KEEP_LAST 1 | `submit --wait` after the end still gets it |
// | ragmop_StudyStatus     | TRANSIENT_LOCAL | KEEP_LAST 1 / KEEP_LAST 1 | `ragmop studies`               |
// | ragmop_StudyResult     | TRANSIENT_LOCAL | KEEP_LAST 1 / KEEP_LAST 1 | `ragmop fetch`: every stored study, republished at start |
// | ragmop_ControlRequest  | TRANSIENT_LOCAL | KEEP_LAST 1 / KEEP_ALL    | `ragmop cancel`, the files of `fetch` / `submit --out` |
// | ragmop_ControlReply    | TRANSIENT_LOCAL | KEEP_LAST 1 / KEEP_LAST 1 | client filters on client_id; the coordinator disposes all but its last 16 |
// | ragmop_AddressedJob    | VOLATILE        | KEEP_ALL / KEEP_ALL       | bench only: key worker_id + reader topic filter (below) |
//
// Job addressing: a per-worker PARTITION rather than a worker key plus a reader-side
// filter. Measured (bench/bench_routing.cpp; ragmop_bench --benchmark_filter=Routing,
// three runs, 2-core VM, Cyclone 0.10.2): with a keyed topic and a topic filter
// (transport/addressed_job.hpp) the writer matches every worker and sends each job to
// all N; N-1 of them are deserialised and dropped by the filter in the other worker
// processes. With partitions the job writer matches one reader and nothing reaches the
// others. Medians with N worker processes on loopback, partition vs filter:
//   round trip (one job + result):  N=1  89 vs 102 us   N=8  183 vs 277 us
//   throughput (512-job batches):   N=1  48 vs  51 kjobs/s   N=8  34 vs 9.4 kjobs/s
// Equal at one worker, the filter falls behind from two on, so partitions stay. Cost:
// one writer per worker and a discovery round-trip before the first job (the
// coordinator waits for the match).
//
// Writers of keyed topics auto-dispose their instances when deleted (a worker that
// exits cleanly disposes its status; a killed one loses liveliness).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "ragmop/transport/domain.hpp"
#include "ragmop/transport/messages.hpp"

namespace ragmop::transport {

enum class InstanceState { Alive, Disposed, NoWriters };

template <class M>
struct Sample {
    M data;             // key fields only when !valid
    bool valid = true;  // false: an instance-state change without data
    InstanceState state = InstanceState::Alive;
    // The DDS participant that wrote it (its GUID prefix in hex), from the sample's
    // publication handle: what a message's own id fields claim is not evidence, the
    // writer's participant is (a stranger could take a worker's id or forge a
    // coordinator's results). Empty when DDS no longer knows the writer.
    std::string origin;
};

// The partition a worker's jobs travel in.
std::string worker_partition(const std::string& worker_id);

template <class M>
class Writer {
public:
    explicit Writer(Domain& domain, const std::string& partition = "");
    ~Writer();
    Writer(Writer&&) noexcept;
    Writer& operator=(Writer&&) noexcept;

    void write(const M& message);
    void dispose(const M& message);  // by key
    int matched_readers() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

template <class M>
class Reader {
public:
    explicit Reader(Domain& domain, const std::string& partition = "");
    ~Reader();
    Reader(Reader&&) noexcept;
    Reader& operator=(Reader&&) noexcept;

    std::vector<Sample<M>> take(std::size_t max_samples = 256);
    int matched_writers() const;
    // The participants (as Sample::origin) of the writers matched now.
    std::vector<std::string> writer_origins();
    std::int32_t condition() const;  // a read condition for Waiter::attach

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace ragmop::transport
