// Foliage (method §6) on the CPU side: the leaf cloud asset, the anchors, posed clouds.
#include <cmath>
#include <filesystem>
#include <set>

#include <gtest/gtest.h>

#include "sylva/model/animation.h"
#include "sylva/model/error.h"
#include "sylva/model/frame_instances.h"
#include "sylva/model/leaf_cloud.h"
#include "test_support.h"

using namespace sylva;
using test::default_elements;
using test::default_species;

namespace {

TEST(LeafCloud, TheShippedCloudIsAUnitClusterOfLeafQuads) {
    const auto c = model::LeafCloud::load(std::filesystem::path(SYLVA_TEST_ASSETS) / "foliage" / "leafcloud.gltf");
    EXPECT_EQ(c.indices.size() % 6, 0u);
    EXPECT_GE(c.indices.size() / 6, 100u) << "a cluster, not a few cards";
    EXPECT_GT(c.radius, 0.8f);
    EXPECT_LE(c.radius, 1.05f);
    for (const auto& uv : c.uvs) {
        EXPECT_GE(uv.x, 0.0f);
        EXPECT_LE(uv.y, 1.0f);
    }
}

TEST(LeafCloud, AMissingOrBrokenFileIsRefusedByName) {
    test::TempDir dir;
    const auto missing = dir.path() / "nothing.gltf";
    try {
        model::LeafCloud::load(missing);
        FAIL() << "a missing file must be refused";
    } catch (const model::AssetError& e) {
        EXPECT_NE(std::string(e.what()).find("nothing.gltf"), std::string::npos) << e.what();
    }
}

struct Grown {
    std::vector<model::Tree> trees;
    std::vector<model::TreePlacement> placements;
};

Grown grove() {
    Grown g;
    int k = 0;
    for (const char* name : {"oak", "birch", "spruce"}) {
        const int sp = default_species().find(name);
        for (std::uint64_t seed = 1; seed <= 4; ++seed) {
            model::TreePlacement p;
            p.position = glm::vec3(float(k) * 6.0f, 0.0f, 0.0f);
            p.species = sp;
            p.seed = seed;
            g.placements.push_back(p);
            g.trees.push_back(model::grow_tree(default_elements(), default_species().species()[std::size_t(sp)], sp, seed));
            ++k;
        }
    }
    return g;
}

TEST(Foliage, AnchorsComeFromTheRulesAndNeverSitOnTheTrunk) {
    const Grown g = grove();
    std::size_t clouds = 0;
    for (const auto& t : g.trees) {
        EXPECT_FALSE(t.foliage.empty()) << "every shipped species carries leaves";
        for (const auto& f : t.foliage) {
            ASSERT_LT(f.instance, t.instances.size());
            const auto& inst = t.instances[f.instance];
            const auto& e = default_elements()[inst.element];
            ASSERT_LT(f.anchor, e.foliage_anchors.size());
            EXPECT_NE(f.instance, 0u) << "never on the trunk base";
            // On a side branch, or on an end piece (a branch end: no leaf faces).
            EXPECT_TRUE(inst.order > 0 || e.leaf_faces.empty()) << e.name << " at order 0";
            EXPECT_GT(f.size, 0.0f);
        }
        clouds += t.foliage.size();
    }
    EXPECT_GT(clouds, 100u);
}

TEST(Foliage, CloudsFollowTheWindPoseAndVaryBySeed) {
    const Grown g = grove();
    model::FrameInstances calm, windy, gust;
    calm.pose(default_elements(), {g.trees, g.placements, {}, {}, 0.0f});
    model::Wind w;
    w.strength = 12.0f;
    windy.pose(default_elements(), {g.trees, g.placements, {}, w, 1.0f});
    gust.pose(default_elements(), {g.trees, g.placements, {}, w, 2.5f});
    std::size_t total = 0;
    for (const auto& t : g.trees) total += t.foliage.size();
    ASSERT_EQ(calm.foliage().size(), total);
    double moved = 0.0, moved_later = 0.0;
    std::set<std::uint32_t> variants;
    float tint_lo = 2.0f, tint_hi = 0.0f;
    for (std::size_t i = 0; i < total; ++i) {
        const auto& a = calm.foliage()[i];
        moved += glm::length(glm::vec3(windy.foliage()[i].centre_radius - a.centre_radius));
        moved_later += glm::length(glm::vec3(gust.foliage()[i].centre_radius - windy.foliage()[i].centre_radius));
        EXPECT_EQ(a.centre_radius.w, windy.foliage()[i].centre_radius.w);
        EXPECT_EQ(a.seed, windy.foliage()[i].seed) << "variety is per cloud, not per frame";
        variants.insert(a.variant);
        tint_lo = std::min(tint_lo, a.tint);
        tint_hi = std::max(tint_hi, a.tint);
        // Inside the frame's bounds, which include the clouds.
        for (int k = 0; k < 3; ++k) {
            EXPECT_GE(a.centre_radius[k] - a.centre_radius.w, calm.bounds_min()[k] - 1e-3f);
            EXPECT_LE(a.centre_radius[k] + a.centre_radius.w, calm.bounds_max()[k] + 1e-3f);
        }
    }
    EXPECT_GT(moved / double(total), 0.05) << "wind moves the clouds with their branches";
    EXPECT_GT(moved_later / double(total), 0.02) << "and keeps moving them";
    EXPECT_EQ(variants.size(), std::size_t(model::kFoliageYawVariants));
    EXPECT_LT(tint_lo, 0.95f);
    EXPECT_GT(tint_hi, 1.05f);
}

TEST(Foliage, EachCloudHangsOnItsAnchor) {
    // With no wind the cloud centre is the anchor pushed out by half the radius.
    const Grown g = grove();
    model::FrameInstances f;
    f.pose(default_elements(), {g.trees, g.placements, {}, {}, 0.0f});
    std::size_t c = 0;
    for (std::size_t t = 0; t < g.trees.size(); ++t)
        for (const auto& fi : g.trees[t].foliage) {
            const auto& inst = g.trees[t].instances[fi.instance];
            const auto& e = default_elements()[inst.element];
            const auto& rec = f.instances()[f.record_of(t, fi.instance)];
            // The element's own origin in world space, and its size.
            const glm::vec3 origin(rec.rows[0].w, rec.rows[1].w, rec.rows[2].w);
            const float scale = glm::length(glm::vec3(rec.rows[0].x, rec.rows[1].x, rec.rows[2].x));
            const float reach = scale * glm::length(e.bounds_max - e.bounds_min) * inst.stretch;
            const auto& cloud = f.foliage()[c++];
            EXPECT_LT(glm::length(glm::vec3(cloud.centre_radius) - origin), reach + cloud.centre_radius.w);
        }
}

}  // namespace
