// libFuzzer target: Sylva's species (rule set) parser against the shipped element set.
// Every input either parses or throws AssetError, whose message is UTF-8 (it quotes keys
// and values of the input); anything else is a finding.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "sylva/model/element_set.h"
#include "sylva/model/error.h"
#include "sylva/model/json_text.h"
#include "sylva/model/rule_set.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static const auto elements = sylva::model::ElementSet::load(SYLVA_FUZZ_ASSETS "/elements");
    try {
        (void)sylva::model::RuleSet::parse(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.json", elements);
    } catch (const sylva::model::AssetError& e) {
        if (sylva::model::find_invalid_utf8(e.what()) != std::string_view::npos) __builtin_trap();
    }
    return 0;
}
