// The case rebuilt for a trajectory of pointer design variables: the values written into
// a copy of the case document, validated and converted as case_from_json would, with the
// work that cannot change between trajectories done once.
//
// The document differs from the (valid) nominal only at the pointers, so where the schema
// decides each such number by its own node (number_leaf_schema) and the number is
// certainly inside that node's range, the schema verdict is the nominal's: only the
// hand-written consistency checks run (they relate values across the case). Any other
// value (out of range, on a bound, not finite) runs the full validation, which gives the
// error the edited file would. The schema defaults are filled in once; with_defaults
// looks at which keys are present only, so writing a number after it is the same as
// before it.
#include "ragmop/io/pointer_parameters.hpp"

#include <nlohmann/json.hpp>

#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <utility>

#include "case_json_detail.hpp"

namespace ragmop {

using nlohmann::json;
using namespace case_json_detail;

namespace {

class DocumentCaseBuilder final : public PointerCaseBuilder,
                                  public std::enable_shared_from_this<DocumentCaseBuilder> {
public:
    DocumentCaseBuilder(json doc, const std::vector<PointerParameter>& parameters) : doc_(std::move(doc)) {
        for (const PointerParameter& p : parameters) where_.emplace_back(p.pointer);
        // Only a nominal that is valid as a whole lets a trajectory check less than all of it.
        nominal_valid_ = validate_case(doc_).empty();
        if (!nominal_valid_) return;
        defaulted_ = with_defaults(doc_);
        for (const PointerParameter& p : parameters) leaf_.push_back(number_leaf_schema(split_pointer(p.pointer)));
    }

    CaseSettings build(const std::vector<double>& values) const override {
        if (values.size() != where_.size())
            throw std::invalid_argument("pointer parameters: " + std::to_string(values.size()) + " values for " +
                                        std::to_string(where_.size()) + " pointers");
        const Lease lease(*this);
        Documents& docs = *lease.docs;
        for (std::size_t i = 0; i < where_.size(); ++i) docs.raw[where_[i]] = values[i];
        Issues issues;
        if (schema_verdict_known(values)) {
            consistency_issues(docs.raw, issues);
            sort_unique(issues);
        } else {
            issues = validate_case(docs.raw);
        }
        if (!issues.empty()) throw CaseError(std::move(issues));
        CaseSettings c;
        if (nominal_valid_) {
            for (std::size_t i = 0; i < where_.size(); ++i) docs.full[where_[i]] = values[i];
            c = settings_from_defaulted_json(docs.full);
        } else {
            c = settings_from_json(docs.raw);
        }
        if (c.optimization) c.optimization->case_builder = shared_from_this();
        return c;
    }

private:
    // True when the schema certainly accepts every value where it is written.
    bool schema_verdict_known(const std::vector<double>& values) const {
        if (!nominal_valid_) return false;
        for (std::size_t i = 0; i < values.size(); ++i)
            if (!leaf_[i] || !number_certainly_passes(*leaf_[i], values[i])) return false;
        return true;
    }

    // Copies of doc_ and defaulted_ that differ from them at most at the pointers: each
    // build writes every pointer, so a copy reused is the same document as a new one
    // (copying and freeing the case's tree was a tenth of a trajectory). One per build
    // running at a time; kept only for a valid nominal, where every pointer names a
    // number the case gives.
    struct Documents {
        json raw, full;
    };
    class Lease {
    public:
        explicit Lease(const DocumentCaseBuilder& b) : builder_(b) {
            {
                const std::lock_guard<std::mutex> lock(b.mutex_);
                if (!b.spare_.empty()) {
                    docs = std::move(b.spare_.back());
                    b.spare_.pop_back();
                }
            }
            if (!docs) docs.reset(new Documents{b.doc_, b.defaulted_});
        }
        ~Lease() {
            if (!builder_.nominal_valid_) return;  // a pointer may have created what it names
            const std::lock_guard<std::mutex> lock(builder_.mutex_);
            builder_.spare_.push_back(std::move(docs));
        }
        Lease(const Lease&) = delete;
        Lease& operator=(const Lease&) = delete;
        std::unique_ptr<Documents> docs;

    private:
        const DocumentCaseBuilder& builder_;
    };

    json doc_;        // the case as its file gives it
    json defaulted_;  // the same with every schema default filled in (nominal_valid_ only)
    bool nominal_valid_ = false;
    std::vector<json::json_pointer> where_;
    std::vector<const json*> leaf_;  // per pointer: its schema node, or nullptr (validate all)
    mutable std::mutex mutex_;
    mutable std::vector<std::unique_ptr<Documents>> spare_;
};

}  // namespace

std::shared_ptr<const PointerCaseBuilder> make_pointer_case_builder(const json& doc,
                                                                    const std::vector<PointerParameter>& parameters) {
    return std::make_shared<DocumentCaseBuilder>(doc, parameters);
}

}  // namespace ragmop
