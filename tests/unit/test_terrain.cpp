// The terrain: its surface between samples, its min/max, the procedural relief, the ground's
// patches (coverage, restriction, stitching), planting on it, height maps through the scene,
// and the camera above the ground.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>

#include <unistd.h>

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>
#include <glm/gtc/matrix_transform.hpp>

#include "sylva/api/util.h"
#include "sylva/model/error.h"
#include "sylva/model/forest.h"
#include "sylva/model/prng.h"
#include "sylva/model/terrain.h"
#include "sylva/scene/forest_builder.h"
#include "sylva/scene/forest_cache.h"
#include "sylva/scene/scene.h"
#include "test_support.h"

namespace sylva {
namespace {

model::Terrain ramp(std::uint32_t n, float cell, float slope_x, float slope_z) {
    std::vector<float> h(std::size_t(n) * n);
    const glm::vec2 origin(-0.5f * cell * float(n - 1));
    for (std::uint32_t k = 0; k < n; ++k)
        for (std::uint32_t i = 0; i < n; ++i)
            h[std::size_t(k) * n + i] = slope_x * (origin.x + float(i) * cell) + slope_z * (origin.y + float(k) * cell);
    return model::Terrain(n, n, cell, origin, std::move(h));
}

TEST(Terrain, IsItsSamplesAndTheirTrianglesBetween) {
    // 3 × 2 samples, cell 2 m, origin (10, 20).
    const model::Terrain t(3, 2, 2.0f, {10.0f, 20.0f}, {0.0f, 1.0f, 2.0f, 4.0f, 5.0f, 9.0f});
    EXPECT_FLOAT_EQ(t.height(10.0f, 20.0f), 0.0f);
    EXPECT_FLOAT_EQ(t.height(12.0f, 20.0f), 1.0f);
    EXPECT_FLOAT_EQ(t.height(14.0f, 22.0f), 9.0f);
    // Cell (0, 0): h00 0, h10 1, h01 4, h11 5, split from (0, 0) to (1, 1).
    EXPECT_FLOAT_EQ(t.height(11.5f, 20.5f), 0.75f * 1.0f + 0.25f * (5.0f - 1.0f));  // fx ≥ fz
    EXPECT_FLOAT_EQ(t.height(10.5f, 21.5f), 0.75f * 4.0f + 0.25f * (5.0f - 4.0f));  // fz > fx
    // Beyond the grid: the edge continues outward.
    EXPECT_FLOAT_EQ(t.height(-100.0f, 20.0f), 0.0f);
    EXPECT_FLOAT_EQ(t.height(100.0f, 100.0f), 9.0f);
    EXPECT_FLOAT_EQ(t.min_height(), 0.0f);
    EXPECT_FLOAT_EQ(t.max_height(), 9.0f);
    EXPECT_FLOAT_EQ(model::Terrain().height(3.0f, 4.0f), 0.0f);
    EXPECT_TRUE(model::Terrain().flat());
}

TEST(Terrain, RefusesBadGrids) {
    EXPECT_THROW(model::Terrain(1, 5, 1.0f, {}, std::vector<float>(5)), model::ModelError);
    EXPECT_THROW(model::Terrain(2, 2, 0.0f, {}, std::vector<float>(4)), model::ModelError);
    EXPECT_THROW(model::Terrain(2, 2, 1.0f, {}, std::vector<float>(3)), model::ModelError);
    EXPECT_THROW(model::Terrain(2, 2, 1.0f, {}, {0.0f, 1.0f, NAN, 2.0f}), model::ModelError);
}

TEST(Terrain, NormalAndSlopeOfARamp) {
    const model::Terrain t = ramp(33, 1.0f, 0.5f, 0.0f);
    EXPECT_NEAR(t.slope_deg(0.0f, 0.0f), glm::degrees(std::atan(0.5f)), 0.01f);
    const glm::vec3 n = t.normal(0.0f, 0.0f);
    EXPECT_NEAR(n.x, -0.5f / std::sqrt(1.25f), 1e-5f);
    EXPECT_NEAR(n.z, 0.0f, 1e-6f);
}

TEST(Terrain, RangeHoldsEveryHeightOfTheRectangle) {
    // Against brute force over random rectangles of a random grid: never narrower.
    model::Pcg32 rng(7);
    const std::uint32_t nx = 97, nz = 61;
    std::vector<float> h(std::size_t(nx) * nz);
    for (float& v : h) v = rng.uniform(-50.0f, 50.0f);
    const model::Terrain t(nx, nz, 1.5f, {-20.0f, 5.0f}, h);
    for (int trial = 0; trial < 300; ++trial) {
        const glm::vec2 a(rng.uniform(-40.0f, 140.0f), rng.uniform(-10.0f, 100.0f));
        const glm::vec2 b = a + glm::vec2(rng.uniform(0.0f, 80.0f), rng.uniform(0.0f, 80.0f));
        float lo = 1e30f, hi = -1e30f;
        for (float z = a.y; z <= b.y; z += 0.25f)
            for (float x = a.x; x <= b.x; x += 0.25f) {
                lo = std::min(lo, t.height(x, z));
                hi = std::max(hi, t.height(x, z));
            }
        const glm::vec2 r = t.range(a, b);
        EXPECT_LE(r.x, lo + 1e-4f) << trial;
        EXPECT_GE(r.y, hi - 1e-4f) << trial;
    }
}

TEST(Terrain, ProceduralReliefIsSeededAndSpansItsRelief) {
    model::ReliefSpec spec;
    spec.seed = 11;
    spec.relief_m = 60.0f;
    spec.scale_m = 300.0f;
    const model::Terrain a = model::procedural_terrain(spec, 600.0f, 1.0f);
    const model::Terrain b = model::procedural_terrain(spec, 600.0f, 1.0f);
    EXPECT_EQ(a.heights(), b.heights());
    EXPECT_EQ(a.nx(), 601u);
    EXPECT_NEAR(a.cell(), 1.0f, 1e-6f);
    EXPECT_LE(a.max_height() - a.min_height(), 60.0f + 1e-3f);
    EXPECT_GT(a.max_height() - a.min_height(), 30.0f) << "the inner seven eighths keep most of the relief";
    EXPECT_FLOAT_EQ(a.height(-300.0f, 0.0f), 0.0f) << "levelled out at the edge";
    spec.seed = 12;
    EXPECT_NE(model::procedural_terrain(spec, 600.0f, 1.0f).heights(), a.heights());
    // Smooth: no step between neighbouring samples is more than a steep slope's.
    float steepest = 0.0f;
    for (std::uint32_t k = 0; k + 1 < a.nz(); ++k)
        for (std::uint32_t i = 0; i + 1 < a.nx(); ++i)
            steepest = std::max(steepest, std::abs(a.heights()[k * a.nx() + i + 1] - a.heights()[k * a.nx() + i]));
    EXPECT_LT(steepest, 1.5f);
}

// The patches cover the square about the camera once each (no gap, no overlap), their
// neighbours differ by at most a level, and `coarser` marks exactly the edges toward a larger one.
void check_patches(const model::Terrain& terrain, const glm::vec3& camera, float reach, bool fisheye) {
    model::TerrainLod lod;
    model::TerrainView view;
    view.camera = camera;
    view.reach_m = reach;
    view.fisheye = fisheye;
    model::select_terrain_patches(terrain, view, lod);
    ASSERT_FALSE(lod.patches.empty());
    const int P = int(model::TerrainLod::kPatchCells);
    // Rasterize every patch onto the finest lattice around the camera.
    const glm::vec2 cam = (glm::vec2(camera.x, camera.z) - lod.lattice_origin) / lod.lattice_cell;
    const int half = int(std::ceil(reach / lod.lattice_cell));
    const glm::ivec2 lo = glm::ivec2(glm::floor(cam)) - half;
    const int side = 2 * half;
    std::vector<std::uint8_t> hits(std::size_t(side) * side, 0);
    std::vector<int> level_at(std::size_t(side) * side, -1);
    for (const auto& p : lod.patches) {
        const int s = P << p.level;
        for (int z = std::max(0, p.origin.y - lo.y); z < std::min(side, p.origin.y + s - lo.y); ++z)
            for (int x = std::max(0, p.origin.x - lo.x); x < std::min(side, p.origin.x + s - lo.x); ++x) {
                ++hits[std::size_t(z) * side + x];
                level_at[std::size_t(z) * side + x] = int(p.level);
            }
    }
    for (std::size_t i = 0; i < hits.size(); ++i) ASSERT_EQ(hits[i], 1) << "lattice cell " << i << " covered " << int(hits[i]) << " times";
    std::set<std::uint32_t> levels;
    for (const auto& p : lod.patches) {
        levels.insert(p.level);
        const int s = P << p.level;
        const glm::ivec2 across[4] = {{p.origin.x - 1, p.origin.y + s / 2},
                                      {p.origin.x + s, p.origin.y + s / 2},
                                      {p.origin.x + s / 2, p.origin.y - 1},
                                      {p.origin.x + s / 2, p.origin.y + s}};
        for (int e = 0; e < 4; ++e) {
            const glm::ivec2 c = across[e] - lo;
            if (c.x < 0 || c.y < 0 || c.x >= side || c.y >= side) continue;
            const int L = level_at[std::size_t(c.y) * side + c.x];
            EXPECT_LE(std::abs(L - int(p.level)), 1) << "restricted";
            EXPECT_EQ((p.coarser >> e) & 1u, L == int(p.level) + 1 ? 1u : 0u) << "edge " << e;
        }
    }
    if (!terrain.flat() || fisheye) {
        EXPECT_GT(levels.size(), 2u) << "finer near the camera";
    }
}

TEST(Terrain, PatchesCoverTheGroundOnceRestrictedAndStitched) {
    model::ReliefSpec spec;
    spec.relief_m = 50.0f;
    const model::Terrain hills = model::procedural_terrain(spec, 800.0f, 1.0f);
    check_patches(hills, {10.0f, 20.0f, -30.0f}, 600.0f, false);
    check_patches(hills, {350.0f, 5.0f, 0.0f}, 300.0f, false);
    check_patches(model::Terrain(), {3.0f, 1.7f, 4.0f}, 1800.0f, true);  // a fisheye's level ground
    // Level ground under a pinhole: a few large patches, nothing split.
    model::TerrainLod lod;
    model::TerrainView level;
    level.camera = {0.0f, 1.7f, 0.0f};
    model::select_terrain_patches(model::Terrain(), level, lod);
    EXPECT_LE(lod.patches.size(), 9u);
}

TEST(Terrain, PatchesOutsideTheViewAreNotListed) {
    model::ReliefSpec spec;
    spec.relief_m = 50.0f;
    const model::Terrain hills = model::procedural_terrain(spec, 800.0f, 1.0f);
    const glm::vec3 eye(0.0f, hills.height(0.0f, 0.0f) + 2.0f, 0.0f);
    const glm::mat4 vp = glm::perspective(glm::radians(45.0f), 16.0f / 9.0f, 0.1f, 2000.0f) *
                         glm::lookAt(eye, eye + glm::vec3(1.0f, -0.1f, 0.0f), glm::vec3(0.0f, 1.0f, 0.0f));
    model::TerrainLod all, seen;
    model::TerrainView view;
    view.camera = eye;
    view.view_proj = vp;
    model::select_terrain_patches(hills, view, all);
    view.cull = true;
    model::select_terrain_patches(hills, view, seen);
    EXPECT_LT(seen.patches.size(), all.patches.size() / 2);
    for (const auto& p : seen.patches)
        EXPECT_GT(float(p.origin.x + (16 << p.level)) * seen.lattice_cell + seen.lattice_origin.x, eye.x - 1.0f)
            << "a patch wholly behind the camera";
}

TEST(Terrain, TreesStandOnItNoneOnCliffs) {
    // A 30° ramp beside a 60° one: no tree on the steep half; every trunk base on the surface
    // (within its sink: radius × tan slope).
    const std::uint32_t n = 121;
    std::vector<float> h(std::size_t(n) * n);
    for (std::uint32_t k = 0; k < n; ++k)
        for (std::uint32_t i = 0; i < n; ++i) {
            const float x = -60.0f + float(i);
            h[std::size_t(k) * n + i] = x < 0.0f ? std::tan(glm::radians(30.0f)) * x : std::tan(glm::radians(60.0f)) * x;
        }
    const model::Terrain t(n, n, 1.0f, {-60.0f, -60.0f}, h);
    model::ForestSpec fs;
    fs.seed = 5;
    fs.trees = 60;
    fs.width_m = 100.0f;
    fs.depth_m = 100.0f;
    fs.min_spacing_m = 3.0f;
    fs.species = {{0, 1.0f, {10.0f, 12.0f}}};
    fs.terrain = &t;
    fs.max_slope_deg = 45.0f;
    const auto trees = model::plant_forest(fs);
    ASSERT_EQ(trees.size(), 60u);
    for (const auto& p : trees) {
        EXPECT_LT(p.position.x, 0.5f) << "no tree on the 60° slope";
        EXPECT_FLOAT_EQ(p.position.y, t.height(p.position.x, p.position.z));
    }
    // Elevation bands: species 1 only above −10 m, species 0 only below.
    fs.species = {{0, 1.0f, {10.0f, 12.0f}, {-1000.0f, -10.0f}}, {1, 1.0f, {10.0f, 12.0f}, {-10.0f, 1000.0f}}};
    for (const auto& p : model::plant_forest(fs)) EXPECT_EQ(p.species, p.position.y < -10.0f ? 0 : 1) << p.position.y;
}

// A 16-bit greyscale PNG of `v` (w × h), as bytes.
std::string png16(const std::vector<std::uint16_t>& v, int w, int h) {
    const auto path = std::filesystem::temp_directory_path() / ("sylva_height_" + std::to_string(::getpid()) + ".png");
    auto out = OIIO::ImageOutput::create(path.string());
    const OIIO::ImageSpec spec(w, h, 1, OIIO::TypeDesc::UINT16);
    EXPECT_TRUE(out && out->open(path.string(), spec) && out->write_image(OIIO::TypeDesc::UINT16, v.data()) && out->close());
    std::ifstream f(path, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    std::filesystem::remove(path);
    return bytes;
}

TEST(Terrain, AHeightMapRoundTripsThroughTheScene) {
    const int w = 40, h = 30;
    std::vector<std::uint16_t> v(std::size_t(w) * h);
    for (int k = 0; k < h; ++k)
        for (int i = 0; i < w; ++i) v[std::size_t(k) * w + i] = std::uint16_t((i * 1500 + k * 700) % 65536);
    const std::string data = api::base64_encode(png16(v, w, h));
    const std::string json = R"({"forest": {"trees": 3, "area": {"width": 20, "depth": 20}}, "terrain": {"height_map": {"data": ")" + data +
                             R"(", "cell_m": 2, "height_range_m": [-5, 15]}}})";
    const scene::SceneSpec spec = scene::parse_scene(json);
    ASSERT_TRUE(spec.terrain.map);
    const model::Terrain& t = *spec.terrain.map;
    EXPECT_EQ(t.nx(), 40u);
    EXPECT_EQ(t.nz(), 30u);
    // Centred on the origin; sample (i, k) at −19.5·2 + 2i, −14.5·2 + 2k.
    for (int k = 0; k < h; k += 7)
        for (int i = 0; i < w; i += 5) {
            const float expected = -5.0f + 20.0f * float(v[std::size_t(k) * w + i]) / 65535.0f;
            EXPECT_NEAR(t.height(-39.0f + 2.0f * float(i), -29.0f + 2.0f * float(k)), expected, 1e-4f) << i << "," << k;
        }
    // The forest stands on it, and the same scene plants the same forest.
    const auto& elements = test::default_elements();
    const auto& species = test::default_species();
    const scene::Forest forest = scene::build_forest(spec, elements, species);
    for (const auto& p : forest.placements) EXPECT_NEAR(p.position.y, t.height(p.position.x, p.position.z), 0.5f);
    EXPECT_EQ(scene::forest_key(spec, elements, species).bytes, scene::forest_key(scene::parse_scene(json), elements, species).bytes);
}

