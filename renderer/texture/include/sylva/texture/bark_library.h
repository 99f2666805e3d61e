#pragma once
// The bark the renderer can use: one Wang tile set per exemplar, all with the same
// parameters, made at start-up (through the TileCache) and uploaded as one texture array.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "sylva/texture/wang_tiles.h"

namespace sylva::texture {

struct BarkLibrary {
    WangParams params;
    std::vector<std::string> names;   // exemplar names, sorted
    std::vector<WangTileSet> sets;    // one per name, same order
    std::uint64_t content_hash = 0;   // of the exemplars' texels and the parameters
    int find(std::string_view name) const {
        for (std::size_t i = 0; i < names.size(); ++i)
            if (names[i] == name) return static_cast<int>(i);
        return -1;
    }
    int layers_per_set() const { return sets.empty() ? 0 : static_cast<int>(sets[0].tiles.size()); }
};

}  // namespace sylva::texture
