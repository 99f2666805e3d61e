// Tessellation rules (method §4) on the CPU reference of the shaders: symmetric edge
// levels, and on posed trees every shared edge — inside an element and across joins — gets
// the same level and the same generated vertices from both sides.
#include <cmath>
#include <map>
#include <tuple>

#include <gtest/gtest.h>

#include "sylva/model/frame_instances.h"
#include "sylva/model/prng.h"
#include "sylva/model/tessellation.h"
#include "test_support.h"

using namespace sylva;
using model::TessellationParams;

TEST(Tessellation, EdgeLevelFollowsTheDistanceRule) {
    TessellationParams p;
    p.max_level = 16.0f;
    p.full_detail_distance = 5.0f;
    p.half_distance = 10.0f;
    p.lod_distance = 60.0f;
    const glm::vec3 cam(0.0f);
    auto at = [&](float d) { return model::edge_level({d, -0.5f, 0}, {d, 0.5f, 0}, cam, p); };
    EXPECT_FLOAT_EQ(at(1.0f), 16.0f);
    EXPECT_FLOAT_EQ(at(5.0f), 16.0f);
    EXPECT_NEAR(at(15.0f), 8.0f, 1e-4f);
    EXPECT_NEAR(at(25.0f), 4.0f, 1e-4f);
    EXPECT_FLOAT_EQ(at(59.0f), 1.0f);
    EXPECT_FLOAT_EQ(at(61.0f), 1.0f);
    for (float d = 1.0f; d < 70.0f; d += 0.37f) EXPECT_GE(at(d), at(d + 0.37f));
}

TEST(Tessellation, EdgeLevelIsSymmetricInItsEndPoints) {
    model::Pcg32 rng(5);
    TessellationParams p;
    for (int i = 0; i < 2000; ++i) {
        const glm::vec3 a(rng.uniform(-20, 20), rng.uniform(0, 20), rng.uniform(-20, 20));
        const glm::vec3 b = a + glm::vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
        const glm::vec3 c(rng.uniform(-20, 20), rng.uniform(0, 5), rng.uniform(-20, 20));
        EXPECT_EQ(model::edge_level(a, b, c, p), model::edge_level(b, a, c, p));
    }
}

TEST(Tessellation, EdgeParametersAreSymmetricAndContinuous) {
    for (float level : {1.0f, 1.5f, 2.9f, 3.0f, 3.01f, 7.3f, 64.0f}) {
        const auto t = model::edge_parameters(level);
        EXPECT_EQ(t.front(), 0.0f);
        EXPECT_EQ(t.back(), 1.0f);
        for (std::size_t i = 0; i < t.size(); ++i) EXPECT_NEAR(t[i], 1.0f - t[t.size() - 1 - i], 1e-6f) << level;
    }
    EXPECT_EQ(model::edge_parameters(1.0f).size(), 2u) << "level 1: a straight edge";
    // Continuous over the whole range: a small step of the level moves every generated
    // vertex a little. Where the level passes an odd integer two vertices appear, next to
    // the ends (new segments of near zero length, no jump); the others stay where they were.
    constexpr float kStep = 1.0f / 128.0f;
    int births = 0;
    for (int k = 0; k < 63 * 128; ++k) {
        const float level = 1.0f + float(k) * kStep;
        const auto a = model::edge_parameters(level);
        auto b = model::edge_parameters(level + kStep);
        ASSERT_TRUE(b.size() == a.size() || b.size() == a.size() + 2) << level;
        if (b.size() == a.size() + 2) {
            ++births;
            EXPECT_LT(b[1], 2.0f * kStep) << level;
            EXPECT_GT(b[b.size() - 2], 1.0f - 2.0f * kStep) << level;
            b.erase(b.end() - 2);
            b.erase(b.begin() + 1);
        }
        for (std::size_t i = 0; i < a.size(); ++i) ASSERT_NEAR(a[i], b[i], kStep) << "level " << level << " vertex " << i;
    }
    EXPECT_EQ(births, 32) << "one pair at each odd level from 1 to 63";
}

