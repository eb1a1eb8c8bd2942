// Internal: per message type, its idlc C type, topic name and QoS row, and the
// conversions. to_c borrows the C++ message's storage (valid while both live).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "dds_entity.hpp"
#include "ragmop.h"
#include "ragmop/transport/messages.hpp"

namespace ragmop::transport::detail {

struct TopicQos {
    bool transient_local = false;
    int writer_depth = 0;  // 0 = KEEP_ALL
    int reader_depth = 0;
    bool liveliness = false;  // AUTOMATIC, 3 s lease
};

// Sets reliability, durability, history and liveliness of a row (topics.cpp).
void apply_qos(const TopicQos& row, bool writer, dds_qos_t* q);

// Pointers the C sample borrows beyond the message itself (sequences of strings).
struct Scratch {
    std::vector<char*> strings;
    std::vector<char*> more_strings;
    std::vector<std::shared_ptr<void>> elements;  // a batch's C elements (JobBatch, ResultBatch)
};

template <class M>
struct Codec;

#define RAGMOP_CODEC(M)                                                       \
    template <>                                                               \
    struct Codec<M> {                                                         \
        using C = ragmop_msg_##M;                                             \
        static const dds_topic_descriptor_t* descriptor() { return &ragmop_msg_##M##_desc; } \
        static const char* topic() { return "ragmop_" #M; }                   \
        static TopicQos qos();                                                \
        static void to_c(const M& m, C& c, Scratch& s);                       \
        static M from_c(const C& c);                                          \
    };

RAGMOP_CODEC(CaseRequest)
RAGMOP_CODEC(CaseReply)
RAGMOP_CODEC(CaseDefinition)
RAGMOP_CODEC(Job)
RAGMOP_CODEC(JobResult)
RAGMOP_CODEC(SampleResult)
RAGMOP_CODEC(WorkerStatus)
RAGMOP_CODEC(JobBatch)
RAGMOP_CODEC(ResultBatch)
RAGMOP_CODEC(Progress)
RAGMOP_CODEC(CaseStatus)
RAGMOP_CODEC(CaseResult)
RAGMOP_CODEC(StudyStatus)
RAGMOP_CODEC(StudyResult)
RAGMOP_CODEC(ControlRequest)
RAGMOP_CODEC(ControlReply)
RAGMOP_CODEC(AddressedJob)
#undef RAGMOP_CODEC

}  // namespace ragmop::transport::detail
