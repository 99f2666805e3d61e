// The cache of grown forests: what its key holds (and what it must not), hits that share
// the cached object, byte accounting, LRU eviction at the bound, forests over the bound,
// concurrent callers of one key, and plan_scene the same with and without it.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstring>
#include <fstream>
#include <mutex>
#include <stdexcept>
#include <thread>

#include <gtest/gtest.h>

#include "cpu_profile.h"
#include "sylva/frame/scene_plan.h"
#include "sylva/scene/forest_cache.h"
#include "test_support.h"

namespace sylva {
namespace {

using namespace std::chrono_literals;

scene::SceneSpec parse(const char* json) { return scene::parse_scene(json); }

const char* kBase = R"({"seed": 5, "forest": {"trees": 3, "species": [{"name": "oak", "weight": 2}, {"name": "birch"}]},
                        "image": {"width": 64, "height": 48}, "quality": {"lod": {"tree_px": 0}}})";

scene::ForestKey key_of(const scene::SceneSpec& s) { return scene::forest_key(s, test::default_elements(), test::default_species()); }

// Equal forests: placements, every tree's topology and instance count, rest poses.
bool same_forest(const scene::Forest& a, const scene::Forest& b) {
    if (a.placements.size() != b.placements.size() || a.trees.size() != b.trees.size() || a.rest.size() != b.rest.size() ||
        a.elements != b.elements || a.joints != b.joints)
        return false;
    for (std::size_t i = 0; i < a.placements.size(); ++i) {
        const auto &p = a.placements[i], &q = b.placements[i];
        if (p.position != q.position || p.yaw != q.yaw || p.scale != q.scale || p.species != q.species || p.seed != q.seed) return false;
    }
    for (std::size_t i = 0; i < a.trees.size(); ++i) {
        if (a.trees[i].topology_hash != b.trees[i].topology_hash || a.trees[i].instances.size() != b.trees[i].instances.size() ||
            a.trees[i].foliage.size() != b.trees[i].foliage.size())
            return false;
        if (a.rest[i].rotations != b.rest[i].rotations || a.rest[i].joint_base != b.rest[i].joint_base) return false;
    }
    return true;
}

scene::Forest grow(const scene::SceneSpec& s) { return scene::build_forest(s, test::default_elements(), test::default_species()); }

// A forest of `trees` trees of `instances` element instances each, made by hand: its
// estimated size is known exactly.
scene::Forest synthetic(std::size_t trees, std::size_t instances) {
    scene::Forest f;
    f.placements.resize(trees);
    f.trees.resize(trees);
    f.rest.resize(trees);
    for (auto& t : f.trees) t.instances.resize(instances);
    for (auto& r : f.rest) r.joint_base.resize(instances);
    f.elements = trees * instances;
    return f;
}

scene::ForestKey named(const std::string& name) {
    scene::ForestKey k;
    k.bytes = name;
    k.hash = std::hash<std::string>{}(name);
    return k;
}

