// Tessellation on the device: agreement with the CPU reference, rounder silhouettes, no
// cracks at joins, statistics, goldens with and without.
#include <cmath>
#include <cstdio>

#include <glm/gtc/matrix_transform.hpp>

#include "render_support.h"
#include "sylva/model/frame_instances.h"
#include "sylva/model/tessellation.h"
#include "sylva/scene/forest_builder.h"

using namespace sylva;
using test::RenderTest;

namespace {

struct Posed {
    scene::SceneSpec spec;
    scene::Forest forest;
    model::FrameInstances frame;
    frame::FrameParams params;
};

// One oak at the origin, no wind, a given camera and tessellation.
Posed posed(const glm::vec3& eye, const glm::vec3& target, float max_level, std::uint32_t w = 240, std::uint32_t h = 180) {
    Posed p;
    p.spec = scene::parse_scene(
        R"({"seed": 2, "forest": {"trees": 1, "species": [{"name": "oak", "height": [8, 9]}]}, "wind": {"strength": 0}})");
    p.spec.image.width = w;
    p.spec.image.height = h;
    p.spec.camera.automatic = false;
    p.spec.camera.position = eye;
    p.spec.camera.target = target;
    p.spec.camera.fov_deg = 50.0f;
    p.forest = scene::build_forest(p.spec, test::env().elements, test::env().species);
    p.forest.placements[0].position = glm::vec3(0.0f);
    p.frame.pose(test::env().elements, {p.forest.trees, p.forest.placements, p.forest.rest, {}, 0.0f});
    p.params.camera = scene::resolve_camera(p.spec, glm::vec3(0.0f), glm::vec3(1.0f));
    p.params.light = p.spec.light;
    p.params.width = w;
    p.params.height = h;
    p.params.tess = frame::default_tessellation(test::env().renderer->caps());
    p.params.tess.max_level = max_level;
    p.params.tess.full_detail_distance = 100.0f;
    p.params.tess.lod_distance = 200.0f;
    p.params.tessellate = max_level > 1.0f;
    p.frame.cull(test::env().elements, frame::lod_view(p.params));
    return p;
}

frame::RenderedImage draw(Posed& p, frame::FrameStats& stats) { return test::env().renderer->render(p.frame, p.params, stats); }

// Ray / triangle (Möller–Trumbore); distance along the unit ray or -1.
float hit(const glm::vec3& o, const glm::vec3& d, const glm::vec3& a, const glm::vec3& b, const glm::vec3& c) {
    const glm::vec3 e1 = b - a, e2 = c - a, pv = glm::cross(d, e2);
    const float det = glm::dot(e1, pv);
    if (std::abs(det) < 1e-12f) return -1.0f;
    const glm::vec3 tv = o - a;
    const float u = glm::dot(tv, pv) / det;
    if (u < 0.0f || u > 1.0f) return -1.0f;
    const glm::vec3 qv = glm::cross(tv, e1);
    const float v = glm::dot(d, qv) / det;
    if (v < 0.0f || u + v > 1.0f) return -1.0f;
    const float t = glm::dot(e2, qv) / det;
    return t > 0.0f ? t : -1.0f;
}

}  // namespace

