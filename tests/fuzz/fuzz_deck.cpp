// libFuzzer target: the legacy namelist deck importer (`ragmop import DECK`): tokenizer,
// parser, Hollerith counts, conversion to case JSON and its validation. Every problem is
// a diagnostic; nothing may throw, crash or trip a sanitizer.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "ragmop/io/namelist.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    ragmop::namelist::ImportOptions options;
    options.case_number = size > 0 ? data[0] % 3 : 0;  // case 1, 2 or the default
    (void)ragmop::namelist::import_deck(text, options);
    return 0;
}
