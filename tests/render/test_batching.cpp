// Instancing: the number of draw calls does not grow with the number of trees.
#include <cmath>
#include <cstdio>

#include <glm/gtc/packing.hpp>

#include "render_support.h"

using namespace sylva;
using test::RenderTest;

TEST_F(RenderTest, InstancedDrawCallsAndMeshBuffersDoNotGrowWithTrees) {
    // Eleven trees, one of each species (between them every element mesh the species grow),
    // against 110 trees of the same mix.
    const std::size_t meshes = test::env().elements.size();
    std::string mix;
    for (const auto& name : test::env().species.names())
        mix += (mix.empty() ? "" : ", ") + std::string(R"({"name": ")") + name + R"(", "height": [11, 12]})";
    const char* fmt = R"({"seed": 1, "forest": {"trees": %d, "species": [%s]}, "ground": {"undergrowth": {"density": 0}},
                         "image": {"width": 160, "height": 90}, "quality": {"batching": "instanced", "foliage": "none",
                                                                    "lod": {"coarse_px": 0, "cull_px": 0, "frustum_cull": false, "tree_px": 0}}})";
    std::vector<char> text(mix.size() + 512);
    std::snprintf(text.data(), text.size(), fmt, 11, mix.c_str());
    const auto one = test::render_json(text.data());
    std::snprintf(text.data(), text.size(), fmt, 110, mix.c_str());
    const auto hundred = test::render_json(text.data());
    EXPECT_EQ(one.stats.batching, "instanced");
    EXPECT_LE(one.stats.draw_calls, 2 + meshes);                // sky, ground, one per element mesh in use
    EXPECT_GE(one.stats.draw_calls, 2 + 6);                     // the mix grows at least six kinds of element
    EXPECT_EQ(one.stats.draw_calls, hundred.stats.draw_calls);  // however many trees
    EXPECT_EQ(one.stats.mesh_bytes, hundred.stats.mesh_bytes);
    EXPECT_EQ(one.stats.instances, one.elements);
    EXPECT_EQ(hundred.stats.instances, hundred.elements);
    EXPECT_GT(hundred.elements, 5 * one.elements);
}

TEST_F(RenderTest, PerElementBatchingDrawsEachInstance) {
    const auto r = test::render_json(
        R"({"forest": {"trees": 5}, "image": {"width": 160, "height": 90}, "quality": {"batching": "per_element", "foliage": "none", "lod": {"coarse_px": 0, "cull_px": 0, "frustum_cull": false, "tree_px": 0}}})");
    EXPECT_EQ(r.stats.batching, "per_element");
    EXPECT_EQ(r.stats.draw_calls, r.stats.instances + 2);
}

TEST_F(RenderTest, BatchingDoesNotChangeThePicture) {
    const char* base = R"({"seed": 9, "forest": {"trees": 8}, "image": {"width": 200, "height": 120}, "quality": {"batching": "%s"}})";
    char a[256], b[256];
    std::snprintf(a, sizeof a, base, "instanced");
    std::snprintf(b, sizeof b, base, "per_element");
    const auto ia = test::render_json(a), ib = test::render_json(b);
    EXPECT_EQ(ia.image().id, ib.image().id);
    EXPECT_EQ(ia.image().rgba_half, ib.image().rgba_half);
}

TEST_F(RenderTest, DefaultBatchingIsInstanced) {
    const auto r = test::render_json(R"({"forest": {"trees": 2}, "image": {"width": 64, "height": 64}})");
    EXPECT_EQ(r.stats.batching, "instanced");
}

// Element LOD (quality.lod): a forest far enough away draws many elements with their coarse
// mesh and culls the thinnest, with far fewer triangles and nearly the same picture; draw
// calls stay one per element mesh and level.
TEST_F(RenderTest, ElementLodCutsTrianglesNotThePicture) {
    const char* base = R"({"seed": 4, "forest": {"trees": 40, "spacing": 5}, "image": {"width": 480, "height": 270},
                          "quality": {"foliage": "none", "lod": %s}})";
    char a[512], b[512];
    std::snprintf(a, sizeof a, base, "{}");
    std::snprintf(b, sizeof b, base, R"({"coarse_px": 0, "cull_px": 0, "frustum_cull": false})");
    const auto lod = test::render_json(a), full = test::render_json(b);
    EXPECT_GT(lod.stats.coarse_instances, 0u);
    EXPECT_GT(lod.stats.coarse_instances + lod.stats.culled_instances, lod.stats.instances / 2);
    EXPECT_GT(lod.stats.culled_instances, 0u);
    EXPECT_EQ(full.stats.coarse_instances + full.stats.culled_instances, 0u);
    EXPECT_LT(2 * lod.stats.triangles, full.stats.triangles);
    EXPECT_LE(lod.stats.draw_calls, 2 + 2 * test::env().elements.size());
    const auto& x = lod.image().rgba_half;
    const auto& y = full.image().rgba_half;
    ASSERT_EQ(x.size(), y.size());
    // Mean absolute difference of linear colour, and the share of pixels that changed at all.
    double diff = 0.0;
    std::size_t changed = 0;
    for (std::size_t i = 0; i < x.size(); i += 4) {
        double d = 0.0;
        for (int c = 0; c < 3; ++c) d += std::abs(double(glm::unpackHalf1x16(x[i + c])) - double(glm::unpackHalf1x16(y[i + c])));
        diff += d / 3.0;
        changed += d > 0.02;
    }
    const double px = double(x.size() / 4);
    std::printf("lod: %llu of %llu instances coarse, %llu culled, %llu → %llu triangles; mean |Δ| %.4f, %.2f %% of pixels changed\n",
                (unsigned long long)lod.stats.coarse_instances, (unsigned long long)lod.stats.instances,
                (unsigned long long)lod.stats.culled_instances, (unsigned long long)full.stats.triangles,
                (unsigned long long)lod.stats.triangles, diff / px, 100.0 * double(changed) / px);
    // Bare crowns (no foliage) of trees 15 to 40 m tall hold many sub-pixel twigs, which the
    // cull removes: this is the worst case for the picture, leaves hide most of it. The
    // bounds were 0.01 and 3 % for the old small sample trees, before 774d2b0; measured now
    // (lavapipe) mean |Δ| 0.0159 and 5.89 % of pixels changed, both over the old bounds, so
    // 0.02 and 6.5 % (1.26× and 1.10× margin). The failure they still catch, measured: every
    // element culled (cull_px 12: 3 triangles left, the trees gone) measures 0.0430 and
    // 7.03 %: 7 % (774d2b0's bound) let the pixel count pass a frame with no trees at all.
    EXPECT_LT(diff / px, 0.02);
    EXPECT_LT(double(changed) / px, 0.065);
}
