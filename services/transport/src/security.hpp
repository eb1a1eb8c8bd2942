// Internal: the Cyclone DDS Security section of a secure participant's configuration
// (domain.hpp, README "Security").
#pragma once

#include <string>

#include "ragmop/transport/domain.hpp"

namespace ragmop::transport::detail {

// A <CycloneDDS><Domain Id="any"><Security>…</Security></Domain></CycloneDDS> fragment for
// the role's identity, to append (comma-separated) to the rest of the configuration.
std::string security_config_fragment(const DomainOptions& options);

}  // namespace ragmop::transport::detail
