// The bark library: every exemplar's Wang tiles per configuration (see bark_library.h).
#include "sylva/texture/bark_library.h"

#include <stdexcept>

#include "sylva/texture/colour.h"

namespace sylva::texture {

void BarkConfig::append(const WangTileSet& set) {
    if (set.params.tile_size != params.tile_size || set.params.colours != params.colours || set.params.variants != params.variants)
        throw std::invalid_argument("BarkConfig::append: the tile set's parameters differ from the configuration's");
    if (layers_per_set == 0) layers_per_set = static_cast<int>(set.tiles.size());
    if (static_cast<int>(set.tiles.size()) != layers_per_set)
        throw std::invalid_argument("BarkConfig::append: every exemplar needs the same number of tiles");
    static const Srgb8Encoder encode;
    std::size_t at = texels.size();
    texels.resize(at + set.tiles.size() * tile_bytes());
    for (const auto& t : set.tiles)
        for (const auto& p : t.image.pixels) {
            texels[at++] = encode(p.x);
            texels[at++] = encode(p.y);
            texels[at++] = encode(p.z);
            texels[at++] = 255;
        }
}

}  // namespace sylva::texture