TEST(ForestKey, HoldsWhatGrowsTheForestAndNothingElse) {
    const scene::SceneSpec base = parse(kBase);
    const scene::ForestKey k = key_of(base);
    EXPECT_FALSE(k.bytes.empty());
    EXPECT_EQ(key_of(parse(kBase)), k) << "equal scenes, equal keys";
    // Each of these grows another forest: another key.
    const char* growing[] = {
        R"({"seed": 6, "forest": {"trees": 3, "species": [{"name": "oak", "weight": 2}, {"name": "birch"}]}})",
        R"({"seed": 5, "forest": {"trees": 4, "species": [{"name": "oak", "weight": 2}, {"name": "birch"}]}})",
        R"({"seed": 5, "forest": {"trees": 3, "species": [{"name": "oak", "weight": 2}, {"name": "spruce"}]}})",
        R"({"seed": 5, "forest": {"trees": 3, "species": [{"name": "birch"}, {"name": "oak", "weight": 2}]}})",
        R"({"seed": 5, "forest": {"trees": 3, "species": [{"name": "oak", "weight": 0.05}, {"name": "birch"}]}})",
        R"({"seed": 5, "forest": {"trees": 3, "spacing": 4, "species": [{"name": "oak", "weight": 2}, {"name": "birch"}]}})",
        R"({"seed": 5, "forest": {"trees": 3, "area": {"width": 30, "depth": 30}, "species": [{"name": "oak", "weight": 2}, {"name": "birch"}]}})",
        R"({"seed": 5, "forest": {"trees": 3, "area": {"width": 30, "depth": 31}, "species": [{"name": "oak", "weight": 2}, {"name": "birch"}]}})",
        R"({"seed": 5, "forest": {"trees": 3, "season": "winter", "species": [{"name": "oak", "weight": 2}, {"name": "birch"}]}})",
    };
    const scene::Forest base_forest = grow(base);
    for (const char* g : growing) {
        const scene::SceneSpec s = parse(g);
        EXPECT_FALSE(key_of(s) == k) << g;
        EXPECT_NE(key_of(s).hash, k.hash) << g;
        EXPECT_FALSE(same_forest(grow(s), base_forest)) << "the field does grow another forest: " << g;
    }
    // Each of these only looks at the same forest otherwise: the same key, and the same forest.
    const char* viewing[] = {
        R"({"camera": {"position": [-30, 12, -30], "target": [0, 4, 0], "fov_deg": 30}})",
        R"({"camera": {"projection": "fisheye", "position": [0, 1.3, 0], "target": [0, 30, 0], "up": [0, 0, 1]}})",
        R"({"camera": {"projection": "orthographic", "ortho_height_m": 50}})",
        R"({"time": 2.5})",
        R"({"wind": {"strength": 9, "direction": [0, 1], "gustiness": 0.1}})",
        R"({"image": {"width": 320, "height": 200, "msaa": 4, "exposure": 2}})",
        R"({"output": {"format": "gif", "frames": 4, "fps": 8}})",
        R"({"light": {"sun_intensity": 5}})",
        R"({"quality": {"foliage": "geometry", "batching": "per_element", "lod": {"cull_px": 2}}})",
        R"({"bark": {"exemplar": "plated"}})",
        R"({"forest": {"season": "autumn"}})",
        R"({"forest": {"season": "spring"}})",
    };
    for (const char* v : viewing) {
        nlohmann::json j = nlohmann::json::parse(kBase);
        j.merge_patch(nlohmann::json::parse(v));
        const scene::SceneSpec s = scene::parse_scene_json(j);
        EXPECT_EQ(key_of(s), k) << v;
        EXPECT_TRUE(same_forest(grow(s), base_forest)) << v;
    }
}

TEST(ForestKey, HoldsTheContentHashesOfTheElementsAndTheSpecies) {
    test::TempDir dir;
    std::filesystem::copy(test::assets_dir() / "elements", dir.path() / "elements");
    std::filesystem::copy(test::assets_dir() / "species", dir.path() / "species");
    const scene::SceneSpec s = parse(kBase);
    const auto& el = test::default_elements();
    const auto& sp = test::default_species();
    {
        const auto copy = model::SpeciesLibrary::load(dir.path() / "species", el);
        EXPECT_EQ(scene::forest_key(s, el, copy), key_of(s)) << "the same files: the same key";
    }
    std::ofstream(dir.path() / "species" / "oak.json", std::ios::app) << "\n";
    const auto edited = model::SpeciesLibrary::load(dir.path() / "species", el);
    EXPECT_FALSE(scene::forest_key(s, el, edited) == key_of(s)) << "another species library";
    std::ofstream(dir.path() / "elements" / "NOTES.txt") << "a file beside the elements\n";
    const auto elements = model::ElementSet::load(dir.path() / "elements");
    EXPECT_FALSE(scene::forest_key(s, elements, sp) == key_of(s)) << "another element set";
}

TEST(ForestCache, KeysAreComparedInFullNotByTheirHash) {
    scene::ForestCache cache(64 << 20);
    scene::ForestKey a = named("a"), b = named("b");
    b.hash = a.hash;  // a collision
    const auto fa = cache.get_or_build(a, [] { return synthetic(1, 1); });
    const auto fb = cache.get_or_build(b, [] { return synthetic(2, 1); });
    EXPECT_EQ(fa.outcome, scene::CacheOutcome::Miss);
    EXPECT_EQ(fb.outcome, scene::CacheOutcome::Miss) << "a colliding hash must not answer another key's forest";
    EXPECT_NE(fa.forest, fb.forest);
    EXPECT_EQ(fb.forest->trees.size(), 2u);
    EXPECT_EQ(cache.get_or_build(a, [] { return synthetic(3, 1); }).forest, fa.forest);
    EXPECT_EQ(cache.get_or_build(b, [] { return synthetic(3, 1); }).forest, fb.forest);
    EXPECT_EQ(cache.stats().entries, 2u);
}

