// libFuzzer target: the DDS message decoders. A received sample goes through Cyclone's
// CDR validation (dds_stream_normalize_data, what Cyclone runs on every sample off the
// wire), deserialisation into the idlc C type (dds_stream_read) and
// services/transport/src/codec.cpp's from_c into the C++ message. Input: byte 0 picks
// the message type (low 4 bits), XCDR2 (bit 4) and a byte-swapped body (bit 5); the rest
// is the CDR body. Checked property: a decoded message re-encodes (to_c, dds_stream_write)
// to bytes that decode and re-encode to the same bytes (codec.cpp loses nothing).
#include <cstddef>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <dds/dds.h>
#include <dds/ddsi/ddsi_cdrstream.h>

#include "codec.hpp"

namespace {

using namespace ragmop::transport;
using namespace ragmop::transport::detail;

// CDR bytes of a message (the writer's side).
template <class M>
std::vector<unsigned char> encode(const M& m, std::uint32_t xcdr) {
    typename Codec<M>::C c{};
    Scratch s;
    Codec<M>::to_c(m, c, s);
    dds_ostream_t os;
    dds_ostream_init(&os, 0, xcdr);
    (void)dds_stream_write(&os, reinterpret_cast<const char*>(&c), Codec<M>::descriptor()->m_ops);
    std::vector<unsigned char> out(os.m_buffer, os.m_buffer + os.m_index);
    dds_ostream_fini(&os);
    return out;
}

// The reader's side: false when Cyclone rejects the bytes.
template <class M>
bool decode(std::vector<unsigned char> bytes, bool bswap, std::uint32_t xcdr, M& out) {
    const dds_topic_descriptor_t* d = Codec<M>::descriptor();
    bytes.resize(bytes.size() + 8, 0);  // room for alignment padding past a short body
    const auto size = static_cast<std::uint32_t>(bytes.size() - 8);
    std::uint32_t off = 0;
    if (dds_stream_normalize_data(reinterpret_cast<char*>(bytes.data()), &off, size, bswap, xcdr, d->m_ops) == nullptr)
        return false;
    typename Codec<M>::C c{};
    dds_istream_t is;
    dds_istream_init(&is, size, bytes.data(), xcdr);
    (void)dds_stream_read(&is, reinterpret_cast<char*>(&c), d->m_ops);
    out = Codec<M>::from_c(c);
    dds_stream_free_sample(&c, d->m_ops);
    dds_istream_fini(&is);
    return true;
}

template <class M>
void run(const std::uint8_t* data, std::size_t size, bool bswap, std::uint32_t xcdr) {
    M first;
    if (!decode(std::vector<unsigned char>(data, data + size), bswap, xcdr, first)) return;
    const auto bytes = encode(first, xcdr);
    M second;
    if (!decode(bytes, false, xcdr, second)) std::abort();  // our own encoding refused
    if (encode(second, xcdr) != bytes) std::abort();         // the codec changed the message
}

// Seeds: one realistic message of each type, XCDR1 and XCDR2, as the writers send them.
template <class M>
void seed(const std::string& dir, int index, const M& m) {
    for (std::uint32_t xcdr : {1u, 2u}) {
        std::vector<unsigned char> bytes{static_cast<unsigned char>(index | (xcdr == 2 ? 0x10 : 0))};
        const auto body = encode(m, xcdr);
        bytes.insert(bytes.end(), body.begin(), body.end());
        std::ofstream(dir + "/" + Codec<M>::topic() + "-xcdr" + std::to_string(xcdr), std::ios::binary)
            .write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    }
}

void write_seeds(const std::string& dir) {
    std::ifstream in(std::string(RAGMOP_SOURCE_DIR) + "/configs/cases/two-stage-demo.json");
    const std::string demo(std::istreambuf_iterator<char>(in), {});
    const Job job{7, 42, 1, "two-stage-demo-1", content_hash(demo), {120.5, -3.25, 1e-3, 0.0}};
    seed(dir, 0, CaseRequest{"host-123-abc", "1", demo});
    seed(dir, 1, CaseReply{"host-123-abc", "1", false, "", {"/stages/0/mass_kg: must be > 0 (got -1)"}, "study",
                           {"grid-1.a", "grid-1.b"}});
    seed(dir, 2, CaseDefinition{"two-stage-demo-1", content_hash(demo), demo});
    seed(dir, 3, job);
    seed(dir, 4, JobResult{7, 42, 1, "w1", true, "", 5594.6, {1.0, -2.0, 3e-9}, std::vector<double>{0.5, 0.25}, 0.8});
    seed(dir, 5, WorkerStatus{"w1", "host", 123, 4, 2, 10, 8, 1, 1});
    seed(dir, 6, Progress{"two-stage-demo-1", 3, "optimization", 5594.6, 0.01, 0.2, 0.5, 1e-4, 60});
    seed(dir, 7, CaseStatus{"two-stage-demo-1", "two-stage demo", "running", 3, 5594.6, "", ""});
    seed(dir, 8, CaseResult{"two-stage-demo-1", 0, "converged", "{\"status\": \"converged\"}"});
    seed(dir, 9, StudyStatus{"grid-1", "grid", "running", 6, 2, 2, ""});
    seed(dir, 10, StudyResult{"grid-1", 0, "{\"cases\": []}", "case,status\na,converged\n"});
    seed(dir, 11, AddressedJob{"w1", job});
    SampleResult sample;
    sample.session = 7;
    sample.job_id = 43;
    sample.worker_id = "w1";
    sample.ok = sample.flown = sample.reached_orbit = true;
    sample.status = "completed";
    sample.time_s = 480.25;
    sample.inertial_velocity_m_s = 7842.5;
    sample.perigee_altitude_m = 92600.0;
    sample.terminal_errors = {0.5, -1e-3};
    sample.propellant_margin_kg = std::nan("");
    sample.trajectories = 1;
    sample.history_time_s = {0.0, 10.0, 20.0};
    sample.history_altitude_m = {0.0, 1500.0, 6000.0};
    sample.history_q_Pa = {0.0, 9000.0, 30000.0};
    sample.history_q_alpha_Pa_deg = {0.0, -40000.0, 143640.0};
    sample.history_acceleration_g = {1.4, 2.2, 3.0};
    seed(dir, 12, sample);
    seed(dir, 13, JobBatch{{job, Job{7, 44, 0, "two-stage-demo-1", content_hash(demo), {121.0, -3.0, 2e-3, 0.5}}}});
    ResultBatch batch;
    batch.worker_id = "w1";
    batch.free_slots = 3;
    batch.jobs_received = 12;
    batch.jobs_done = 10;
    batch.results = {JobResult{7, 42, 1, "w1", true, "", 5594.6, {1.0, -2.0}, std::nullopt, 0.8}};
    batch.samples = {sample, sample};
    seed(dir, 14, batch);
}

}  // namespace

