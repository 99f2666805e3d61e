// Light and shadow: sun shadows where geometry puts them, no acne, contact at the trunk
// base, shadows that move with the wind, and a crown darker inside than at its rim.
// Every measure reads the linear colour and the distance channel: ground points are put
// back in the world from their pixel's ray and distance.
#include <cmath>
#include <cstdio>
#include <functional>

#include <glm/gtc/packing.hpp>

#include "render_support.h"
#include "sylva/frame/ground_truth.h"
#include "sylva/model/forest.h"

namespace sylva {
namespace {
using test::RenderTest;

// A lone oak at the origin (a 1 m planting square), seen from above and to the south.
std::string lone_tree(const glm::vec3& sun, const std::string& quality = "{}",
                      const std::string& camera = R"("position": [0, 30, -32], "target": [0, 0, 4])", const std::string& extra = "",
                      int width = 480, int height = 320) {
    char s[96];
    std::snprintf(s, sizeof s, "[%.4f, %.4f, %.4f]", sun.x, sun.y, sun.z);
    return R"({"seed": 3, "forest": {"trees": 1, "area": {"width": 1, "depth": 1}, "species": [{"name": "oak", "height": [8, 9]}]},
               "camera": {)" +
           camera + R"(}, "light": {"sun_direction": )" + s + R"(},
               "image": {"width": )" +
           std::to_string(width) + R"(, "height": )" + std::to_string(height) + R"(},
               "quality": )" +
           quality + extra + "}";
}

struct Tree {
    glm::vec3 base{0.0f};
    float trunk_radius = 0.0f;
    glm::vec3 crown{0.0f};
    float crown_radius = 0.0f;
    std::vector<glm::vec4> clouds;  // centre, reach in metres (the leaf cloud mesh's radius)
};

Tree the_tree(const std::string& json) {
    const auto spec = scene::parse_scene(json);
    auto& e = test::env();
    const scene::Forest forest = scene::build_forest(spec, e.elements, e.species);
    model::FrameInstances frame;
    frame.pose(e.elements, {forest.trees, forest.placements, forest.rest, {}, spec.time});
    const model::TreeData& t = frame.tree_data().at(0);
    Tree out{glm::vec3(t.base), t.base.w, glm::vec3(t.crown), t.crown.w, {}};
    for (const auto& c : frame.foliage())
        out.clouds.push_back(glm::vec4(glm::vec3(c.centre_radius), c.centre_radius.w * e.foliage.cloud.radius));
    return out;
}

// The frame's pixels with their world positions (from the camera ray and the distance).
struct Frame {
    frame::RenderedImage img;
    std::vector<glm::vec3> world;
    std::vector<float> luma;
    bool ground(std::size_t i) const { return img.id[i] == 0 && std::isfinite(img.depth[i]); }
};

Frame render_frame(const std::string& json, std::size_t index = 0) {
    const auto spec = scene::parse_scene(json);
    const auto result = test::render_json(json);
    Frame f;
    f.img = result.frames.at(index);
    const scene::CameraMatrices cam = scene::resolve_camera(spec, glm::vec3(-1.0f), glm::vec3(1.0f));
    const std::size_t n = std::size_t(f.img.width) * f.img.height;
    f.world = test::pixel_points(f.img, cam);
    f.luma.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        const float r = glm::unpackHalf1x16(f.img.rgba_half[4 * i]), g = glm::unpackHalf1x16(f.img.rgba_half[4 * i + 1]),
                    b = glm::unpackHalf1x16(f.img.rgba_half[4 * i + 2]);
        f.luma[i] = 0.2126f * r + 0.7152f * g + 0.0722f * b;
    }
    return f;
}

// How near the ray from ground point g toward the sun passes a leaf cloud's centre, in
// that cloud's reach (the least over the tree's clouds): below 1 the ray meets the crown.
float crown_miss(const glm::vec3& g, const glm::vec3& sun, const Tree& t) {
    float best = 1e9f;
    for (const auto& c : t.clouds) {
        const glm::vec3 v = glm::vec3(c) - g;
        const float along = glm::dot(v, sun);
        if (along > 0.0f) best = std::min(best, glm::length(v - along * sun) / c.w);
    }
    return best;
}

