// The bounded cache of grown forests: its key, the byte estimate, LRU eviction and the
// single growth of a key wanted by several callers at once (see forest_cache.h).
#include "sylva/scene/forest_cache.h"

#include <cstring>
#include <new>
#include <stdexcept>
#include <type_traits>
#include <utility>

#include <xxhash.h>

#include "sylva/model/error.h"

namespace sylva::scene {

namespace {

// Tags the layout of the key bytes; change it with the fields.
constexpr char kKeyVersion[] = "sylva.forest.v4";

template <typename T>
void put(std::string& out, T v) {
    static_assert(std::is_trivially_copyable_v<T>);
    char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    out.append(b, sizeof(T));
}
void put_string(std::string& out, const std::string& s) {
    put(out, static_cast<std::uint64_t>(s.size()));
    out += s;
}

// The malloc chunk header glibc adds to every block.
constexpr std::size_t kBlockHeader = 16;

// A vector's heap block: its capacity, or (shrunk) its size.
template <typename T>
std::size_t vector_bytes(const std::vector<T>& v, bool shrunk) {
    const std::size_t n = shrunk ? v.size() : v.capacity();
    return n == 0 ? 0 : n * sizeof(T) + kBlockHeader;
}

std::size_t forest_bytes(const Forest& f, bool shrunk) {
    std::size_t n = sizeof(Forest) + vector_bytes(f.placements, shrunk) + vector_bytes(f.trees, shrunk) + vector_bytes(f.rest, shrunk) +
                    vector_bytes(f.prototype, shrunk) + vector_bytes(f.representative, shrunk) + vector_bytes(f.rest_trees, shrunk);
    for (const auto& t : f.trees) n += vector_bytes(t.instances, shrunk) + vector_bytes(t.foliage, shrunk);
    for (const auto& r : f.rest) n += vector_bytes(r.rotations, shrunk) + vector_bytes(r.joint_base, shrunk);
    return n;
}

std::size_t key_bytes(const ForestKey& key) {
    // Held twice, in the LRU entry and in the index.
    return 2 * (sizeof(ForestKey) + key.bytes.size() + kBlockHeader) + ForestCache::kEntryOverheadBytes;
}

}  // namespace

ForestKey forest_key(const SceneSpec& spec, const model::ElementSet& elements, const model::SpeciesLibrary& species) {
    // Every input of build_forest, each with a fixed width (floats by their bits), strings
    // length-prefixed: two different inputs cannot give the same bytes.
    ForestKey k;
    k.bytes.reserve(96);
    k.bytes.append(kKeyVersion, sizeof kKeyVersion);
    put(k.bytes, elements.content_hash());
    put(k.bytes, species.content_hash());
    put(k.bytes, spec.seed);
    put(k.bytes, spec.forest.trees);
    put(k.bytes, spec.forest.width_m);
    put(k.bytes, spec.forest.depth_m);
    put(k.bytes, spec.forest.spacing_m);
    put(k.bytes, spec.forest.clustering);
    put(k.bytes, spec.forest.suppressed);
    // Winter's forest has its deciduous trees leaf-off; every other season grows the same one
    // (its leaf colour is the frame's).
    put(k.bytes, static_cast<std::uint8_t>(spec.forest.season == Season::Winter));
    put(k.bytes, static_cast<std::uint64_t>(spec.forest.species.size()));
    for (const auto& s : spec.forest.species) {
        put_string(k.bytes, s.name);
        put(k.bytes, s.weight);
        put(k.bytes, static_cast<std::uint32_t>(s.size_by));
        put(k.bytes, s.size_min);
        put(k.bytes, s.size_max);
        put(k.bytes, s.elevation_min);
        put(k.bytes, s.elevation_max);
    }
    // The land: planting reads it (heights, slopes, bands).
    const auto& t = spec.terrain;
    put(k.bytes, t.relief_m);
    put(k.bytes, t.scale_m);
    put(k.bytes, t.roughness);
    put(k.bytes, t.seed);
    put(k.bytes, t.extent_m);
    put(k.bytes, t.max_slope_deg);
    put(k.bytes, t.map_hash);
    put(k.bytes, t.map ? t.map->cell() : 0.0f);
    put(k.bytes, t.map ? t.map->nx() : 0u);
    k.hash = XXH3_64bits(k.bytes.data(), k.bytes.size());
    return k;
}

std::size_t forest_bytes(const Forest& f) { return forest_bytes(f, false); }

void shrink_to_fit(Forest& f) {
    f.placements.shrink_to_fit();
    f.trees.shrink_to_fit();
    f.rest.shrink_to_fit();
    f.prototype.shrink_to_fit();
    f.representative.shrink_to_fit();
    f.rest_trees.shrink_to_fit();
    for (auto& t : f.trees) {
        t.instances.shrink_to_fit();
        t.foliage.shrink_to_fit();
    }
    for (auto& r : f.rest) {
        r.rotations.shrink_to_fit();
        r.joint_base.shrink_to_fit();
    }
}

const char* to_string(CacheOutcome o) {
    switch (o) {
        case CacheOutcome::Off: return "off";
        case CacheOutcome::Hit: return "hit";
        case CacheOutcome::Miss: return "miss";
        case CacheOutcome::Shared: return "shared";
    }
    return "off";
}

namespace {

// Called inside a catch block: a function that throws a new copy of the error being handled,
// of its own type where it is one of those a growth throws, else a runtime_error saying what.
std::function<void()> copy_of_current_error() {
    try {
        throw;
    } catch (const SceneError& e) {
        return [e] { throw SceneError(e); };
    } catch (const model::AssetError& e) {
        return [e] { throw model::AssetError(e); };
    } catch (const model::ModelError& e) {
        return [e] { throw model::ModelError(e); };
    } catch (const std::bad_alloc&) {
        return [] { throw std::bad_alloc(); };
    } catch (const std::exception& e) {
        return [what = std::string(e.what())] { throw std::runtime_error(what); };
    } catch (...) {
        return [] { throw std::runtime_error("growing the forest failed"); };
    }
}

}  // namespace

ForestCache::ForestCache(std::size_t capacity_bytes) : capacity_(capacity_bytes) { stats_.capacity_bytes = capacity_bytes; }

std::size_t ForestCache::entry_bytes(const ForestKey& key, const Forest& forest) {
    // The forest shares its block with the shared_ptr's control block (make_shared).
    return forest_bytes(forest) + key_bytes(key);
}

ForestCache::Result ForestCache::get_or_build(const SceneSpec& spec, const model::ElementSet& elements,
                                              const model::SpeciesLibrary& species) {
    auto build = [&] { return build_forest(spec, elements, species); };
    // Sets made in memory have no content hash: nothing tells two of them apart.
    if (capacity_ == 0 || elements.content_hash() == 0 || species.content_hash() == 0)
        return {std::make_shared<const Forest>(build()), CacheOutcome::Off};
    return get_or_build(forest_key(spec, elements, species), build);
}

ForestCache::Result ForestCache::get_or_build(const ForestKey& key, const std::function<Forest()>& build) {
    if (capacity_ == 0) return {std::make_shared<const Forest>(build()), CacheOutcome::Off};
    std::unique_lock<std::mutex> lock(mutex_);
    if (const auto it = index_.find(key); it != index_.end()) {
        lru_.splice(lru_.begin(), lru_, it->second);
        ++stats_.hits;
        return {it->second->forest, CacheOutcome::Hit};
    }
    if (const auto it = growing_.find(key); it != growing_.end()) {
        const auto pending = it->second;
        ++stats_.shared;
        lock.unlock();
        Grown grown = pending.get();
        if (grown.rethrow) (*grown.rethrow)();  // the grower's error, a copy of its own
        return {std::move(grown.forest), CacheOutcome::Shared};
    }
    std::promise<Grown> promise;
    growing_.emplace(key, promise.get_future().share());
    ++stats_.misses;
    lock.unlock();

    std::shared_ptr<const Forest> forest;
    try {
        Forest grown = build();
        // Shrinking copies every array (fresh pages): only for a forest that will be kept.
        if (forest_bytes(grown, true) + key_bytes(key) <= capacity_) shrink_to_fit(grown);
        forest = std::make_shared<const Forest>(std::move(grown));
    } catch (...) {
        lock.lock();
        growing_.erase(key);
        lock.unlock();
        promise.set_value({nullptr, std::make_shared<const std::function<void()>>(copy_of_current_error())});
        throw;
    }
    lock.lock();
    growing_.erase(key);
    try {
        insert_locked(key, forest);
    } catch (const std::bad_alloc&) {
        // No room for the bookkeeping: the forest is answered, not kept.
    }
    lock.unlock();
    promise.set_value({forest, nullptr});
    return {std::move(forest), CacheOutcome::Miss};
}

void ForestCache::insert_locked(const ForestKey& key, std::shared_ptr<const Forest> forest) {
    const std::size_t bytes = entry_bytes(key, *forest);
    if (bytes > capacity_) {
        ++stats_.too_large;
        return;
    }
    while (stats_.bytes + bytes > capacity_ && !lru_.empty()) {
        Entry& victim = lru_.back();
        stats_.bytes -= victim.bytes;
        index_.erase(victim.key);
        lru_.pop_back();
        ++stats_.evictions;
    }
    lru_.push_front({key, std::move(forest), bytes});
    try {
        index_.emplace(key, lru_.begin());
    } catch (...) {
        lru_.pop_front();
        throw;
    }
    stats_.bytes += bytes;
}

ForestCacheStats ForestCache::stats() const {
    std::lock_guard<std::mutex> lock(mutex_);
    ForestCacheStats s = stats_;
    s.entries = lru_.size();
    return s;
}

void ForestCache::clear() {
    std::lock_guard<std::mutex> lock(mutex_);
    index_.clear();
    lru_.clear();
    stats_.bytes = 0;
}

}  // namespace sylva::scene