TEST(ForestCache, AnEqualKeyHitsTheSameObjectAndOtherForestsMiss) {
    scene::ForestCache cache(64 << 20);
    const auto& el = test::default_elements();
    const auto& sp = test::default_species();
    const scene::SceneSpec base = parse(kBase);
    const auto first = cache.get_or_build(base, el, sp);
    EXPECT_EQ(first.outcome, scene::CacheOutcome::Miss);
    ASSERT_TRUE(first.forest);
    EXPECT_TRUE(same_forest(*first.forest, grow(base)));
    // Another camera, time and size: the very same object.
    scene::SceneSpec view = base;
    view.camera.automatic = false;
    view.camera.position = glm::vec3(-20.0f, 10.0f, -20.0f);
    view.time = 3.0f;
    view.image.width = 640;
    view.image.height = 480;
    const auto again = cache.get_or_build(view, el, sp);
    EXPECT_EQ(again.outcome, scene::CacheOutcome::Hit);
    EXPECT_EQ(again.forest.get(), first.forest.get()) << "a hit shares the cached forest, it does not copy it";
    // Another seed, species or tree count: grown anew.
    scene::SceneSpec seed = base, species = base, count = base;
    seed.seed = 6;
    species.forest.species[1].name = "spruce";
    count.forest.trees = 4;
    for (const auto* s : {&seed, &species, &count}) {
        const auto r = cache.get_or_build(*s, el, sp);
        EXPECT_EQ(r.outcome, scene::CacheOutcome::Miss);
        EXPECT_NE(r.forest.get(), first.forest.get());
        EXPECT_TRUE(same_forest(*r.forest, grow(*s)));
    }
    const auto st = cache.stats();
    EXPECT_EQ(st.hits, 1u);
    EXPECT_EQ(st.misses, 4u);
    EXPECT_EQ(st.entries, 4u);
    EXPECT_EQ(st.evictions, 0u);
}

TEST(ForestCache, BytesAreTheForestsVectorsAndTheEntrysBookkeeping) {
    const scene::Forest f = synthetic(3, 10);
    const std::size_t expected = sizeof(scene::Forest) + (3 * sizeof(model::TreePlacement) + 16) + (3 * sizeof(model::Tree) + 16) +
                                 (3 * sizeof(model::RestPose) + 16) + 3 * (10 * sizeof(model::ElementInstance) + 16) +
                                 3 * (10 * sizeof(std::uint32_t) + 16);
    EXPECT_EQ(scene::forest_bytes(f), expected);
    // Capacity counts, not size.
    scene::Forest reserved = synthetic(3, 10);
    reserved.trees[0].instances.reserve(100);
    EXPECT_EQ(scene::forest_bytes(reserved), expected + 90 * sizeof(model::ElementInstance));
    // A real forest: at least its instances and rotations.
    const scene::Forest real = grow(parse(kBase));
    EXPECT_GE(scene::forest_bytes(real), real.elements * sizeof(model::ElementInstance) + real.joints * sizeof(glm::quat));

    // What the cache keeps is shrunk to fit: growth reserves every tree for its species'
    // element limit.
    scene::ForestCache shrinking(64 << 20);
    const auto kept = shrinking.get_or_build(parse(kBase), test::default_elements(), test::default_species());
    EXPECT_LT(scene::forest_bytes(*kept.forest), scene::forest_bytes(real));
    for (const auto& t : kept.forest->trees) EXPECT_EQ(t.instances.capacity(), t.instances.size());
    EXPECT_TRUE(same_forest(*kept.forest, real));
    EXPECT_EQ(shrinking.stats().bytes, scene::ForestCache::entry_bytes(key_of(parse(kBase)), *kept.forest));

    scene::ForestCache cache(64 << 20);
    const auto a = named("a"), b = named("bb");
    cache.get_or_build(a, [] { return synthetic(3, 10); });
    EXPECT_EQ(cache.stats().bytes, scene::ForestCache::entry_bytes(a, f));
    EXPECT_GT(scene::ForestCache::entry_bytes(a, f), scene::forest_bytes(f) + 2 * a.bytes.size());
    cache.get_or_build(b, [] { return synthetic(1, 4); });
    EXPECT_EQ(cache.stats().bytes, scene::ForestCache::entry_bytes(a, f) + scene::ForestCache::entry_bytes(b, synthetic(1, 4)));
    EXPECT_EQ(cache.stats().capacity_bytes, std::size_t(64) << 20);
    cache.clear();
    EXPECT_EQ(cache.stats().bytes, 0u);
    EXPECT_EQ(cache.stats().entries, 0u);
}

