// Instancing: the number of draw calls does not grow with the number of trees.
#include <cstdio>

#include "render_support.h"

using namespace sylva;
using test::RenderTest;

TEST_F(RenderTest, InstancedDrawCallsAndMeshBuffersDoNotGrowWithTrees) {
    // A one-tree forest whose tree uses every element mesh, against a hundred trees.
    const std::size_t meshes = test::env().elements.size();
    const char* fmt = R"({"seed": %d, "forest": {"trees": %d, "species": [{"name": "birch"}]},
                         "image": {"width": 160, "height": 90}, "quality": {"batching": "instanced", "foliage": "none"}})";
    char text[512];
    render::SceneResult one;
    for (int seed = 1; seed <= 50; ++seed) {
        std::snprintf(text, sizeof text, fmt, seed, 1);
        one = test::render_json(text);
        if (one.stats.draw_calls == 2 + meshes) break;
    }
    ASSERT_EQ(one.stats.draw_calls, 2 + meshes) << "no single tree among 50 seeds uses every element";
    std::snprintf(text, sizeof text, fmt, 1, 100);
    const auto hundred = test::render_json(text);
    EXPECT_EQ(one.stats.batching, "instanced");
    EXPECT_EQ(one.stats.draw_calls, hundred.stats.draw_calls);  // sky, ground, one per element mesh
    EXPECT_EQ(one.stats.mesh_bytes, hundred.stats.mesh_bytes);
    EXPECT_EQ(one.stats.instances, one.elements);
    EXPECT_EQ(hundred.stats.instances, hundred.elements);
    EXPECT_GT(hundred.elements, 50 * one.elements / 2);
}

TEST_F(RenderTest, PerElementBatchingDrawsEachInstance) {
    const auto r = test::render_json(R"({"forest": {"trees": 5}, "image": {"width": 160, "height": 90}, "quality": {"batching": "per_element", "foliage": "none"}})");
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

TEST_F(RenderTest, AutoBatchingFollowsTheDevice) {
    const auto r = test::render_json(R"({"forest": {"trees": 2}, "image": {"width": 64, "height": 64}})");
    EXPECT_EQ(r.stats.batching, "instanced");
}
