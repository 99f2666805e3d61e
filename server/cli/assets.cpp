#include "assets.h"

#include <cstdlib>

#include "sylva/model/prng.h"

namespace sylva::app {

std::filesystem::path resolve_assets_dir(const std::string& flag) {
    if (!flag.empty()) return flag;
    if (const char* env = std::getenv("SYLVA_ASSETS"); env && *env) return env;
    return SYLVA_DEFAULT_ASSETS_DIR;
}

std::uint64_t Assets::hash() const {
    return model::derive_seed(elements.content_hash(), species.content_hash());
}

Assets load_assets(const std::filesystem::path& dir) {
    auto elements = model::ElementSet::load(dir / "elements");
    auto species = model::SpeciesLibrary::load(dir / "species", elements);
    return {std::move(elements), std::move(species)};
}

}  // namespace sylva::app