TEST(ForestCache, EvictsTheLeastRecentlyUsedAtItsBound) {
    const scene::Forest one = synthetic(4, 50);
    const auto a = named("a"), b = named("b"), c = named("c");
    const std::size_t entry = scene::ForestCache::entry_bytes(a, one);
    scene::ForestCache cache(2 * entry + entry / 2);  // room for two
    int builds = 0;
    auto build = [&] {
        ++builds;
        return synthetic(4, 50);
    };
    cache.get_or_build(a, build);
    cache.get_or_build(b, build);
    EXPECT_EQ(cache.stats().entries, 2u);
    EXPECT_EQ(cache.get_or_build(a, build).outcome, scene::CacheOutcome::Hit);  // a is now the most recent
    cache.get_or_build(c, build);                                               // evicts b, not a
    auto st = cache.stats();
    EXPECT_EQ(st.entries, 2u);
    EXPECT_EQ(st.evictions, 1u);
    EXPECT_LE(st.bytes, st.capacity_bytes);
    EXPECT_EQ(st.bytes, 2 * entry);
    EXPECT_EQ(cache.get_or_build(a, build).outcome, scene::CacheOutcome::Hit);
    EXPECT_EQ(cache.get_or_build(c, build).outcome, scene::CacheOutcome::Hit);
    EXPECT_EQ(builds, 3);
    EXPECT_EQ(cache.get_or_build(b, build).outcome, scene::CacheOutcome::Miss) << "b was the least recently used";
    EXPECT_EQ(builds, 4);
    // b's return evicted a (c was used after a).
    EXPECT_EQ(cache.get_or_build(c, build).outcome, scene::CacheOutcome::Hit);
    EXPECT_EQ(cache.get_or_build(a, build).outcome, scene::CacheOutcome::Miss);
    EXPECT_EQ(cache.stats().evictions, 3u);
}

TEST(ForestCache, AForestOverTheBoundIsAnsweredButNotKept) {
    const auto small = named("small"), big = named("big");
    scene::ForestCache cache(scene::ForestCache::entry_bytes(small, synthetic(1, 10)) + 64);
    cache.get_or_build(small, [] { return synthetic(1, 10); });
    const auto r = cache.get_or_build(big, [] { return synthetic(10, 100); });
    ASSERT_TRUE(r.forest);
    EXPECT_EQ(r.outcome, scene::CacheOutcome::Miss);
    EXPECT_EQ(r.forest->trees.size(), 10u);
    auto st = cache.stats();
    EXPECT_EQ(st.entries, 1u) << "the small forest stays: nothing is evicted for a forest that cannot fit";
    EXPECT_EQ(st.evictions, 0u);
    EXPECT_EQ(st.too_large, 1u);
    EXPECT_EQ(cache.get_or_build(big, [] { return synthetic(10, 100); }).outcome, scene::CacheOutcome::Miss);
    EXPECT_EQ(cache.get_or_build(small, [] { return synthetic(1, 10); }).outcome, scene::CacheOutcome::Hit);
    // A real forest that will not be kept is answered as grown.
    const auto real = cache.get_or_build(parse(kBase), test::default_elements(), test::default_species());
    EXPECT_EQ(real.outcome, scene::CacheOutcome::Miss);
    ASSERT_FALSE(real.forest->trees.empty());
    EXPECT_EQ(real.forest->trees[0].instances.capacity(), real.forest->trees[0].instances.size())
        << "grow_tree returns every tree exactly as large as it grew";
    EXPECT_EQ(cache.stats().too_large, 3u);
}

TEST(ForestCache, CapacityZeroIsOff) {
    scene::ForestCache cache(0);
    int builds = 0;
    for (int i = 0; i < 2; ++i) {
        const auto r = cache.get_or_build(named("a"), [&] {
            ++builds;
            return synthetic(1, 1);
        });
        EXPECT_EQ(r.outcome, scene::CacheOutcome::Off);
    }
    EXPECT_EQ(builds, 2);
    EXPECT_EQ(cache.stats().entries, 0u);
    EXPECT_EQ(cache.stats().misses, 0u);
    const auto grown = cache.get_or_build(parse(kBase), test::default_elements(), test::default_species());
    EXPECT_EQ(grown.outcome, scene::CacheOutcome::Off);
    EXPECT_TRUE(same_forest(*grown.forest, grow(parse(kBase))));
}

