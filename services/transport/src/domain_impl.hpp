// Internal: what a Domain holds.
#pragma once

#include <map>
#include <memory>
#include <mutex>
#include <string>

#include "dds_entity.hpp"
#include "ragmop/transport/domain.hpp"

namespace ragmop::transport {

struct Domain::Impl {
    std::uint32_t domain_id = 0;
    std::shared_ptr<detail::Entity> domain;  // null when CYCLONEDDS_URI configures it
    detail::Entity participant;
    std::mutex mutex;
    std::map<std::string, detail::Entity> topics;

    dds_entity_t topic(const std::string& name, const dds_topic_descriptor_t* descriptor);
    ~Impl();
};

}  // namespace ragmop::transport
