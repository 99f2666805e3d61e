#include "sylva/texture/tile_cache.h"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <vector>

#include <xxhash.h>

namespace sylva::texture {

namespace {
constexpr std::uint32_t kMagic = 0x53594c54;   // "SYLT"
constexpr std::uint32_t kVersion = 3;          // bump when the synthesis changes

std::string hex(std::uint64_t v) {
    char b[20];
    std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(v));
    return b;
}
}  // namespace

TileCache::TileCache(std::filesystem::path dir, std::uint64_t max_bytes) : dir_(std::move(dir)), max_bytes_(max_bytes) {
    std::error_code ec;
    std::filesystem::create_directories(dir_, ec);
}

std::uint64_t TileCache::key(const Image& ex, const WangParams& p) {
    XXH3_state_t* s = XXH3_createState();
    XXH3_64bits_reset(s);
    const std::int64_t header[] = {kVersion, ex.width, ex.height, p.tile_size, p.colours, p.variants,
                                   static_cast<std::int64_t>(p.seed)};
    XXH3_64bits_update(s, header, sizeof header);
    XXH3_64bits_update(s, ex.pixels.data(), ex.pixels.size() * sizeof(glm::vec3));
    const std::uint64_t h = XXH3_64bits_digest(s);
    XXH3_freeState(s);
    return h;
}

WangTileSet TileCache::get(const Image& ex, const WangParams& p, bool* hit) {
    const std::uint64_t k = key(ex, p);
    const auto file = dir_ / (hex(k) + ".tiles");
    if (hit) *hit = false;
    {
        std::ifstream in(file, std::ios::binary);
        std::uint32_t magic = 0, version = 0;
        std::uint64_t stored = 0, count = 0;
        if (in && in.read(reinterpret_cast<char*>(&magic), 4) && in.read(reinterpret_cast<char*>(&version), 4) &&
            in.read(reinterpret_cast<char*>(&stored), 8) && in.read(reinterpret_cast<char*>(&count), 8) && magic == kMagic &&
            version == kVersion && stored == k && count < 100000) {
            WangTileSet set;
            set.params = p;
            set.tiles.resize(count);
            bool ok = true;
            const int T = p.tile_size;
            for (auto& t : set.tiles) {
                std::int32_t meta[6];
                ok = ok && in.read(reinterpret_cast<char*>(meta), sizeof meta);
                if (!ok) break;
                t.n = meta[0], t.e = meta[1], t.s = meta[2], t.w = meta[3], t.variant = meta[4];
                t.type = static_cast<model::PolygonType>(meta[5]);
                t.image = Image(T, T);
                ok = ok && in.read(reinterpret_cast<char*>(t.image.pixels.data()),
                                   std::streamsize(t.image.pixels.size() * sizeof(glm::vec3)));
            }
            if (ok && in.peek() == EOF) {
                if (hit) *hit = true;
                std::error_code ec;
                std::filesystem::last_write_time(file, std::filesystem::file_time_type::clock::now(), ec);  // recently used
                return set;
            }
        }
    }
    WangTileSet set = synthesize_wang_tiles(ex, p);
    const auto tmp = dir_ / (hex(k) + ".tmp");
    {
        std::ofstream out(tmp, std::ios::binary);
        const std::uint64_t count = set.tiles.size();
        out.write(reinterpret_cast<const char*>(&kMagic), 4);
        out.write(reinterpret_cast<const char*>(&kVersion), 4);
        out.write(reinterpret_cast<const char*>(&k), 8);
        out.write(reinterpret_cast<const char*>(&count), 8);
        for (const auto& t : set.tiles) {
            const std::int32_t meta[6] = {t.n, t.e, t.s, t.w, t.variant, static_cast<std::int32_t>(t.type)};
            out.write(reinterpret_cast<const char*>(meta), sizeof meta);
            out.write(reinterpret_cast<const char*>(t.image.pixels.data()), std::streamsize(t.image.pixels.size() * sizeof(glm::vec3)));
        }
    }
    std::error_code ec;
    std::filesystem::rename(tmp, file, ec);  // atomic: readers see a whole entry or none
    if (ec) std::filesystem::remove(tmp, ec);
    evict();
    return set;
}

void TileCache::evict() {
    std::error_code ec;
    std::vector<std::pair<std::filesystem::file_time_type, std::filesystem::path>> entries;
    std::uint64_t total = 0;
    for (const auto& e : std::filesystem::directory_iterator(dir_, ec)) {
        if (!e.is_regular_file(ec) || e.path().extension() != ".tiles") continue;
        total += e.file_size(ec);
        entries.emplace_back(e.last_write_time(ec), e.path());
    }
    std::sort(entries.begin(), entries.end());
    for (const auto& [time, path] : entries) {
        if (total <= max_bytes_) break;
        const auto size = std::filesystem::file_size(path, ec);
        if (std::filesystem::remove(path, ec)) total -= size;
    }
}

}  // namespace sylva::texture