TEST(Terrain, BadHeightMapsAreRefusedByField) {
    auto refused = [](const std::string& terrain, const std::string& field, const std::string& words) {
        try {
            scene::parse_scene(R"({"terrain": )" + terrain + "}");
            ADD_FAILURE() << terrain << " was accepted";
        } catch (const scene::SceneError& e) {
            ASSERT_FALSE(e.issues().empty());
            EXPECT_EQ(e.issues()[0].field, field) << terrain;
            EXPECT_NE(e.issues()[0].message.find(words), std::string::npos) << e.issues()[0].message;
        }
    };
    const std::string png = api::base64_encode(png16(std::vector<std::uint16_t>(16, 100), 4, 4));
    refused(R"({"height_map": {"data": ")" + png + R"("}})", "/terrain/height_map/data", "height_range_m");
    refused(R"({"height_map": {"data": "@@@@"}})", "/terrain/height_map/data", "base64");
    refused(R"({"height_map": {"data": "aGVsbG8gd29ybGQ="}})", "/terrain/height_map/data", "not a PNG, TIFF or EXR");
    refused(R"({"relief_m": 10, "height_map": {"data": ")" + png + R"(", "height_range_m": [0, 1]}})", "/terrain/relief_m", "not both");
    refused(R"({"height_map": {"cell_m": 1}})", "/terrain/height_map", "one of them");
    refused(R"({"height_map": {"asset": "nowhere", "height_range_m": [0, 10]}})", "/terrain/height_map/asset", "no height map 'nowhere'");
    refused(R"({"height_map": {"data": ")" + png + R"(", "height_range_m": [5, 1]}})", "/terrain/height_map/height_range_m", "low < high");
    refused(R"({"relief_m": -1})", "/terrain/relief_m", "");
    const std::string one_row = api::base64_encode(png16(std::vector<std::uint16_t>(4, 100), 4, 1));
    refused(R"({"height_map": {"data": ")" + one_row + R"(", "height_range_m": [0, 1]}})", "/terrain/height_map/data", "2 to 4096");
}

