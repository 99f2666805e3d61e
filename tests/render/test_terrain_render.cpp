// The land as drawn: the ground the frame shows is the height map's surface, trunk bases
// stand on it, and shadows fall across its slopes. Ground points are put back in the world
// from their pixel's ray and the distance channel.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>

#include <unistd.h>

#include <OpenImageIO/imageio.h>

#include "render_support.h"
#include "sylva/api/util.h"
#include "sylva/frame/ground_truth.h"
#include "sylva/model/terrain.h"

namespace sylva {
namespace {
using test::RenderTest;

// Rolling hills with a tilt: h(x, z) metres, and the 16-bit map of it (129 × 129 samples, 1 m).
constexpr int kSide = 129;
constexpr float kLow = -12.0f, kHigh = 12.0f;
float hills(float x, float z) { return 5.0f * std::sin(x / 13.0f) * std::cos(z / 9.0f) + 0.12f * x; }

struct Map {
    std::string base64;
    model::Terrain terrain;  // the map's samples as a reader of the PNG has them
};
Map hill_map() {
    std::vector<std::uint16_t> v(std::size_t(kSide) * kSide);
    std::vector<float> q(v.size());
    const float half = 0.5f * float(kSide - 1);
    for (int k = 0; k < kSide; ++k)
        for (int i = 0; i < kSide; ++i) {
            const float h = hills(float(i) - half, float(k) - half);
            const auto code = static_cast<std::uint16_t>(std::lround((h - kLow) / (kHigh - kLow) * 65535.0f));
            v[std::size_t(k) * kSide + i] = code;
            q[std::size_t(k) * kSide + i] = kLow + (kHigh - kLow) * float(code) / 65535.0f;
        }
    const auto path = std::filesystem::temp_directory_path() / ("sylva_hills_" + std::to_string(::getpid()) + ".png");
    auto out = OIIO::ImageOutput::create(path.string());
    const OIIO::ImageSpec spec(kSide, kSide, 1, OIIO::TypeDesc::UINT16);
    EXPECT_TRUE(out && out->open(path.string(), spec) && out->write_image(OIIO::TypeDesc::UINT16, v.data()) && out->close());
    std::ifstream f(path, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    std::filesystem::remove(path);
    return {api::base64_encode(bytes), model::Terrain(kSide, kSide, 1.0f, glm::vec2(-half), std::move(q))};
}

std::string hill_scene(const Map& map, bool shadows, int width = 480, int height = 320) {
    return R"({"seed": 4, "forest": {"trees": 14, "area": {"width": 50, "depth": 50}, "spacing": 6,
               "species": [{"name": "oak", "height": [9, 11]}, {"name": "spruce", "height": [10, 12]}]},
               "terrain": {"height_map": {"data": ")" +
           map.base64 + R"(", "cell_m": 1, "height_range_m": [-12, 12]}},
               "camera": {"position": [8, 16, -48], "target": [0, 2, 0]},
               "light": {"sun_direction": [0.6, 0.55, 0.3]},
               "image": {"width": )" +
           std::to_string(width) + R"(, "height": )" + std::to_string(height) + R"(},
               "quality": {"foliage": "none", "shadows": {"enabled": )" +
           (shadows ? "true" : "false") + "}}}";
}

struct Seen {
    frame::RenderedImage img;
    std::vector<glm::vec3> world;  // each pixel's surface point (camera + ray · distance)
};
Seen render_seen(const std::string& json) {
    const auto result = test::render_json(json);
    Seen s{result.frames.at(0), {}};
    s.world = test::pixel_points(s.img, result.cameras.at(0));
    return s;
}

TEST_F(RenderTest, TheGroundIsTheHeightMapAndTrunksStandOnIt) {
    const Map map = hill_map();
    const Seen s = render_seen(hill_scene(map, true, 960, 640));
    test::write_artifact("terrain-hills", test::to_rgba8(s.img));
    // Ground pixels within 60 m: their points lie on the map's surface, within the ground's
    // level of detail.
    double sum = 0.0, worst = 0.0;
    std::size_t n = 0;
    const glm::vec3 eye(8.0f, 16.0f + map.terrain.height(8.0f, -48.0f), -48.0f);
    for (std::size_t i = 0; i < s.world.size(); ++i) {
        if (s.img.id[i] != 0 || !std::isfinite(s.img.depth[i]) || s.img.depth[i] > 60.0f) continue;
        const double e = std::abs(s.world[i].y - map.terrain.height(s.world[i].x, s.world[i].z));
        sum += e;
        worst = std::max(worst, e);
        ++n;
    }
    ASSERT_GT(n, 80000u) << "the ground fills the lower frame";
    std::printf("ground: %zu px within 60 m, off the map's surface by %.4f m on average, %.4f m at most\n", n, sum / double(n), worst);
    // The ground's level of detail misplaces it by at most TerrainLod::kErrorPx (2 pixels:
    // 14 cm at 60 m here); its finest patches are the map's own triangles.
    EXPECT_LT(sum / double(n), 0.02);
    EXPECT_LT(worst, 0.15);
    // Each tree's lowest pixel (foliage none: its trunk's foot) is where the trunk meets the
    // ground, when the ground just below it in the image is as far away (no hill in front):
    // its point lies on the surface within a pixel's footprint there and 3 cm.
    std::vector<long> foot(15, -1);
    for (std::size_t i = 0; i < s.world.size(); ++i) {
        const std::uint32_t id = s.img.id[i] & frame::kIdTreeMask;
        if (id == 0 || id > 14) continue;
        foot[id] = long(i);  // rows go down the image: the last one is the lowest
    }
    int feet = 0;
    std::vector<float> offs;
    for (std::uint32_t id = 1; id <= 14; ++id) {
        if (foot[id] < 0) continue;
        const std::size_t i = std::size_t(foot[id]), below = i + s.img.width;
        if (below >= s.world.size() || s.img.id[below] != 0 || std::abs(s.img.depth[below] - s.img.depth[i]) > 1.0f) continue;
        const glm::vec3 p = s.world[i];
        const float off = p.y - map.terrain.height(p.x, p.z);
        const float pixel = s.img.depth[i] * 2.0f * std::tan(glm::radians(22.5f)) / float(s.img.height);
        std::printf("tree %u: foot at (%.2f, %.2f, %.2f), %.3f m above the surface (%.1f m away, a pixel %.3f m, slope %.0f deg)\n", id,
                    p.x, p.y, p.z, off, s.img.depth[i], pixel, map.terrain.slope_deg(p.x, p.z));
        EXPECT_LT(std::abs(off), 0.03f + pixel) << "tree " << id;
        offs.push_back(std::abs(off));
        ++feet;
    }
    std::sort(offs.begin(), offs.end());
    ASSERT_FALSE(offs.empty());
    EXPECT_LT(offs[offs.size() / 2], 0.05f) << "the median foot";
    EXPECT_GE(feet, 8) << "most trunks' feet are in view";
}

TEST_F(RenderTest, ShadowsFallAcrossSlopes) {
    // The same frame with and without shadows: on sloping ground (over 10°) many pixels are
    // darker with them, in the trees' shadows.
    const Map map = hill_map();
    const Seen lit = render_seen(hill_scene(map, true));
    const Seen bare = render_seen(hill_scene(map, false));
    std::size_t slope_px = 0, shaded = 0;
    for (std::size_t i = 0; i < lit.world.size(); ++i) {
        if (lit.img.id[i] != 0 || !std::isfinite(lit.img.depth[i])) continue;
        if (map.terrain.slope_deg(lit.world[i].x, lit.world[i].z) < 10.0f) continue;
        ++slope_px;
        const float a = glm::dot(test::linear_rgb(lit.img, i), glm::vec3(0.2126f, 0.7152f, 0.0722f));
        const float b = glm::dot(test::linear_rgb(bare.img, i), glm::vec3(0.2126f, 0.7152f, 0.0722f));
        if (a < 0.7f * b) ++shaded;
    }
    std::printf("sloping ground: %zu px, %zu of them in shadow\n", slope_px, shaded);
    EXPECT_GT(slope_px, 5000u);
    EXPECT_GT(shaded, 1000u);
}

TEST_F(RenderTest, UndergrowthIsItsOwnClassAndSwaysInTheWind) {
    // From eye height in a stand: undergrowth pixels carry the undergrowth bit alone (class 5,
    // no tree id), move between frames in the wind, and are gone with density 0.
    auto scene = [](const std::string& ground) {
        return R"({"seed": 6, "forest": {"trees": 30, "density": 400}, "wind": {"strength": 6},
                   "camera": {"position": [-12, 1.6, -14], "target": [4, 1.0, 4]}, "ground": )" +
               ground +
               R"(, "image": {"width": 480, "height": 270}, "output": {"format": "exr", "channels": ["colour", "Z", "id", "motion"]}})";
    };
    const auto result = test::render_json(scene("{}"));
    const frame::RenderedImage& img = result.frames.at(0);
    test::write_artifact("undergrowth", test::to_rgba8(img));
    std::size_t plants = 0, moving = 0;
    for (std::size_t i = 0; i < img.id.size(); ++i) {
        if (frame::semantic_class(img.id[i], img.depth[i]) != frame::SemanticClass::Undergrowth) continue;
        ++plants;
        EXPECT_EQ(img.id[i] & frame::kIdTreeMask, 0u);
        if (glm::length(glm::vec2(img.motion[2 * i], img.motion[2 * i + 1])) > 0.05f) ++moving;
    }
    std::printf("undergrowth: %zu px, %zu of them moving more than 0.05 px a frame\n", plants, moving);
    EXPECT_GT(plants, 2000u) << "the undergrowth fills part of the lower frame";
    EXPECT_GT(moving, plants / 4) << "and sways";
    const auto none = test::render_json(scene(R"({"undergrowth": {"density": 0}})"));
    for (std::size_t i = 0; i < none.frames.at(0).id.size(); ++i)
        ASSERT_NE(frame::semantic_class(none.frames.at(0).id[i], none.frames.at(0).depth[i]), frame::SemanticClass::Undergrowth);
}

}  // namespace
}  // namespace sylva
