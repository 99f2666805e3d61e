// libFuzzer target: the request path that parses and validates a scene (POST /v1/render's
// body). Every input either parses or throws SceneError naming a field; anything else —
// another exception, a crash, a sanitizer report — is a finding.
#include <cstddef>
#include <cstdint>
#include <string>

#include "sylva/scene/scene.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    try {
        const auto spec = sylva::scene::parse_scene(text);
        (void)spec.canonical.size();
    } catch (const sylva::scene::SceneError& e) {
        if (e.issues().empty()) __builtin_trap();  // every refusal names what is wrong
    }
    return 0;
}