TEST(Terrain, TheCameraStandsAboveTheGround) {
    const model::Terrain t = ramp(201, 1.0f, 0.3f, 0.0f);
    scene::SceneSpec spec = scene::parse_scene(R"({"camera": {"position": [40, 1.7, 0], "target": [0, 5, 10]}})");
    scene::CameraMatrices c = scene::resolve_camera(spec, glm::vec3(-10.0f), glm::vec3(10.0f), t);
    EXPECT_NEAR(c.position.y, 0.3f * 40.0f + 1.7f, 1e-4f);
    EXPECT_NEAR(c.target.y, 5.0f, 1e-4f);
    spec = scene::parse_scene(R"({"camera": {"position": [40, 1.7, 0], "target": [0, 5, 10], "above_ground": false}})");
    EXPECT_NEAR(scene::resolve_camera(spec, glm::vec3(-10.0f), glm::vec3(10.0f), t).position.y, 1.7f, 1e-6f);
    // Framed automatically over a hill: never below 2 m above it.
    spec = scene::parse_scene("{}");
    c = scene::resolve_camera(spec, glm::vec3(-50.0f, 0.0f, -50.0f), glm::vec3(50.0f, 1.0f, 50.0f), ramp(401, 1.0f, -1.0f, -1.0f));
    EXPECT_GE(c.position.y, -c.position.x - c.position.z + 2.0f - 1e-3f);
}

}  // namespace
}  // namespace sylva