TEST(Tessellation, PhongKeepsCornersAndFlatQuadsAndRoundsTubes) {
    const std::array<glm::vec3, 4> flat{glm::vec3(0, 0, 0), glm::vec3(1, 0, 0), glm::vec3(1, 1, 0), glm::vec3(0, 1, 0)};
    const std::array<glm::vec3, 4> up{glm::vec3(0, 0, 1), glm::vec3(0, 0, 1), glm::vec3(0, 0, 1), glm::vec3(0, 0, 1)};
    // Corners: (u, v) = (0, 0), (1, 0), (1, 1), (0, 1) are p0, p1, p2, p3, on any quad.
    const std::array<glm::vec3, 4> bent{glm::vec3(0, 0, 0), glm::vec3(1, 0, 0.2f), glm::vec3(1.1f, 1, 0), glm::vec3(0, 0.9f, -0.3f)};
    const std::array<glm::vec3, 4> tilted{glm::normalize(glm::vec3(0.3f, 0, 1)), glm::normalize(glm::vec3(0, 0.4f, 1)),
                                          glm::normalize(glm::vec3(-0.2f, 0, 1)), glm::normalize(glm::vec3(0, -0.5f, 1))};
    const float corner_uv[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    for (int c = 0; c < 4; ++c) {
        EXPECT_EQ(model::phong_quad(flat, up, corner_uv[c][0], corner_uv[c][1], 0.75f), flat[std::size_t(c)]) << c;
        const glm::vec3 p = model::phong_quad(bent, tilted, corner_uv[c][0], corner_uv[c][1], 0.75f);
        EXPECT_LT(glm::length(p - bent[std::size_t(c)]), 1e-6f) << c;
    }
    // A flat quad with its face normal stays flat, and is the bilinear patch, everywhere.
    for (float u = 0.0f; u <= 1.0f; u += 0.125f)
        for (float v = 0.0f; v <= 1.0f; v += 0.125f) {
            const glm::vec3 p = model::phong_quad(flat, up, u, v, 0.75f);
            EXPECT_NEAR(p.z, 0.0f, 1e-7f) << u << " " << v;
            EXPECT_NEAR(p.x, u, 1e-6f) << u << " " << v;
            EXPECT_NEAR(p.y, v, 1e-6f) << u << " " << v;
        }
    // One side of a hexagonal tube of radius 1 with radial normals: the mid point bulges
    // outward toward the circle (chord distance cos 30° = 0.866).
    const glm::vec3 a(1, 0, 0), b(0.5f, 0, -0.8660254f);
    const std::array<glm::vec3, 4> side{a, b, b + glm::vec3(0, 1, 0), a + glm::vec3(0, 1, 0)};
    const std::array<glm::vec3, 4> radial{glm::normalize(glm::vec3(a.x, 0, a.z)), glm::normalize(glm::vec3(b.x, 0, b.z)),
                                          glm::normalize(glm::vec3(b.x, 0, b.z)), glm::normalize(glm::vec3(a.x, 0, a.z))};
    const glm::vec3 m = model::phong_quad(side, radial, 0.5f, 0.5f, 0.75f);
    const float r = glm::length(glm::vec2(m.x, m.z));
    // Much closer to the circle than the chord (α = 0.75 overshoots it by ~3 % here).
    EXPECT_LT(std::abs(r - 1.0f), 0.25f * (1.0f - 0.8660254f)) << r;
}

namespace {

struct EdgeSide {
    std::array<glm::vec3, 4> p, n;
    int edge;  // 0: u=0 (0→3), 1: v=0 (0→1), 2: u=1 (1→2), 3: v=1 (3→2)
    glm::vec3 a, b;
};

glm::vec3 edge_point(const EdgeSide& s, float t, float alpha) {
    switch (s.edge) {
        case 0: return model::phong_quad(s.p, s.n, 0.0f, t, alpha);
        case 1: return model::phong_quad(s.p, s.n, t, 0.0f, alpha);
        case 2: return model::phong_quad(s.p, s.n, 1.0f, t, alpha);
        default: return model::phong_quad(s.p, s.n, t, 1.0f, alpha);
    }
}

}  // namespace

TEST(Tessellation, SharedEdgesAgreeInsideElementsAndAcrossJoins) {
    const auto& set = test::default_elements();
    const auto& lib = test::default_species();
    model::Pcg32 rng(77);
    int compared = 0, joins = 0;
    for (const auto& name : lib.names()) {
        const int sp = lib.find(name);
        const auto& rules = lib.species()[static_cast<std::size_t>(sp)];
        model::TreePlacement pl;
        pl.species = sp;
        pl.seed = 1234 + static_cast<std::uint64_t>(sp);
        std::vector<model::Tree> trees{model::grow_tree(set, rules, sp, pl.seed)};
        std::vector<model::RestPose> rest{model::make_rest_pose(set, rules, trees[0])};
        std::vector<model::TreePlacement> placements{pl};
        for (int trial = 0; trial < 3; ++trial) {
            model::Wind wind;
            wind.strength = rng.uniform(0.0f, 20.0f);
            wind.gustiness = 0.8f;
            wind.turbulence = 0.5f;
            model::FrameInstances f;
            f.pose(set, {trees, placements, rest, wind, rng.uniform(0.0f, 30.0f)});
            TessellationParams tp;
            tp.max_level = 32.0f;
            tp.full_detail_distance = rng.uniform(0.0f, 3.0f);
            tp.half_distance = rng.uniform(0.5f, 4.0f);
            tp.lod_distance = 1000.0f;
            const glm::vec3 camera(rng.uniform(-8, 8), rng.uniform(0, 10), rng.uniform(-8, 8));
            // Every quad edge of every instance, keyed by its rounded midpoint.
            std::map<std::tuple<long, long, long>, std::vector<EdgeSide>> edges;
            const auto& tree = trees[0];
            for (std::size_t i = 0; i < tree.instances.size(); ++i) {
                const auto& e = set[tree.instances[i].element];
                const auto& rec = f.instances()[f.record_of(0, i)];
                for (const auto& q : e.mesh.quads) {
                    EdgeSide s{};
                    for (int c = 0; c < 4; ++c) {
                        s.p[c] = model::skinned_position(e, rec, f.palette().data(), q[c]);
                        s.n[c] = model::skinned_normal(e, rec, f.palette().data(), q[c]);
                    }
                    const int ends[4][2] = {{0, 3}, {0, 1}, {1, 2}, {3, 2}};
                    for (int k = 0; k < 4; ++k) {
                        s.edge = k;
                        s.a = s.p[ends[k][0]];
                        s.b = s.p[ends[k][1]];
                        const glm::vec3 mid = (s.a + s.b) * 0.5f;
                        edges[{std::lround(mid.x * 200), std::lround(mid.y * 200), std::lround(mid.z * 200)}].push_back(s);
                    }
                }
            }
            for (const auto& [key, sides] : edges) {
                if (sides.size() < 2) continue;
                for (std::size_t x = 0; x < sides.size(); ++x)
                    for (std::size_t y = x + 1; y < sides.size(); ++y) {
                        const auto& A = sides[x];
                        const auto& B = sides[y];
                        const bool same = glm::length(A.a - B.a) < 1e-4f && glm::length(A.b - B.b) < 1e-4f;
                        const bool flipped = glm::length(A.a - B.b) < 1e-4f && glm::length(A.b - B.a) < 1e-4f;
                        if (!same && !flipped) continue;
                        ++compared;
                        const float la = model::edge_level(A.a, A.b, camera, tp), lb = model::edge_level(B.a, B.b, camera, tp);
                        ASSERT_NEAR(la, lb, 1e-5f * la) << name;
                        for (float t : model::edge_parameters(la)) {
                            const glm::vec3 pa = edge_point(A, t, tp.alpha);
                            const glm::vec3 pb = edge_point(B, flipped ? 1.0f - t : t, tp.alpha);
                            ASSERT_LE(glm::length(pa - pb), 1e-5f * std::max(1.0f, glm::length(pa))) << name << " t " << t;
                        }
                        // Inside an element neighbouring quads run a shared edge in opposite
                        // directions; across a join parent and child run it the same way.
                        if (same) ++joins;
                    }
            }
        }
    }
    EXPECT_GT(compared, 1000);
    EXPECT_GT(joins, 200) << "attachment-face edges between joined elements are among them";
}