TEST_F(RenderTest, TessellatedDepthAgreesWithTheCpuPhongSurface) {
    const glm::vec3 eye(-1.6f, 0.5f, -0.4f), target(0.0f, 0.55f, 0.0f);
    Posed p = posed(eye, target, 16.0f);
    frame::FrameStats stats;
    const auto img = draw(p, stats);
    ASSERT_TRUE(img.has_aux);
    // The CPU surface: every quad of the instances within 3 m, Phong-evaluated on a fine grid.
    const auto& set = test::env().elements;
    const auto& tree = p.forest.trees[0];
    std::vector<std::array<glm::vec3, 3>> tris;
    for (std::size_t i = 0; i < tree.instances.size(); ++i) {
        const auto& e = set[tree.instances[i].element];
        const auto& rec = p.frame.instances()[p.frame.record_of(0, i)];
        const glm::vec3 origin(rec.rows[0].w, rec.rows[1].w, rec.rows[2].w);
        if (glm::length(origin - eye) > 3.0f) continue;
        for (const auto& q : e.mesh.quads) {
            std::array<glm::vec3, 4> P, N;
            for (int c = 0; c < 4; ++c) {
                P[c] = model::skinned_position(e, rec, p.frame.palette().data(), q[c]);
                N[c] = model::skinned_normal(e, rec, p.frame.palette().data(), q[c]);
            }
            constexpr int kGrid = 24;
            for (int a = 0; a < kGrid; ++a)
                for (int b = 0; b < kGrid; ++b) {
                    const float u0 = float(a) / kGrid, u1 = float(a + 1) / kGrid, v0 = float(b) / kGrid, v1 = float(b + 1) / kGrid;
                    const glm::vec3 p00 = model::phong_quad(P, N, u0, v0, 0.75f), p10 = model::phong_quad(P, N, u1, v0, 0.75f);
                    const glm::vec3 p11 = model::phong_quad(P, N, u1, v1, 0.75f), p01 = model::phong_quad(P, N, u0, v1, 0.75f);
                    tris.push_back({p00, p10, p11});
                    tris.push_back({p00, p11, p01});
                }
        }
    }
    const glm::mat4 inv = glm::inverse(p.params.camera.proj * p.params.camera.view);
    int samples = 0;
    double worst = 0.0;
    for (std::uint32_t y = 20; y < img.height - 20; y += 8)
        for (std::uint32_t x = 20; x < img.width - 20; x += 8) {
            const std::size_t i = std::size_t(y) * img.width + x;
            if (img.id[i] == 0) continue;
            const glm::vec2 ndc((float(x) + 0.5f) / float(img.width) * 2.0f - 1.0f, (float(y) + 0.5f) / float(img.height) * 2.0f - 1.0f);
            const glm::vec4 far4 = inv * glm::vec4(ndc, 1.0f, 1.0f);
            const glm::vec3 dir = glm::normalize(glm::vec3(far4) / far4.w - eye);
            float best = 1e30f;
            for (const auto& t : tris) {
                const float d = hit(eye, dir, t[0], t[1], t[2]);
                if (d > 0.0f) best = std::min(best, d);
            }
            if (best > 1e29f) continue;
            ++samples;
            worst = std::max(worst, std::abs(double(best) - double(img.depth[i])));
        }
    std::printf("tessellated depth vs CPU Phong surface: worst %.5f m over %d pixels\n", worst, samples);
    EXPECT_GT(samples, 50);
    EXPECT_LT(worst, 0.004) << "metres, over " << samples << " pixels";
}

TEST_F(RenderTest, TessellatedSilhouettesAreRounder) {
    // The trunk seen from 12 directions: a hexagonal prism's width changes with the view
    // (√3 r to 2 r), a round one's does not.
    auto spread = [&](float level) {
        std::vector<double> widths;
        for (int k = 0; k < 12; ++k) {
            const float a = glm::radians(5.0f + 30.0f * float(k) / 12.0f * 2.0f);
            const glm::vec3 eye(2.2f * std::cos(a), 0.45f, 2.2f * std::sin(a));
            Posed p = posed(eye, glm::vec3(0.0f, 0.45f, 0.0f), level, 240, 180);
            frame::FrameStats s;
            const auto img = draw(p, s);
            const std::uint32_t row = img.height / 2;
            int w = 0;
            for (std::uint32_t x = 0; x < img.width; ++x) w += img.id[std::size_t(row) * img.width + x] != 0;
            widths.push_back(w);
        }
        double mean = 0, var = 0;
        for (double w : widths) mean += w;
        mean /= double(widths.size());
        for (double w : widths) var += (w - mean) * (w - mean);
        return std::sqrt(var / double(widths.size())) / mean;
    };
    const double flat = spread(1.0f), round = spread(16.0f);
    std::printf("trunk width variation over 12 views: untessellated %.4f, tessellated %.4f\n", flat, round);
    EXPECT_LT(round, 0.6 * flat) << "width variation: untessellated " << flat << ", tessellated " << round;
}