struct Sample {
    double mean = 0.0, variance = 0.0;
    std::size_t n = 0;
};
Sample sample(const Frame& f, const std::function<bool(std::size_t)>& in) {
    Sample s;
    double sum = 0.0, sq = 0.0;
    for (std::size_t i = 0; i < f.luma.size(); ++i)
        if (in(i)) {
            sum += f.luma[i];
            sq += double(f.luma[i]) * f.luma[i];
            ++s.n;
        }
    if (s.n) {
        s.mean = sum / double(s.n);
        s.variance = sq / double(s.n) - s.mean * s.mean;
    }
    return s;
}

// Ground pixels in the core of the crown's shadow, and open ground at the same distances
// from the camera: far from the tree's shadow (crown and trunk) and from its base.
struct ShadowMeasure {
    Sample inside, open;
};
ShadowMeasure measure_shadow(const Frame& f, const glm::vec3& sun, const Tree& t, const glm::vec3& cam) {
    ShadowMeasure m;
    float lo = 1e9f, hi = 0.0f;
    auto core = [&](std::size_t i) { return f.ground(i) && crown_miss(f.world[i], sun, t) < 0.3f; };
    for (std::size_t i = 0; i < f.luma.size(); ++i)
        if (core(i)) {
            const float d = glm::length(f.world[i] - cam);
            lo = std::min(lo, d);
            hi = std::max(hi, d);
        }
    m.inside = sample(f, core);
    m.open = sample(f, [&](std::size_t i) {
        if (!f.ground(i)) return false;
        const glm::vec3& g = f.world[i];
        const float d = glm::length(g - cam);
        const glm::vec2 from_base(g.x - t.base.x, g.z - t.base.z);
        return d >= lo && d <= hi && crown_miss(g, sun, t) > 2.0f && glm::length(from_base) > 1.5f * t.crown_radius;
    });
    return m;
}

const glm::vec3 kCamera(0.0f, 30.0f, -32.0f);

TEST_F(RenderTest, ALoneTreeShadowsTheGroundWhereGeometryPutsIt) {
    const glm::vec3 east = glm::normalize(glm::vec3(1.0f, 0.55f, 0.25f)), west = glm::normalize(glm::vec3(-1.0f, 0.55f, 0.25f));
    const Tree t = the_tree(lone_tree(east));
    const Frame lit = render_frame(lone_tree(east));
    test::write_artifact("lone-tree-sun-east", test::to_rgba8(lit.img));
    const ShadowMeasure on = measure_shadow(lit, east, t, kCamera);
    {
        test::Rgba8 mask = test::to_rgba8(lit.img);
        for (std::size_t i = 0; i < lit.luma.size(); ++i)
            if (lit.ground(i) && crown_miss(lit.world[i], east, t) < 0.3f) mask.pixels[4 * i] = 255;
        test::write_artifact("lone-tree-shadow-core", mask);
    }
    ASSERT_GT(on.inside.n, 200u) << "the crown's shadow must fall on visible ground";
    ASSERT_GT(on.open.n, 200u);
    std::printf("sun from the east: shadow core %.4f (%zu px), open ground %.4f (%zu px), ratio %.3f\n", on.inside.mean, on.inside.n,
                on.open.mean, on.open.n, on.inside.mean / on.open.mean);
    EXPECT_LT(on.inside.mean, 0.7 * on.open.mean) << "ground in the crown's shadow must be at least 30 % darker";

    const Frame off = render_frame(lone_tree(east, R"({"shadows": {"enabled": false}})"));
    const ShadowMeasure no = measure_shadow(off, east, t, kCamera);
    std::printf("shadows off: same pixels %.4f, open %.4f, ratio %.3f\n", no.inside.mean, no.open.mean, no.inside.mean / no.open.mean);
    EXPECT_GT(no.inside.mean, 0.85 * no.open.mean) << "without shadows the same ground is lit";

    // Turn the sun: the shadow goes where the new direction puts it, and leaves the old place.
    const Frame turned = render_frame(lone_tree(west));
    test::write_artifact("lone-tree-sun-west", test::to_rgba8(turned.img));
    const ShadowMeasure now = measure_shadow(turned, west, t, kCamera);
    const ShadowMeasure before = measure_shadow(turned, east, t, kCamera);
    std::printf("sun from the west: new core %.3f of open ground, the east sun's core %.3f\n", now.inside.mean / now.open.mean,
                before.inside.mean / before.open.mean);
    EXPECT_LT(now.inside.mean, 0.7 * now.open.mean);
    EXPECT_GT(before.inside.mean, 0.85 * before.open.mean);
}