// Callers of one missing key at once: one grows, the others wait for it and share its
// forest (one object); a failure reaches every waiter and is not cached.
TEST(ForestCache, ConcurrentCallersOfOneKeyGrowItOnce) {
    scene::ForestCache cache(64 << 20);
    constexpr int kThreads = 8;
    std::mutex m;
    std::condition_variable cv;
    bool release = false;
    std::atomic<int> builds{0};
    auto build = [&] {
        ++builds;
        std::unique_lock<std::mutex> lock(m);
        cv.wait_for(lock, 5s, [&] { return release; });  // every other caller arrives meanwhile
        return synthetic(2, 3);
    };
    std::vector<scene::ForestCache::Result> results(kThreads);
    std::vector<std::thread> threads;
    for (int i = 0; i < kThreads; ++i) threads.emplace_back([&, i] { results[i] = cache.get_or_build(named("k"), build); });
    // Let them all reach the cache: all but the grower wait on it.
    for (int spin = 0; spin < 2500 && cache.stats().shared < kThreads - 1; ++spin) std::this_thread::sleep_for(2ms);
    {
        std::lock_guard<std::mutex> lock(m);
        release = true;
    }
    cv.notify_all();
    for (auto& t : threads) t.join();
    EXPECT_EQ(builds, 1);
    int misses = 0;
    for (const auto& r : results) {
        ASSERT_TRUE(r.forest);
        EXPECT_EQ(r.forest.get(), results[0].forest.get());
        misses += r.outcome == scene::CacheOutcome::Miss;
    }
    EXPECT_EQ(misses, 1);
    const auto st = cache.stats();
    EXPECT_EQ(st.misses, 1u);
    EXPECT_EQ(st.hits + st.shared, std::uint64_t(kThreads - 1));
    EXPECT_EQ(st.shared, std::uint64_t(kThreads - 1));

    // A grower that fails: its waiters get its exception; the next caller grows again.
    std::atomic<int> failures{0};
    release = false;
    auto failing = [&]() -> scene::Forest {
        std::unique_lock<std::mutex> lock(m);
        cv.wait_for(lock, 5s, [&] { return release; });
        throw scene::SceneError("/forest/trees", "no room");
    };
    const std::uint64_t shared_before = cache.stats().shared;
    threads.clear();
    for (int i = 0; i < 4; ++i)
        threads.emplace_back([&] {
            try {
                cache.get_or_build(named("fails"), failing);
            } catch (const scene::SceneError& e) {
                if (e.issues()[0].field == "/forest/trees") ++failures;
            }
        });
    for (int spin = 0; spin < 2500 && cache.stats().shared < shared_before + 3; ++spin) std::this_thread::sleep_for(2ms);
    {
        std::lock_guard<std::mutex> lock(m);
        release = true;
    }
    cv.notify_all();
    for (auto& t : threads) t.join();
    EXPECT_EQ(failures, 4);
    EXPECT_EQ(cache.get_or_build(named("fails"), [] { return synthetic(1, 1); }).outcome, scene::CacheOutcome::Miss);
}

// Real forests from many threads, several keys each, through a cache small enough to evict:
// every answer equals the forest grown alone.
TEST(ForestCache, ConcurrentGetOrBuildOfRealForestsIsSafeAndEqual) {
    const auto& el = test::default_elements();
    const auto& sp = test::default_species();
    std::vector<scene::SceneSpec> specs;
    std::vector<scene::Forest> expected;
    for (std::uint32_t seed = 1; seed <= 4; ++seed) {
        specs.push_back(parse(kBase));
        specs.back().seed = seed;
        expected.push_back(grow(specs.back()));
    }
    scene::Forest kept = expected[0];
    scene::shrink_to_fit(kept);  // as the cache keeps it
    std::size_t one = 0;         // the largest of the four: the cache holds two at most
    for (const auto& e : expected) {
        scene::Forest k = e;
        scene::shrink_to_fit(k);
        one = std::max(one, scene::ForestCache::entry_bytes(key_of(specs[0]), k));
    }
    scene::ForestCache cache(2 * one);
    std::atomic<int> wrong{0};
    std::vector<std::thread> threads;
    for (int t = 0; t < 6; ++t)
        threads.emplace_back([&, t] {
            for (int i = 0; i < 12; ++i) {
                const std::size_t s = static_cast<std::size_t>(t + i) % specs.size();
                const auto r = cache.get_or_build(specs[s], el, sp);
                if (!r.forest || !same_forest(*r.forest, expected[s])) ++wrong;
            }
        });
    for (auto& th : threads) th.join();
    EXPECT_EQ(wrong, 0);
    const auto st = cache.stats();
    EXPECT_EQ(st.hits + st.misses + st.shared, 72u);
    EXPECT_LE(st.bytes, st.capacity_bytes);
    EXPECT_LT(st.entries, 4u);
    EXPECT_GT(st.evictions, 0u);
}

