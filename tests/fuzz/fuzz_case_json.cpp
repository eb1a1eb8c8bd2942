// libFuzzer target: the case JSON front end, as `ragmop validate` / `run` and the
// coordinator (a submitted case) take it: size and depth limits, parse, schema and
// consistency checks, conversion to settings. Bad input must end as a CaseError (the
// exit-2 path); anything else (a crash, a sanitizer report, another exception) is a bug.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include <nlohmann/json.hpp>

#include "ragmop/io/case_json.hpp"
#include "ragmop/io/json_limits.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    try {
        ragmop::check_json_text_limits(text, "fuzz");
        const nlohmann::json doc = ragmop::parse_json_text(text, "fuzz");
        if (ragmop::validate_case(doc).empty()) (void)ragmop::case_from_json(doc);
    } catch (const ragmop::CaseError&) {
    }
    return 0;
}
