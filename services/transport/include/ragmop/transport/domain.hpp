// One DDS participant and the configuration it runs with.
//
// Configuration (architecture.md §5, network rule), first that applies:
//   1. DomainOptions::config_file (the programs' --dds-config FILE);
//   2. the CYCLONEDDS_URI environment variable, untouched;
//   3. the loopback configuration compiled in from configs/dds/loopback.xml
//      (127.0.0.1 only, multicast off, unicast peer 127.0.0.1).
// So a participant never lets Cyclone pick an interface on its own.
// With DomainOptions::secure_dir (the programs' --secure DIR) the chosen configuration
// gains a Security section (Cyclone DDS Security: PKI-DH authentication, signed
// governance and permissions, AES-GCM; README "Security"): the identity of the role,
// from DIR/<role>/ or from DIR itself when it is a role folder (docker/make-test-pki.sh
// makes them). A participant of the secure profile talks only to participants holding a
// certificate of the same CA, and only on the topics its signed permissions allow.
// The domain id is 0 unless RAGMOP_DDS_DOMAIN says otherwise (tests isolate themselves
// with it).
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <string>

namespace ragmop::transport {

// Whose identity a secure participant takes: DIR/coordinator, DIR/worker, DIR/client.
enum class Role { Client, Coordinator, Worker };

struct DomainOptions {
    std::string config_file;  // empty: CYCLONEDDS_URI, else the embedded loopback config
    std::string secure_dir;   // empty: the open profile (no DDS Security)
    Role role = Role::Client;
    // A command-line client (submit, watch, cases, ...): its participant takes an
    // ephemeral unicast port (Cyclone ParticipantIndex none) instead of an indexed one.
    // It still announces itself to every indexed port of its peers, so it finds the
    // coordinator and workers and they answer it, but no other such client ever hears
    // of it: N clients at once cost N discoveries, not N x N (150 clients of the
    // indexed kind spent the host's CPU on discovering each other). Only with the
    // built-in loopback configuration; with a --dds-config file or CYCLONEDDS_URI (whose
    // peers may be only the coordinator, as compose.xml) the participant keeps an indexed
    // port.
    bool ephemeral_port = false;
};

// The folder holding the role's identity (cert.pem, key.pem, identity_ca.pem,
// permissions_ca.pem, governance.p7s, permissions.p7s): secure_dir itself when it holds
// cert.pem, else secure_dir/<role>. Throws TransportError naming the first missing file.
std::string secure_identity_dir(const DomainOptions& options);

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