bool same_plan(const frame::ScenePlan& a, const frame::ScenePlan& b) {
    const auto& fa = a.first_frame;
    const auto& fb = b.first_frame;
    auto bytes_equal = [](const auto& x, const auto& y) {
        return x.size() == y.size() && (x.empty() || std::memcmp(x.data(), y.data(), x.size() * sizeof(x[0])) == 0);
    };
    return same_forest(*a.forest, *b.forest) && bytes_equal(fa.instances(), fb.instances()) && bytes_equal(fa.palette(), fb.palette()) &&
           bytes_equal(fa.foliage(), fb.foliage()) && bytes_equal(fa.ranges(), fb.ranges()) &&
           a.params.camera.view == b.params.camera.view && a.params.camera.proj == b.params.camera.proj &&
           a.cost.device_bytes() == b.cost.device_bytes() && a.cost.primitives == b.cost.primitives && a.cost.work_ms() == b.cost.work_ms();
}

TEST(ForestCache, PlanSceneIsTheSameWithAndWithoutIt) {
    const auto& el = test::default_elements();
    const auto& sp = test::default_species();
    const frame::DeviceProfile device = test::cpu_profile();
    scene::ForestCache cache;
    scene::SceneSpec s = parse(kBase);
    s.time = 1.25f;
    const frame::ScenePlan plain = frame::plan_scene(device, el, sp, s, frame::PlanOptions{{}, nullptr, 1, nullptr});
    EXPECT_EQ(plain.tree_cache, scene::CacheOutcome::Off);
    const frame::ScenePlan cold = frame::plan_scene(device, el, sp, s, frame::PlanOptions{{}, nullptr, 1, &cache});
    EXPECT_EQ(cold.tree_cache, scene::CacheOutcome::Miss);
    const frame::ScenePlan warm = frame::plan_scene(device, el, sp, s, frame::PlanOptions{{}, nullptr, 1, &cache});
    EXPECT_EQ(warm.tree_cache, scene::CacheOutcome::Hit);
    EXPECT_EQ(warm.forest.get(), cold.forest.get()) << "the plan holds the cached forest";
    EXPECT_GT(plain.first_frame.instances().size(), 0u);
    EXPECT_TRUE(same_plan(plain, cold));
    EXPECT_TRUE(same_plan(plain, warm));
    // Another view of the cached forest plans as without the cache.
    scene::SceneSpec other = s;
    other.camera.automatic = false;
    other.camera.position = glm::vec3(-25.0f, 8.0f, -25.0f);
    other.camera.target = glm::vec3(0.0f, 4.0f, 0.0f);
    other.time = 4.0f;
    other.image.width = 200;
    const frame::ScenePlan other_plain = frame::plan_scene(device, el, sp, other, frame::PlanOptions{{}, nullptr, 1, nullptr});
    const frame::ScenePlan other_cached = frame::plan_scene(device, el, sp, other, frame::PlanOptions{{}, nullptr, 1, &cache});
    EXPECT_EQ(other_cached.tree_cache, scene::CacheOutcome::Hit);
    EXPECT_TRUE(same_plan(other_plain, other_cached));
    EXPECT_FALSE(same_plan(plain, other_plain)) << "the comparison sees another view";
    // A refused forest is refused the same way on a hit.
    scene::SceneSpec crowded = parse(R"({"forest": {"trees": 500, "spacing": 5, "area": {"width": 20, "depth": 20}}})");
    EXPECT_THROW(frame::plan_scene(device, el, sp, crowded, frame::PlanOptions{{}, nullptr, 1, &cache}), scene::SceneError);
    EXPECT_THROW(frame::plan_scene(device, el, sp, crowded, frame::PlanOptions{{}, nullptr, 1, &cache}), scene::SceneError);
}

}  // namespace
}  // namespace sylva
