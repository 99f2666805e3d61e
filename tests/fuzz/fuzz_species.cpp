// libFuzzer target: Sylva's species (rule set) parser against the shipped element set.
// Every input either parses or throws AssetError; anything else is a finding.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "sylva/model/element_set.h"
#include "sylva/model/error.h"
#include "sylva/model/rule_set.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static const auto elements = sylva::model::ElementSet::load(SYLVA_FUZZ_ASSETS "/elements");
    try {
        (void)sylva::model::RuleSet::parse(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.json", elements);
    } catch (const sylva::model::AssetError&) {
    }
    return 0;
}
