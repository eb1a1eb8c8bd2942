// Routing alternative, for measurement only (bench/bench_routing.cpp): jobs on the keyed
// topic ragmop_AddressedJob (idl/ragmop.idl, last section), one writer for all workers,
// each worker reading through a filter that accepts only samples addressed to it.
//
// The filter is a Cyclone 0.10 topic filter (dds_set_topic_filter_and_arg) on a topic
// entity of the reader's own: Cyclone evaluates it where the sample is stored into the
// reader's history, i.e. after it has been sent to and received by the reader's
// participant. The counters make that visible: every evaluation is one sample that
// reached this reader, rejected() the ones addressed to someone else.
//
// The service routes with per-worker partitions instead; topics.hpp gives the figures.
// Writer<AddressedJob> (topics.hpp) is the sending side.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "ragmop/transport/domain.hpp"
#include "ragmop/transport/messages.hpp"
#include "ragmop/transport/topics.hpp"

namespace ragmop::transport {

class AddressedJobReader {
public:
    AddressedJobReader(Domain& domain, const std::string& worker_id);
    ~AddressedJobReader();
    AddressedJobReader(const AddressedJobReader&) = delete;
    AddressedJobReader& operator=(const AddressedJobReader&) = delete;

    std::vector<Sample<AddressedJob>> take(std::size_t max_samples = 256);
    int matched_writers() const;
    std::int32_t condition() const;  // a read condition for Waiter::attach

    // Filter evaluations so far (samples that arrived at this reader).
    std::uint64_t accepted() const;
    std::uint64_t rejected() const;  // addressed to another worker, dropped here

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace ragmop::transport
