#pragma once
// Synthesized Wang tiles cached on disk by content hash (exemplar texels, parameters and
// the synthesis version), so tiles are made once — at start-up or on first use — never per
// request. The cache is bounded: after each store the oldest entries go until the folder
// holds at most `max_bytes`.
#include <cstdint>
#include <filesystem>

#include "sylva/texture/wang_tiles.h"

namespace sylva::texture {

class TileCache {
public:
    TileCache(std::filesystem::path dir, std::uint64_t max_bytes);

    // The tile set for (exemplar, params): read from the cache when a valid entry exists,
    // else synthesized and stored. A damaged entry is replaced. Never throws for cache I/O
    // problems (the cache is an optimisation): it synthesizes instead.
    WangTileSet get(const Image& exemplar, const WangParams& params, bool* hit = nullptr);

    static std::uint64_t key(const Image& exemplar, const WangParams& params);
    const std::filesystem::path& dir() const { return dir_; }

private:
    void evict();
    std::filesystem::path dir_;
    std::uint64_t max_bytes_;
};

}  // namespace sylva::texture