// RAGMOP_FUZZ_WRITE_SEEDS=DIR fuzz_dds_messages: write the seeds to DIR and exit (how
// tests/fuzz/corpus/dds_messages was made).
extern "C" int LLVMFuzzerInitialize(int*, char***) {
    if (const char* dir = std::getenv("RAGMOP_FUZZ_WRITE_SEEDS")) {
        write_seeds(dir);
        std::exit(0);
    }
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size < 1 || size > (1u << 20)) return 0;
    const std::uint8_t sel = data[0];
    const bool bswap = (sel & 0x20) != 0;
    const std::uint32_t xcdr = (sel & 0x10) ? 2 : 1;
    ++data;
    --size;
    switch (sel & 0x0f) {
        case 0: run<CaseRequest>(data, size, bswap, xcdr); break;
        case 1: run<CaseReply>(data, size, bswap, xcdr); break;
        case 2: run<CaseDefinition>(data, size, bswap, xcdr); break;
        case 3: run<Job>(data, size, bswap, xcdr); break;
        case 4: run<JobResult>(data, size, bswap, xcdr); break;
        case 5: run<WorkerStatus>(data, size, bswap, xcdr); break;
        case 6: run<Progress>(data, size, bswap, xcdr); break;
        case 7: run<CaseStatus>(data, size, bswap, xcdr); break;
        case 8: run<CaseResult>(data, size, bswap, xcdr); break;
        case 9: run<StudyStatus>(data, size, bswap, xcdr); break;
        case 10: run<StudyResult>(data, size, bswap, xcdr); break;
        case 11: run<AddressedJob>(data, size, bswap, xcdr); break;
        case 12: run<SampleResult>(data, size, bswap, xcdr); break;
        case 13: run<JobBatch>(data, size, bswap, xcdr); break;
        case 14: run<ResultBatch>(data, size, bswap, xcdr); break;
        default: break;
    }
    return 0;
}
