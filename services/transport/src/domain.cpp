#include "ragmop/transport/domain.hpp"

#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <string_view>

#include "dds_entity.hpp"
#include "domain_impl.hpp"
#include "ragmop/transport/error.hpp"
#include "security.hpp"

namespace ragmop::generated {
extern const std::string_view dds_loopback_xml;
}

namespace ragmop::transport {

namespace {

std::uint32_t domain_id_from_env() {
    const char* s = std::getenv("RAGMOP_DDS_DOMAIN");
    if (s == nullptr || *s == '\0') return 0;
    char* end = nullptr;
    const long v = std::strtol(s, &end, 10);
    if (*end != '\0' || v < 0 || v > 230)
        throw TransportError(std::string("RAGMOP_DDS_DOMAIN must be an integer 0..230 (got '") + s + "')", 0);
    return static_cast<std::uint32_t>(v);
}

// A client's participant on an ephemeral port (DomainOptions::ephemeral_port): it sends its
// announcement (SPDP) to the peers' indexed ports as before, but listens on no indexed
// port, so only the participants it announced itself to (the services) know it.
constexpr const char* kEphemeralPortFragment =
    "<CycloneDDS><Domain Id=\"any\"><Discovery><ParticipantIndex>none</ParticipantIndex></Discovery></Domain>"
    "</CycloneDDS>";

// The embedded file from its root element on (Cyclone takes an XML fragment).
std::string embedded_config() {
    const std::string_view text = generated::dds_loopback_xml;
    const auto at = text.find("<CycloneDDS");
    return std::string(at == std::string_view::npos ? text : text.substr(at));
}

// A process holds one configured DDS domain per id, shared by its participants (a
// benchmark or test may create several Domain objects); the last one out deletes it.
struct DomainRegistry {
    std::mutex mutex;
    std::map<std::uint32_t, std::weak_ptr<detail::Entity>> domains;
};
DomainRegistry& registry() {
    static DomainRegistry r;
    return r;
}

bool uri_set() {
    const char* uri = std::getenv("CYCLONEDDS_URI");
    return uri != nullptr && *uri != '\0';
}

std::shared_ptr<detail::Entity> acquire_domain(std::uint32_t id, const DomainOptions& options) {
    std::lock_guard<std::mutex> lock(registry().mutex);
    if (auto existing = registry().domains[id].lock()) return existing;
    // The ephemeral port only with the built-in loopback configuration: there the client's
    // announcement reaches every indexed port on 127.0.0.1, so every service hears of it.
    // A configuration of the user's may list only some peers (compose.xml names just the
    // coordinator): a client there keeps an indexed port, so that the workers'
    // announcements to that address reach it too (`ragmop workers`).
    const bool ephemeral = options.ephemeral_port && options.config_file.empty() && !uri_set();
    std::string config;
    if (!options.config_file.empty()) {
        std::error_code ec;
        const auto path = std::filesystem::absolute(options.config_file, ec);
        if (ec || !std::filesystem::is_regular_file(path))
            throw TransportError("DDS configuration file " + options.config_file + " not found", 0);
        config = "file://" + path.string();
    } else if (const char* uri = std::getenv("CYCLONEDDS_URI"); uri != nullptr && *uri != '\0') {
        // Cyclone reads CYCLONEDDS_URI itself for an implicitly created domain; the secure
        // profile adds its section to the same list.
        if (options.secure_dir.empty()) return nullptr;
        config = uri;
    } else {
        config = embedded_config();
    }
    // Each added section goes after the rest (a later fragment adds to or overrides the
    // earlier ones), so it combines with --dds-config, CYCLONEDDS_URI or the loopback file.
    auto append = [&config](const std::string& fragment) {
        while (!config.empty() && std::isspace(static_cast<unsigned char>(config.back()))) config.pop_back();
        config += "," + fragment;
    };
    if (ephemeral) append(kEphemeralPortFragment);
    if (!options.secure_dir.empty()) append(detail::security_config_fragment(options));
    auto entity = std::make_shared<detail::Entity>(
        detail::check(dds_create_domain(id, config.c_str()), "creating DDS domain " + std::to_string(id)));
    registry().domains[id] = entity;
    return entity;
}

}  // namespace

std::string describe_config(const DomainOptions& options) {
    std::string what;
    if (!options.config_file.empty())
        what = options.config_file;
    else if (const char* uri = std::getenv("CYCLONEDDS_URI"); uri != nullptr && *uri != '\0')
        what = std::string("CYCLONEDDS_URI=") + uri;
    else
        what = "built-in loopback (configs/dds/loopback.xml)";
    if (!options.secure_dir.empty()) what += " + DDS Security (secure profile, identity in " + options.secure_dir + ")";
    return what;
}

Domain::Domain(const DomainOptions& options) : impl_(std::make_unique<Impl>()) {
    impl_->domain_id = domain_id_from_env();
    impl_->domain = acquire_domain(impl_->domain_id, options);
    impl_->participant = detail::Entity(detail::check(dds_create_participant(impl_->domain_id, nullptr, nullptr),
                                                      "creating DDS participant (configuration: " +
                                                          describe_config(options) + ")"));
}

Domain::~Domain() = default;

std::int32_t Domain::participant() const { return impl_->participant.get(); }
std::uint32_t Domain::domain_id() const { return impl_->domain_id; }

dds_entity_t Domain::Impl::topic(const std::string& name, const dds_topic_descriptor_t* descriptor) {
    std::lock_guard<std::mutex> lock(mutex);
    auto it = topics.find(name);
    if (it != topics.end()) return it->second.get();
    dds_entity_t t = detail::check(dds_create_topic(participant.get(), descriptor, name.c_str(), nullptr, nullptr),
                                   "creating topic " + name);
    topics.emplace(name, detail::Entity(t));
    return t;
}

Domain::Impl::~Impl() {
    // Children before the participant, the participant before the domain.
    topics.clear();
    participant.reset();
    domain.reset();
}

struct Waiter::Impl {
    detail::Entity waitset;
    detail::Entity guard;
};

Waiter::Waiter(Domain& domain) : impl_(std::make_unique<Impl>()) {
    impl_->waitset = detail::Entity(detail::check(dds_create_waitset(domain.participant()), "creating waitset"));
    impl_->guard = detail::Entity(detail::check(dds_create_guardcondition(domain.participant()), "creating guard condition"));
    detail::check(dds_waitset_attach(impl_->waitset.get(), impl_->guard.get(), 0), "attaching guard condition");
}

Waiter::~Waiter() {
    impl_->guard.reset();
    impl_->waitset.reset();
}

void Waiter::attach(std::int32_t condition) {
    detail::check(dds_waitset_attach(impl_->waitset.get(), condition, condition), "attaching read condition");
}

void Waiter::trigger() { detail::check(dds_set_guardcondition(impl_->guard.get(), true), "triggering guard condition"); }

bool Waiter::wait(std::chrono::milliseconds timeout) {
    const dds_return_t n = detail::check(dds_waitset_wait(impl_->waitset.get(), nullptr, 0, DDS_MSECS(timeout.count())),
                                         "waiting on waitset");
    bool triggered = false;
    detail::check(dds_take_guardcondition(impl_->guard.get(), &triggered), "resetting guard condition");
    return n > 0 || triggered;
}

}  // namespace ragmop::transport