TEST_F(RenderTest, SunlitGroundHasNoAcne) {
    const glm::vec3 sun = glm::normalize(glm::vec3(0.4f, 0.8f, 0.3f));
    const Tree t = the_tree(lone_tree(sun));
    const Frame on = render_frame(lone_tree(sun));
    const Frame off = render_frame(lone_tree(sun, R"({"shadows": {"enabled": false}})"));
    auto open = [&](const Frame& f) {
        return [&](std::size_t i) {
            if (!f.ground(i)) return false;
            const glm::vec2 from_base(f.world[i].x - t.base.x, f.world[i].z - t.base.z);
            return crown_miss(f.world[i], sun, t) > 2.0f && glm::length(from_base) > 1.5f * t.crown_radius;
        };
    };
    const Sample a = sample(on, open(on)), b = sample(off, open(off));
    ASSERT_GT(a.n, 10000u);
    std::printf("open ground: mean %.5f / %.5f, variance %.3e / %.3e (shadows on / off)\n", a.mean, b.mean, a.variance, b.variance);
    EXPECT_NEAR(a.mean, b.mean, 0.005 * b.mean);
    EXPECT_NEAR(a.variance, b.variance, 0.02 * b.variance);
    // Nor any pixel of open ground darker than 3 % below the unshadowed frame.
    std::size_t dark = 0;
    for (std::size_t i = 0; i < on.luma.size(); ++i)
        if (open(on)(i) && on.luma[i] < 0.97f * off.luma[i]) ++dark;
    EXPECT_EQ(dark, 0u);
}

TEST_F(RenderTest, TheTrunksShadowMeetsItsBase) {
    const glm::vec3 sun = glm::normalize(glm::vec3(-0.8f, 0.5f, 0.45f));
    const std::string camera = R"("position": [2.2, 1.1, -3.2], "target": [0, 0.35, 0])";
    const Tree t = the_tree(lone_tree(sun, "{}", camera));
    // Each term on its own against neither: the sun's shadow alone (occlusion off) must meet
    // the base by itself; the occlusion alone (shadows off) darkens the ground at the base.
    const Frame shadow = render_frame(lone_tree(sun, R"({"ambient_occlusion": false})", camera));
    const Frame occlusion = render_frame(lone_tree(sun, R"({"shadows": {"enabled": false}})", camera));
    const Frame off = render_frame(lone_tree(sun, R"({"shadows": {"enabled": false}, "ambient_occlusion": false})", camera));
    test::write_artifact("trunk-base-contact", test::to_rgba8(shadow.img));
    test::write_artifact("trunk-base-occlusion", test::to_rgba8(occlusion.img));
    // Ground just beside the trunk on its shadow side: within 12 cm of the bark, within 25°
    // of the direction away from the sun.
    const glm::vec2 away = -glm::normalize(glm::vec2(sun.x, sun.z));
    std::size_t n = 0, lit = 0;
    double ratio = 0.0, occluded = 0.0;
    for (std::size_t i = 0; i < shadow.luma.size(); ++i) {
        if (!shadow.ground(i) || !occlusion.ground(i) || !off.ground(i)) continue;
        const glm::vec2 d(shadow.world[i].x - t.base.x, shadow.world[i].z - t.base.z);
        const float r = glm::length(d);
        if (r < t.trunk_radius || r > t.trunk_radius + 0.12f || glm::dot(d / r, away) < std::cos(glm::radians(25.0f))) continue;
        ++n;
        const double q = shadow.luma[i] / std::max(off.luma[i], 1e-6f);
        ratio += q;
        if (q > 0.7) ++lit;
        occluded += occlusion.luma[i] / std::max(off.luma[i], 1e-6f);
    }
    ASSERT_GT(n, 30u) << "the ground behind the trunk must be in view";
    std::printf("ground at the trunk base, shadow side: %zu px; shadows alone %.3f of neither (%zu lit), occlusion alone %.3f of neither\n",
                n, ratio / double(n), lit, occluded / double(n));
    EXPECT_LT(ratio / double(n), 0.6) << "the sun's shadow alone darkens the ground at the base";
    EXPECT_LE(double(lit), 0.05 * double(n)) << "no lit gap between the trunk and its shadow";
    EXPECT_LT(occluded / double(n), 0.97) << "the occlusion alone darkens the ground where the trunk meets it";
}