TEST_F(RenderTest, NoBackgroundShowsThroughJoinsOfPosedTessellatedTrees) {
    int views = 0;
    for (float t : {0.0f, 1.7f})
        for (int k = 0; k < 4; ++k) {
            const float a = glm::radians(20.0f + 90.0f * float(k));
            auto spec = scene::parse_scene(R"({"seed": 8, "forest": {"trees": 1, "species": [{"name": "birch", "height": [11, 12]}]},
                                             "ground": {"undergrowth": {"density": 0}},
                                             "wind": {"strength": 12, "gustiness": 0.8},
                                             "image": {"width": 320, "height": 240},
                                             "quality": {"tessellation": {"max_level": 8, "full_detail_distance": 10, "lod_distance": 50}, "foliage": "none", "lod": {"coarse_px": 0, "cull_px": 0, "frustum_cull": false}}})");
            spec.time = t;
            spec.camera.automatic = false;
            // Orbit the tree where it was planted (the single tree is not at the origin).
            const glm::vec3 at = scene::build_forest(spec, test::env().elements, test::env().species).placements[0].position;
            spec.camera.position = at + glm::vec3(4.0f * std::cos(a), 3.5f, 4.0f * std::sin(a));
            spec.camera.target = at + glm::vec3(0.0f, 3.0f, 0.0f);
            const auto r = frame::render_scene(*test::env().renderer, test::env().elements, test::env().species, spec);
            const auto& img = r.image();
            EXPECT_GT(r.stats.tessellated_instances, 0u);
            // A pinhole: background inside solid bark, every pixel within two of it (the 5×5
            // block) a tree's. Where thin twigs cross, single-sample aliasing leaves
            // one-pixel gaps between their stair-steps; those have background close by.
            int pinholes = 0;
            for (std::uint32_t y = 2; y + 2 < img.height; ++y)
                for (std::uint32_t x = 2; x + 2 < img.width; ++x) {
                    const std::size_t i = std::size_t(y) * img.width + x;
                    if (img.id[i] != 0) continue;
                    int around = 0;
                    for (int dy = -2; dy <= 2; ++dy)
                        for (int dx = -2; dx <= 2; ++dx)
                            around += img.id[std::size_t(int(y) + dy) * img.width + std::size_t(int(x) + dx)] != 0;
                    if (around == 24) ++pinholes;
                }
            EXPECT_EQ(pinholes, 0) << "view " << k << " time " << t;
            ++views;
        }
    EXPECT_EQ(views, 8);
}

TEST_F(RenderTest, TessellationStatisticsAreReported) {
    Posed plain = posed({-3, 1.5f, -3}, {0, 1.5f, 0}, 1.0f);
    Posed tess = posed({-3, 1.5f, -3}, {0, 1.5f, 0}, 6.0f);
    frame::FrameStats a, b;
    draw(plain, a);
    draw(tess, b);
    EXPECT_EQ(a.patches, 0u);
    EXPECT_GT(b.tessellated_instances, 0u);
    std::uint64_t quads = 0;
    for (std::size_t e = 0; e < tess.frame.near_ranges().size(); ++e)
        quads += std::uint64_t(test::env().elements[e].mesh.quads.size()) * tess.frame.near_ranges()[e].count;
    EXPECT_EQ(b.patches, quads);
    if (test::env().ctx->info().pipeline_statistics) {
        EXPECT_TRUE(b.primitives_measured);
        EXPECT_GT(b.primitives, 8 * a.primitives) << "level 6 makes about 2·L² triangles a quad";
    }
}

TEST_F(RenderTest, TessellatedTreeMatchesGolden) {
    const auto r = test::render_golden_json(R"({"seed": 3, "forest": {"trees": 1, "species": [{"name": "oak", "height": [8, 9]}]},
                                         "ground": {"undergrowth": {"density": 0}},
                                         "camera": {"position": [-9, 5, -9], "target": [0, 4, 0]},
                                         "wind": {"strength": 10, "gustiness": 0.7, "turbulence": 0.4}, "time": 2.5,
                                         "image": {"width": 320, "height": 240}, "quality": {"tessellation": {"max_level": 8}}})");
    EXPECT_GT(r.stats.tessellated_instances, 0u);
    test::expect_matches_golden("posed-oak-t2.5-tessellated", test::to_rgba8(r.image()));
}

TEST_F(RenderTest, MaxLevelAboveTheDeviceLimitIsRefused) {
    EXPECT_THROW(test::render_json(
                     R"({"forest": {"trees": 1}, "image": {"width": 32, "height": 32}, "quality": {"tessellation": {"max_level": 64.5}}})"),
                 scene::SceneError);
    EXPECT_THROW(scene::parse_scene(R"({"quality": {"tessellation": {"half_distance": 0}}})"), scene::SceneError);
}
