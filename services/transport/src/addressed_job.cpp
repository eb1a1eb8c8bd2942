#include "ragmop/transport/addressed_job.hpp"

#include <atomic>

#include "codec.hpp"
#include "domain_impl.hpp"

namespace ragmop::transport {

using detail::check;
using detail::Codec;
using detail::Entity;

namespace {

struct FilterState {
    std::string worker_id;
    std::atomic<std::uint64_t> accepted{0};
    std::atomic<std::uint64_t> rejected{0};
};

// Runs on a Cyclone receive (or local delivery) thread for every sample offered to the reader.
bool addressed_to(const void* sample, void* arg) {
    auto* state = static_cast<FilterState*>(arg);
    const auto* job = static_cast<const Codec<AddressedJob>::C*>(sample);
    const bool mine = job->worker_id != nullptr && state->worker_id == job->worker_id;
    (mine ? state->accepted : state->rejected).fetch_add(1, std::memory_order_relaxed);
    return mine;
}

}  // namespace

struct AddressedJobReader::Impl {
    FilterState filter;  // declared first: outlives the topic and reader that call it
    Entity topic;        // this reader's own topic entity, carrying the filter
    Entity reader;
    dds_entity_t condition = 0;  // child of reader
};

AddressedJobReader::AddressedJobReader(Domain& domain, const std::string& worker_id)
    : impl_(std::make_unique<Impl>()) {
    impl_->filter.worker_id = worker_id;
    // A second topic entity for the same topic name: the filter must not touch other
    // readers or writers of the participant (dds.h: "create a topic entity specific to
    // the reader you want to filter, then set the filter function, and only then create
    // the reader").
    impl_->topic = Entity(check(dds_create_topic(domain.participant(), Codec<AddressedJob>::descriptor(),
                                                 Codec<AddressedJob>::topic(), nullptr, nullptr),
                                std::string("creating filtered topic ") + Codec<AddressedJob>::topic()));
    check(dds_set_topic_filter_and_arg(impl_->topic.get(), addressed_to, &impl_->filter),
          "setting the addressee filter");
    detail::Qos q;
    detail::apply_qos(Codec<AddressedJob>::qos(), false, q.get());
    impl_->reader = Entity(check(dds_create_reader(domain.participant(), impl_->topic.get(), q.get(), nullptr),
                                 std::string("creating reader for ") + Codec<AddressedJob>::topic()));
    impl_->condition = check(dds_create_readcondition(impl_->reader.get(), DDS_ANY_STATE), "creating read condition");
}

AddressedJobReader::~AddressedJobReader() {
    impl_->reader.reset();
    impl_->topic.reset();
}

std::vector<Sample<AddressedJob>> AddressedJobReader::take(std::size_t max_samples) {
    std::vector<Sample<AddressedJob>> out;
    std::vector<void*> buffers(max_samples, nullptr);  // null: loaned samples
    std::vector<dds_sample_info_t> infos(max_samples);
    const dds_return_t n = check(dds_take(impl_->reader.get(), buffers.data(), infos.data(), max_samples,
                                          static_cast<uint32_t>(max_samples)),
                                 "taking ragmop_AddressedJob");
    out.reserve(static_cast<std::size_t>(n));
    for (dds_return_t i = 0; i < n; ++i) {
        const auto k = static_cast<std::size_t>(i);
        Sample<AddressedJob> s;
        s.data = Codec<AddressedJob>::from_c(*static_cast<const Codec<AddressedJob>::C*>(buffers[k]));
        s.valid = infos[k].valid_data;
        s.state = infos[k].instance_state == DDS_IST_ALIVE ? InstanceState::Alive
                  : infos[k].instance_state == DDS_IST_NOT_ALIVE_DISPOSED ? InstanceState::Disposed
                                                                          : InstanceState::NoWriters;
        out.push_back(std::move(s));
    }
    if (n > 0) check(dds_return_loan(impl_->reader.get(), buffers.data(), n), "returning loan");
    return out;
}

int AddressedJobReader::matched_writers() const {
    dds_subscription_matched_status_t st{};
    check(dds_get_subscription_matched_status(impl_->reader.get(), &st), "reading subscription-matched status");
    return static_cast<int>(st.current_count);
}

std::int32_t AddressedJobReader::condition() const { return impl_->condition; }
std::uint64_t AddressedJobReader::accepted() const { return impl_->filter.accepted.load(); }
std::uint64_t AddressedJobReader::rejected() const { return impl_->filter.rejected.load(); }

}  // namespace ragmop::transport
