// One DDS participant and the configuration it runs with.
//
// Configuration (architecture.md §5, network rule), first that applies:
//   1. DomainOptions::config_file (the programs' --dds-config FILE);
//   2. the CYCLONEDDS_URI environment variable, untouched;
//   3. the loopback configuration compiled in from configs/dds/loopback.xml
//      (127.0.0.1 only, multicast off, unicast peer 127.0.0.1).
// So a participant never lets Cyclone pick an interface on its own.
// The domain id is 0 unless RAGMOP_DDS_DOMAIN says otherwise (tests isolate themselves
// with it).
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <string>

namespace ragmop::transport {

struct DomainOptions {
    std::string config_file;  // empty: CYCLONEDDS_URI, else the embedded loopback config
};

// A description of where the configuration came from, for logs.
std::string describe_config(const DomainOptions& options);

class Domain {
public:
    explicit Domain(const DomainOptions& options = {});
    ~Domain();
    Domain(const Domain&) = delete;
    Domain& operator=(const Domain&) = delete;

    std::int32_t participant() const;  // the dds_entity_t, for the transport's own use
    std::uint32_t domain_id() const;

    struct Impl;
    Impl& impl() { return *impl_; }

private:
    std::unique_ptr<Impl> impl_;
};

// A waitset with a guard condition: wait() returns when an attached reader has data,
// trigger() was called (from any thread), or the timeout passed.
class Waiter {
public:
    explicit Waiter(Domain& domain);
    ~Waiter();
    Waiter(const Waiter&) = delete;
    Waiter& operator=(const Waiter&) = delete;

    void attach(std::int32_t condition);  // a Reader's condition()
    void trigger();
    // true when something was ready (data or trigger); the trigger is reset.
    bool wait(std::chrono::milliseconds timeout);

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace ragmop::transport
