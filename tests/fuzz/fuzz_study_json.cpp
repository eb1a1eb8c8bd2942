// libFuzzer target: the trade-study JSON front end (`ragmop study`, a study submitted to
// the coordinator): limits, parse, validate_study (which expands every variation and
// validates every generated case), study_from_json. A base given as a path is read
// relative to configs/studies (the seeds name ../cases/two-stage-demo.json); other
// paths are skipped, so the fuzzer does not wander the file system. Bad input must end
// as a CaseError.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "ragmop/io/case_json.hpp"
#include "ragmop/io/json_limits.hpp"
#include "ragmop/study/study.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    const std::filesystem::path base_dir = std::string(RAGMOP_SOURCE_DIR) + "/configs/studies";
    try {
        ragmop::check_json_text_limits(text, "fuzz");
        const nlohmann::json doc = ragmop::parse_json_text(text, "fuzz");
        if (doc.is_object() && doc.contains("base") && doc["base"].is_string() &&
            doc["base"].get<std::string>() != "../cases/two-stage-demo.json")
            return 0;
        if (ragmop::study::validate_study(doc, base_dir).empty()) (void)ragmop::study::study_from_json(doc, base_dir);
    } catch (const ragmop::CaseError&) {
    }
    return 0;
}