TEST_F(RenderTest, WindMovesTheShadowsAndCalmDoesNot) {
    const glm::vec3 sun = glm::normalize(glm::vec3(1.0f, 0.55f, 0.25f));
    const Tree t = the_tree(lone_tree(sun));
    auto changed = [&](const std::string& wind) {
        const std::string json = lone_tree(sun, R"({"lod": {"tree_px": 0}})", R"("position": [0, 30, -32], "target": [0, 0, 4])",
                                           R"(, "wind": )" + wind + R"(, "output": {"format": "gif", "frames": 3, "fps": 4})", 240, 160);
        const Frame a = render_frame(json, 0), b = render_frame(json, 2);
        std::size_t n = 0, moved = 0;
        for (std::size_t i = 0; i < a.luma.size(); ++i)
            if (a.ground(i) && b.ground(i) && crown_miss(a.world[i], sun, t) < 1.5f) {
                ++n;
                moved += std::abs(a.luma[i] - b.luma[i]) > 0.02f * std::max(a.luma[i], b.luma[i]);
            }
        EXPECT_GT(n, 300u);
        return n ? double(moved) / double(n) : 0.0;
    };
    const double windy = changed(R"({"strength": 10, "gustiness": 0.5})"), calm = changed(R"({"strength": 0})");
    std::printf("ground under the crown's shadow, frame 0 against frame 2: %.3f of the pixels change by > 2 %% in wind, %.3f in calm\n",
                windy, calm);
    EXPECT_GT(windy, 0.03);
    EXPECT_EQ(calm, 0.0);
}

TEST_F(RenderTest, TheCrownIsDarkerInsideThanAtItsRim) {
    // Sky light only (no sun, no shadows): what remains between inside and rim is occlusion.
    const glm::vec3 sun = glm::normalize(glm::vec3(0.3f, 0.8f, -0.5f));
    const std::string camera = R"("position": [0, 7, -16], "target": [0, 5.5, 0])";
    auto ratio = [&](bool occlusion) {
        const std::string q =
            std::string(R"({"shadows": {"enabled": false}, "ambient_occlusion": )") + (occlusion ? "true" : "false") + "}";
        std::string json = lone_tree(sun, q, camera);
        json.replace(json.find(R"("light": {)"), 10, R"("light": {"sun_intensity": 0, )");
        const Tree t = the_tree(json);
        const Frame f = render_frame(json);
        if (occlusion) test::write_artifact("crown-sky-light", test::to_rgba8(f.img, 4.0f));
        auto depth = [&](std::size_t i) { return glm::length(f.world[i] - t.crown) / t.crown_radius; };
        const Sample inner = sample(f, [&](std::size_t i) { return (f.img.id[i] & frame::kIdFoliageBit) && depth(i) < 0.45f; });
        const Sample rim = sample(f, [&](std::size_t i) { return (f.img.id[i] & frame::kIdFoliageBit) && depth(i) > 0.8f; });
        EXPECT_GT(inner.n, 100u);
        EXPECT_GT(rim.n, 100u);
        std::printf("occlusion %s: crown interior %.4f (%zu px), rim %.4f (%zu px), ratio %.3f\n", occlusion ? "on" : "off", inner.mean,
                    inner.n, rim.mean, rim.n, inner.mean / rim.mean);
        return inner.mean / rim.mean;
    };
    // Sky light only. Without occlusion the interior is darker than the rim already (the
    // clouds' own shading as volumes: measured 0.64 in clear air; 0.88 under the old default
    // haze of 0.0015 per metre, whose colour at 16 m was most of these dark pixels); with
    // it, clearly darker than that (measured 0.36).
    const double on = ratio(true), off = ratio(false);
    EXPECT_LT(on, 0.5);
    EXPECT_GT(off, 0.5);
    EXPECT_LT(on, 0.7 * off);
}

