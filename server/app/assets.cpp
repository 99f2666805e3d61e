// Finding and loading the asset folder and the cache directory (see assets.h).
#include "assets.h"

#include <cstdlib>

#include "sylva/image/assets.h"
#include "sylva/model/error.h"
#include "sylva/model/prng.h"
#include "sylva/scene/scene.h"

namespace sylva::app {

std::filesystem::path resolve_assets_dir(const std::string& flag) {
    if (!flag.empty()) return flag;
    if (const char* env = std::getenv("SYLVA_ASSETS"); env && *env) return env;
    // An installed binary (PREFIX/bin/sylva) finds PREFIX/share/sylva/assets.
    std::error_code ec;
    const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
    if (!ec) {
        const auto installed = exe.parent_path().parent_path() / "share" / "sylva" / "assets";
        if (std::filesystem::is_directory(installed / "elements", ec)) return installed;
    }
    return SYLVA_DEFAULT_ASSETS_DIR;
}

std::uint64_t Assets::hash() const {
    return model::derive_seed(model::derive_seed(elements.content_hash(), species.content_hash()), bark.content_hash);
}

std::filesystem::path cache_dir() {
    if (const char* v = std::getenv("SYLVA_CACHE_DIR"); v && *v) return v;
    if (const char* v = std::getenv("XDG_CACHE_HOME"); v && *v) return std::filesystem::path(v) / "sylva";
    if (const char* v = std::getenv("HOME"); v && *v) return std::filesystem::path(v) / ".cache" / "sylva";
    return std::filesystem::temp_directory_path() / "sylva-cache";
}

Assets load_assets(const std::filesystem::path& dir) {
    scene::set_height_map_dir(dir / "terrain");  // terrain.height_map.asset names a map there
    auto elements = model::ElementSet::load(dir / "elements");
    auto species = model::SpeciesLibrary::load(dir / "species", elements);
    texture::BarkLibrary bark;
    try {
        bark = image::load_bark_library(dir / "bark", cache_dir() / "tiles", 256ull << 20, image::shipped_bark_configs());
    } catch (const std::exception& e) {
        throw model::AssetError(e.what());
    }
    for (const auto& s : species.species())
        if (bark.find(s.bark_exemplar) < 0)
            throw model::AssetError("species '" + s.name + "': /appearance/bark_exemplar names '" + s.bark_exemplar +
                                    "', which is not in " + (dir / "bark").string());
    model::Foliage foliage;
    try {
        foliage = image::load_foliage(dir / "foliage");
    } catch (const model::AssetError&) {
        throw;
    } catch (const std::exception& e) {
        throw model::AssetError(e.what());
    }
    for (const auto& s : species.species())
        if (foliage.find(s.leaf) < 0)
            throw model::AssetError("species '" + s.name + "': /foliage/leaf names '" + s.leaf + "', which is not a leaf texture in " +
                                    (dir / "foliage").string());
    species.set_leaf_areas(foliage);
    return {std::move(elements), std::move(species), std::move(bark), std::move(foliage)};
}

std::unique_ptr<render::ForestRenderer> make_renderer(const Assets& assets, const std::string& device, bool validation) {
    frame::RendererOptions o;
    o.device = device;
    o.validation = validation;
    return render::make_forest_renderer(assets.elements, assets.species, &assets.bark, &assets.foliage, cache_dir(), o);
}

}  // namespace sylva::app
