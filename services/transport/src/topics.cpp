#include "ragmop/transport/topics.hpp"

#include "codec.hpp"
#include "domain_impl.hpp"

#include <map>
#include <string>

namespace ragmop::transport {

namespace detail {

namespace {
constexpr dds_duration_t kLivelinessLease = DDS_SECS(3);
}  // namespace

void apply_qos(const TopicQos& row, bool writer, dds_qos_t* q) {
    dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(10));
    dds_qset_durability(q, row.transient_local ? DDS_DURABILITY_TRANSIENT_LOCAL : DDS_DURABILITY_VOLATILE);
    const int depth = writer ? row.writer_depth : row.reader_depth;
    if (depth > 0)
        dds_qset_history(q, DDS_HISTORY_KEEP_LAST, depth);
    else
        dds_qset_history(q, DDS_HISTORY_KEEP_ALL, DDS_LENGTH_UNLIMITED);
    if (row.liveliness) dds_qset_liveliness(q, DDS_LIVELINESS_AUTOMATIC, kLivelinessLease);
}

}  // namespace detail

using detail::check;
using detail::Codec;
using detail::Entity;
using detail::Qos;

namespace {

// Publisher or subscriber in the partition, or nothing (the participant's default).
Entity make_scope(dds_entity_t participant, const std::string& partition, bool publisher) {
    if (partition.empty()) return Entity();
    Qos q;
    dds_qset_partition1(q.get(), partition.c_str());
    return Entity(publisher ? check(dds_create_publisher(participant, q.get(), nullptr), "creating publisher " + partition)
                            : check(dds_create_subscriber(participant, q.get(), nullptr), "creating subscriber " + partition));
}

InstanceState state_of(const dds_sample_info_t& info) {
    if (info.instance_state == DDS_IST_NOT_ALIVE_DISPOSED) return InstanceState::Disposed;
    if (info.instance_state == DDS_IST_NOT_ALIVE_NO_WRITERS) return InstanceState::NoWriters;
    return InstanceState::Alive;
}

}  // namespace

std::string worker_partition(const std::string& worker_id) { return "ragmop.worker." + worker_id; }

template <class M>
struct Writer<M>::Impl {
    Entity scope;  // declared first: deleted last
    Entity writer;
};

template <class M>
Writer<M>::Writer(Domain& domain, const std::string& partition) : impl_(std::make_unique<Impl>()) {
    const dds_entity_t topic = domain.impl().topic(Codec<M>::topic(), Codec<M>::descriptor());
    impl_->scope = make_scope(domain.participant(), partition, true);
    Qos q;
    detail::apply_qos(Codec<M>::qos(), true, q.get());
    const dds_entity_t parent = impl_->scope.get() > 0 ? impl_->scope.get() : domain.participant();
    impl_->writer = Entity(check(dds_create_writer(parent, topic, q.get(), nullptr),
                                 std::string("creating writer for ") + Codec<M>::topic()));
}

template <class M>
Writer<M>::~Writer() {
    if (impl_) impl_->writer.reset();
}
template <class M>
Writer<M>::Writer(Writer&&) noexcept = default;
template <class M>
Writer<M>& Writer<M>::operator=(Writer&&) noexcept = default;

template <class M>
void Writer<M>::write(const M& message) {
    typename Codec<M>::C c{};
    detail::Scratch s;
    Codec<M>::to_c(message, c, s);
    check(dds_write(impl_->writer.get(), &c), std::string("writing ") + Codec<M>::topic());
}

template <class M>
void Writer<M>::dispose(const M& message) {
    typename Codec<M>::C c{};
    detail::Scratch s;
    Codec<M>::to_c(message, c, s);
    check(dds_dispose(impl_->writer.get(), &c), std::string("disposing ") + Codec<M>::topic());
}

template <class M>
int Writer<M>::matched_readers() const {
    dds_publication_matched_status_t st{};
    check(dds_get_publication_matched_status(impl_->writer.get(), &st), "reading publication-matched status");
    return static_cast<int>(st.current_count);
}

template <class M>
struct Reader<M>::Impl {
    Entity scope;
    Entity reader;
    dds_entity_t condition = 0;  // child of reader
    std::map<dds_instance_handle_t, std::string> origins;  // publication handle -> participant

    std::string origin_of(dds_instance_handle_t publication) {
        if (auto it = origins.find(publication); it != origins.end()) return it->second;
        dds_builtintopic_endpoint_t* ep = dds_get_matched_publication_data(reader.get(), publication);
        if (ep == nullptr) return "";
        std::string hex;
        static const char* digits = "0123456789abcdef";
        for (unsigned char b : ep->participant_key.v) {
            hex += digits[b >> 4];
            hex += digits[b & 15];
        }
        dds_builtintopic_free_endpoint(ep);
        if (origins.size() > 4096) origins.clear();  // writers come and go; stay bounded
        origins.emplace(publication, hex);
        return hex;
    }
};