TEST_F(RenderTest, TheForestFloorIsLitterUnderTheCrownAndGrassInTheOpen) {
    // Seen from above without foliage, shadows or occlusion, so only the ground's albedo
    // differs: under an oak leaf litter (brown: red over green), under a spruce needle
    // litter (darker), in the open grass (green); with ground.floor false grass everywhere.
    const glm::vec3 sun = glm::normalize(glm::vec3(0.2f, 1.0f, 0.1f));
    const std::string quality = R"({"foliage": "none", "shadows": {"enabled": false}, "ambient_occlusion": false})";
    const std::string camera = R"("position": [0, 30, -9], "target": [0, 0, 0])";
    struct Ground {
        double under_rg, open_rg, under_luma;
    };
    auto measure = [&](const std::string& species, bool floor) {
        std::string json = lone_tree(sun, quality, camera, floor ? "" : R"(, "ground": {"floor": false})", 320, 240);
        json.replace(json.find(R"("name": "oak")"), 13, R"("name": ")" + species + R"(")");
        const Tree t = the_tree(json);
        const Frame f = render_frame(json);
        double ur = 0, ug = 0, ul = 0, orr = 0, og = 0;
        std::size_t un = 0, on = 0;
        for (std::size_t i = 0; i < f.luma.size(); ++i) {
            if (!f.ground(i)) continue;
            const float d = glm::length(glm::vec2(f.world[i].x - t.crown.x, f.world[i].z - t.crown.z));
            const float r = glm::unpackHalf1x16(f.img.rgba_half[4 * i]), g = glm::unpackHalf1x16(f.img.rgba_half[4 * i + 1]);
            if (d < 0.6f * t.crown_radius && d > 6.0f * t.trunk_radius) {
                ur += r, ug += g, ul += f.luma[i], ++un;
            } else if (d > 2.0f * t.crown_radius) {
                orr += r, og += g, ++on;
            }
        }
        EXPECT_GT(un, 200u) << species;
        EXPECT_GT(on, 200u) << species;
        std::printf("%s, floor %s: under the crown r/g %.2f (luma %.4f, %zu px), open r/g %.2f (%zu px)\n", species.c_str(),
                    floor ? "on" : "off", ur / ug, ul / double(un), un, orr / og, on);
        return Ground{ur / ug, orr / og, ul / double(un)};
    };
    const Ground oak = measure("oak", true), spruce = measure("spruce", true), bare = measure("oak", false);
    EXPECT_GT(oak.under_rg, 1.0) << "leaf litter under the oak";
    EXPECT_GT(spruce.under_rg, 1.0) << "needle litter under the spruce";
    EXPECT_LT(spruce.under_luma, 0.9 * oak.under_luma) << "needle litter is darker";
    EXPECT_LT(oak.open_rg, 0.9) << "grass in the open";
    EXPECT_LT(bare.under_rg, 0.9) << "ground.floor false: grass under the crown too";
}

}  // namespace
}  // namespace sylva