template <class M>
Reader<M>::Reader(Domain& domain, const std::string& partition) : impl_(std::make_unique<Impl>()) {
    const dds_entity_t topic = domain.impl().topic(Codec<M>::topic(), Codec<M>::descriptor());
    impl_->scope = make_scope(domain.participant(), partition, false);
    Qos q;
    detail::apply_qos(Codec<M>::qos(), false, q.get());
    const dds_entity_t parent = impl_->scope.get() > 0 ? impl_->scope.get() : domain.participant();
    impl_->reader = Entity(check(dds_create_reader(parent, topic, q.get(), nullptr),
                                 std::string("creating reader for ") + Codec<M>::topic()));
    impl_->condition = check(dds_create_readcondition(impl_->reader.get(), DDS_ANY_STATE), "creating read condition");
}

template <class M>
Reader<M>::~Reader() {
    if (impl_) impl_->reader.reset();
}
template <class M>
Reader<M>::Reader(Reader&&) noexcept = default;
template <class M>
Reader<M>& Reader<M>::operator=(Reader&&) noexcept = default;

template <class M>
std::vector<Sample<M>> Reader<M>::take(std::size_t max_samples) {
    std::vector<Sample<M>> out;
    std::vector<void*> buffers(max_samples, nullptr);  // null: loaned samples
    std::vector<dds_sample_info_t> infos(max_samples);
    const dds_return_t n = check(dds_take(impl_->reader.get(), buffers.data(), infos.data(), max_samples,
                                          static_cast<uint32_t>(max_samples)),
                                 std::string("taking ") + Codec<M>::topic());
    out.reserve(static_cast<std::size_t>(n));
    for (dds_return_t i = 0; i < n; ++i) {
        Sample<M> s;
        s.data = Codec<M>::from_c(*static_cast<const typename Codec<M>::C*>(buffers[static_cast<std::size_t>(i)]));
        s.valid = infos[static_cast<std::size_t>(i)].valid_data;
        s.state = state_of(infos[static_cast<std::size_t>(i)]);
        s.origin = impl_->origin_of(infos[static_cast<std::size_t>(i)].publication_handle);
        out.push_back(std::move(s));
    }
    if (n > 0) check(dds_return_loan(impl_->reader.get(), buffers.data(), n), "returning loan");
    return out;
}

template <class M>
int Reader<M>::matched_writers() const {
    dds_subscription_matched_status_t st{};
    check(dds_get_subscription_matched_status(impl_->reader.get(), &st), "reading subscription-matched status");
    return static_cast<int>(st.current_count);
}

template <class M>
std::vector<std::string> Reader<M>::writer_origins() {
    std::vector<dds_instance_handle_t> handles(64);
    dds_return_t n = check(dds_get_matched_publications(impl_->reader.get(), handles.data(), handles.size()),
                           "listing matched publications");
    if (static_cast<std::size_t>(n) > handles.size()) {
        handles.resize(static_cast<std::size_t>(n));
        n = check(dds_get_matched_publications(impl_->reader.get(), handles.data(), handles.size()),
                  "listing matched publications");
    }
    std::vector<std::string> out;
    for (dds_return_t i = 0; i < n && static_cast<std::size_t>(i) < handles.size(); ++i)
        out.push_back(impl_->origin_of(handles[static_cast<std::size_t>(i)]));
    return out;
}

template <class M>
std::int32_t Reader<M>::condition() const {
    return impl_->condition;
}

#define RAGMOP_INSTANTIATE(M) \
    template class Writer<M>; \
    template class Reader<M>;
RAGMOP_INSTANTIATE(CaseRequest)
RAGMOP_INSTANTIATE(CaseReply)
RAGMOP_INSTANTIATE(CaseDefinition)
RAGMOP_INSTANTIATE(Job)
RAGMOP_INSTANTIATE(JobResult)
RAGMOP_INSTANTIATE(SampleResult)
RAGMOP_INSTANTIATE(WorkerStatus)
RAGMOP_INSTANTIATE(JobBatch)
RAGMOP_INSTANTIATE(ResultBatch)
RAGMOP_INSTANTIATE(Progress)
RAGMOP_INSTANTIATE(CaseStatus)
RAGMOP_INSTANTIATE(CaseResult)
RAGMOP_INSTANTIATE(StudyStatus)
RAGMOP_INSTANTIATE(StudyResult)
RAGMOP_INSTANTIATE(ControlRequest)
RAGMOP_INSTANTIATE(ControlReply)
RAGMOP_INSTANTIATE(AddressedJob)
#undef RAGMOP_INSTANTIATE

}  // namespace ragmop::transport
