// Ground truth for training data (docs/training-data.md): the camera the metadata returns
// projects trees onto their ids; boxes and pixel counts are the id channel's; every class
// is there and agrees with id and species; motion predicts the next frame; many cameras give
// the single-camera images byte for byte; the bundle is a tar of the named members.
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <set>

#include <OpenImageIO/imageio.h>
#include <glm/gtc/packing.hpp>
#include <nlohmann/json.hpp>

#include "render_support.h"
#include "sylva/frame/ground_truth.h"
#include "sylva/image/bundle.h"

using namespace sylva;
using test::RenderTest;

namespace {

using Members = std::map<std::string, std::vector<unsigned char>>;

// A reader of the ustar members the bundle writes (regular files only).
Members untar(const std::vector<unsigned char>& tar) {
    Members out;
    std::size_t at = 0;
    while (at + 512 <= tar.size()) {
        const char* h = reinterpret_cast<const char*>(tar.data() + at);
        if (h[0] == 0) break;
        const std::string name(h, strnlen(h, 100));
        const std::size_t size = std::strtoull(std::string(h + 124, 12).c_str(), nullptr, 8);
        out[name] = std::vector<unsigned char>(tar.begin() + std::ptrdiff_t(at + 512), tar.begin() + std::ptrdiff_t(at + 512 + size));
        at += 512 + (size + 511) / 512 * 512;
    }
    return out;
}

// A 16-bit grey PNG mask decoded by OpenImageIO (from a file in the test's output folder).
std::vector<std::uint32_t> read_mask16(const std::vector<unsigned char>& png, int& w, int& h) {
    const auto file = std::filesystem::path(SYLVA_RENDER_OUT) / "ground_truth_mask.png";
    std::filesystem::create_directories(file.parent_path());
    std::ofstream(file, std::ios::binary).write(reinterpret_cast<const char*>(png.data()), std::streamsize(png.size()));
    auto in = OIIO::ImageInput::open(file.string());
    EXPECT_TRUE(in) << OIIO::geterror();
    if (!in) return {};
    w = in->spec().width;
    h = in->spec().height;
    std::vector<std::uint16_t> v(std::size_t(w) * h);
    in->read_image(0, 0, 0, 1, OIIO::TypeDesc::UINT16, v.data());
    return {v.begin(), v.end()};
}

frame::SceneResult render_bundle_scene(const std::string& json, std::vector<unsigned char>* bundle = nullptr) {
    auto spec = scene::parse_scene(json);
    auto& e = test::env();
    auto r = frame::render_scene(*e.renderer, e.elements, e.species, spec);
    if (bundle) *bundle = image::encode_bundle(r, spec, e.elements, e.species);
    return r;
}

constexpr const char* kStand = R"({"seed": 7, "forest": {"trees": 12}, "image": {"width": 480, "height": 300},
    "quality": {"preset": "ground_truth"}, "output": {"format": "tar", "channels": ["colour", "Z", "id", "class", "species", "normal"],
    "masks": ["id", "class"], "coco": true}})";

}  // namespace

TEST_F(RenderTest, EachTreeBaseProjectsOntoItsIdWithTheReturnedCamera) {
    // Seen from 35° above the ground, so that most trunk bases are in view.
    std::vector<unsigned char> tar;
    const auto r = render_bundle_scene(R"({"seed": 7, "forest": {"trees": 30}, "image": {"width": 640, "height": 400},
        "camera": {"position": [-60, 55, -60], "target": [0, 0, 0]}, "quality": {"preset": "ground_truth"}, "output": {"format": "tar"}})",
                                       &tar);
    const Members m = untar(tar);
    ASSERT_TRUE(m.count("000000.json"));
    const auto meta = nlohmann::json::parse(m.at("000000.json"));
    const auto& img = r.image();
    glm::dmat3 K, R;
    glm::dvec3 t;
    for (int i = 0; i < 3; ++i) {
        t[i] = meta["camera"]["opencv"]["t"][i];
        for (int j = 0; j < 3; ++j) {
            K[j][i] = meta["camera"]["opencv"]["K"][i][j];
            R[j][i] = meta["camera"]["opencv"]["R"][i][j];
        }
    }
    int checked = 0, hit = 0;
    for (const auto& tree : meta["trees"]) {
        const glm::dvec3 X(tree["position"][0], tree["position"][1], tree["position"][2]);
        const glm::dvec3 c = R * X + t;
        if (c.z <= 0) continue;
        const glm::dvec3 p = K * c;
        const double u = p.x / p.z, v = p.y / p.z;
        if (u < 3 || v < 3 || u > img.width - 4 || v > img.height - 4) continue;
        // Visible at its base: nothing nearer than the base (less a trunk's width) around it.
        const double dist = glm::length(X - glm::dvec3(glm::inverse(R) * -t));
        bool occluded = false, found = false;
        for (int dy = -2; dy <= 2; ++dy)
            for (int dx = -2; dx <= 2; ++dx) {
                const std::size_t i = std::size_t(std::lround(v) + dy) * img.width + std::size_t(std::lround(u) + dx);
                occluded = occluded || img.depth[i] < dist - 1.5;
                found = found || (img.id[i] & frame::kIdTreeMask) == tree["id"].get<std::uint32_t>();
            }
        if (occluded) continue;
        ++checked;
        hit += found;
        EXPECT_TRUE(found) << "tree " << tree["id"] << " projects to (" << u << ", " << v << ") but no pixel within 2 px has its id";
        EXPECT_NEAR(tree["base_pixel"][0].get<double>(), u, 1e-6);
    }
    std::cout << checked << " of " << meta["trees"].size() << " trees visible at their base, " << hit << " on their id\n";
    EXPECT_GE(checked, 8) << "too few trees visible at their base to test the projection";
    // The OpenGL matrices are the same camera.
    glm::dmat4 view, proj;
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) {
            view[j][i] = meta["camera"]["opengl"]["view"][i][j];
            proj[j][i] = meta["camera"]["opengl"]["projection"][i][j];
        }
    const auto& tree = meta["trees"][0];
    const glm::dvec4 clip = proj * view * glm::dvec4(tree["position"][0], tree["position"][1], tree["position"][2], 1.0);
    const double u_gl = (clip.x / clip.w * 0.5 + 0.5) * img.width - 0.5, v_gl = (0.5 - clip.y / clip.w * 0.5) * img.height - 0.5;
    const glm::dvec3 p = K * (R * glm::dvec3(tree["position"][0], tree["position"][1], tree["position"][2]) + t);
    EXPECT_NEAR(u_gl, p.x / p.z, 1e-3);
    EXPECT_NEAR(v_gl, p.y / p.z, 1e-3);
}

TEST_F(RenderTest, BoxesAndPixelCountsAreTheIdChannels) {
    std::vector<unsigned char> tar;
    const auto r = render_bundle_scene(kStand, &tar);
    const Members m = untar(tar);
    for (const char* name : {"000000.png", "000000.exr", "000000.json", "000000.id.png", "000000.class.png", "000000.coco.json"})
        EXPECT_TRUE(m.count(name)) << name;
    int w = 0, h = 0;
    const auto id = read_mask16(m.at("000000.id.png"), w, h);
    ASSERT_EQ(std::size_t(w) * std::size_t(h), id.size());
    const auto meta = nlohmann::json::parse(m.at("000000.json"));
    const auto coco = nlohmann::json::parse(m.at("000000.coco.json"));
    std::map<std::uint32_t, std::array<int, 5>> seen;  // pixels, x0, y0, x1, y1
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const std::uint32_t t = id[std::size_t(y) * w + x];
            if (!t) continue;
            auto [it, fresh] = seen.try_emplace(t, std::array<int, 5>{0, x, y, x, y});
            auto& s = it->second;
            ++s[0];
            s[1] = std::min(s[1], x), s[2] = std::min(s[2], y), s[3] = std::max(s[3], x), s[4] = std::max(s[4], y);
        }
    EXPECT_GE(seen.size(), 8u);
    std::size_t visible = 0;
    for (const auto& tree : meta["trees"]) {
        const std::uint32_t t = tree["id"];
        const auto it = seen.find(t);
        if (it == seen.end()) {
            EXPECT_EQ(tree["pixels"], 0u);
            EXPECT_TRUE(tree["box2d"].is_null());
            continue;
        }
        ++visible;
        EXPECT_EQ(tree["pixels"].get<int>(), it->second[0]) << "tree " << t;
        for (int k = 0; k < 4; ++k) EXPECT_EQ(tree["box2d"][k].get<int>(), it->second[k + 1]) << "tree " << t;
        EXPECT_GT(tree["height_m"].get<double>(), 1.0);
        EXPECT_GT(tree["dbh_m"].get<double>(), 0.0);
        EXPECT_GE(tree["box3d"]["max"][1].get<double>(), tree["height_m"].get<double>() * 0.9);
    }
    EXPECT_EQ(coco["annotations"].size(), visible);
    // The RLE counts of each annotation cover the image and its area.
    for (const auto& a : coco["annotations"]) {
        std::uint64_t total = 0, on = 0;
        bool in = false;
        for (const auto& c : a["segmentation"]["counts"]) {
            total += c.get<std::uint64_t>();
            if (in) on += c.get<std::uint64_t>();
            in = !in;
        }
        EXPECT_EQ(total, std::uint64_t(w) * std::uint64_t(h));
        EXPECT_EQ(on, a["area"].get<std::uint64_t>());
    }
    EXPECT_EQ(meta["level_of_detail"]["preset"], "ground_truth");
    EXPECT_EQ(meta["level_of_detail"]["foliage"], "geometry");
    EXPECT_EQ(meta["level_of_detail"]["cull_px"], 0.0);
    (void)r;
}

TEST_F(RenderTest, EveryClassIsPresentAndAgreesWithIdAndSpecies) {
    // A low camera inside the stand: sky above, ground and undergrowth below, trunks, branches
    // and leaves.
    const auto r = render_bundle_scene(R"({"seed": 7, "forest": {"trees": 12}, "image": {"width": 480, "height": 300},
        "camera": {"position": [-20, 3, -20], "target": [0, 9, 0]}, "quality": {"preset": "ground_truth"},
        "output": {"format": "tar"}})");
    const auto& img = r.image();
    std::vector<int> species;
    for (const auto& p : r.forest->placements) species.push_back(p.species);
    const auto cam = frame::camera_model(r.cameras[0], scene::parse_scene("{}").camera, img.width, img.height);
    const auto ch = frame::derive_channels(img, species, cam);
    std::size_t count[6] = {};
    for (std::size_t i = 0; i < ch.cls.size(); ++i) {
        ASSERT_LT(ch.cls[i], 6u);
        ++count[ch.cls[i]];
        const auto cls = static_cast<frame::SemanticClass>(ch.cls[i]);
        if (cls == frame::SemanticClass::Sky || cls == frame::SemanticClass::Ground || cls == frame::SemanticClass::Undergrowth) {
            EXPECT_EQ(ch.id[i], 0u);
            EXPECT_EQ(ch.species[i], 0u);
        } else {
            ASSERT_GT(ch.id[i], 0u) << "a tree pixel without its tree";
            EXPECT_EQ(ch.species[i], std::uint32_t(species[ch.id[i] - 1] + 1));
        }
    }
    for (int c = 0; c < 6; ++c) EXPECT_GT(count[c], 200u) << frame::kSemanticNames[c];
    // Camera-space normals: unit length on surfaces, the ground's facing up (−y in OpenCV axes).
    std::size_t ground_up = 0;
    for (std::size_t i = 0; i < ch.cls.size(); ++i) {
        if (ch.cls[i] != 1) continue;
        const glm::dvec3 n(glm::unpackHalf1x16(ch.normal[3 * i]), glm::unpackHalf1x16(ch.normal[3 * i + 1]),
                           glm::unpackHalf1x16(ch.normal[3 * i + 2]));
        EXPECT_NEAR(glm::length(n), 1.0, 0.01);
        ground_up += glm::dot(n, cam.R * glm::dvec3(0, 1, 0)) > 0.99;
    }
    EXPECT_EQ(ground_up, count[1]);
    test::write_artifact("ground_truth_colour", test::to_rgba8(img));
}

namespace {

// Mean colour error over pixels `mask` of `next` against `prev` warped back by `motion`
// (bilinear), and against `prev` itself.
std::pair<double, double> warp_error(const frame::RenderedImage& prev, const frame::RenderedImage& next, const std::vector<bool>& mask) {
    const int w = int(next.width), h = int(next.height);
    auto colour = [&](const frame::RenderedImage& img, int x, int y, int k) {
        x = std::clamp(x, 0, w - 1), y = std::clamp(y, 0, h - 1);
        return glm::unpackHalf1x16(img.rgba_half[4 * (std::size_t(y) * w + x) + std::size_t(k)]);
    };
    double warped = 0, still = 0;
    std::size_t n = 0;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const std::size_t i = std::size_t(y) * w + x;
            if (!mask[i]) continue;
            const double sx = double(x) - double(next.motion[2 * i]), sy = double(y) - double(next.motion[2 * i + 1]);
            const int x0 = int(std::floor(sx)), y0 = int(std::floor(sy));
            const double fx = sx - x0, fy = sy - y0;
            for (int k = 0; k < 3; ++k) {
                const double c = (1 - fx) * (1 - fy) * colour(prev, x0, y0, k) + fx * (1 - fy) * colour(prev, x0 + 1, y0, k) +
                                 (1 - fx) * fy * colour(prev, x0, y0 + 1, k) + fx * fy * colour(prev, x0 + 1, y0 + 1, k);
                const double target = colour(next, x, y, k);
                warped += std::abs(c - target);
                still += std::abs(colour(prev, x, y, k) - target);
            }
            ++n;
        }
    return {warped / double(std::max<std::size_t>(n, 1)), still / double(std::max<std::size_t>(n, 1))};
}

}  // namespace

TEST_F(RenderTest, MotionPredictsTheNextFrameUnderAMovingCameraAndInWind) {
    auto& e = test::env();
    // A moving camera over a still forest: frame t from A, frame t+1 from B (0.4 m to the side).
    auto spec = scene::parse_scene(R"({"seed": 4, "forest": {"trees": 6}, "image": {"width": 320, "height": 200}, "wind": {"strength": 0},
        "camera": {"position": [-16, 6, -16], "target": [0, 7, 0]}, "quality": {"preset": "ground_truth"}, "output": {"channels": ["colour", "motion"]}})");
    auto plan = frame::plan_scene(frame::profile_of(*e.renderer), e.elements, e.species, spec);
    frame::FrameStats stats;
    const auto a = e.renderer->render(plan.first_frame, plan.params, stats);
    auto moved = spec;
    moved.camera.position += glm::vec3(0.4f, 0.0f, -0.4f);
    frame::FrameParams pb = plan.params;
    pb.camera = scene::resolve_camera(moved, plan.first_frame.bounds_min(), plan.first_frame.bounds_max());
    pb.previous_camera = plan.params.camera;
    pb.has_previous_camera = true;
    plan.first_frame.cull(e.elements, frame::lod_view(pb));
    const auto b = e.renderer->render(plan.first_frame, pb, stats);
    std::vector<bool> trees(b.id.size());
    double mean_motion = 0;
    for (std::size_t i = 0; i < b.id.size(); ++i) {
        trees[i] = b.id[i] != 0;
        mean_motion += trees[i] ? std::hypot(b.motion[2 * i], b.motion[2 * i + 1]) : 0.0;
    }
    const auto [warped, still] = warp_error(a, b, trees);
    std::cout << "moving camera: mean motion " << mean_motion / double(std::count(trees.begin(), trees.end(), true)) << " px; error warped "
              << warped << ", unwarped " << still << "\n";
    EXPECT_LT(warped, 0.6 * still) << "the motion channel does not predict the moved camera's frame";

    // Wind: frame 1 half a second after frame 0, strong wind, the camera still.
    const auto r = test::render_json(R"({"seed": 4, "forest": {"trees": 6}, "image": {"width": 320, "height": 200},
        "wind": {"strength": 14, "gustiness": 0.6}, "camera": {"position": [-12, 7, -12], "target": [0, 8, 0]},
        "quality": {"preset": "ground_truth"}, "output": {"frames": 2, "fps": 3, "channels": ["colour", "motion"]}})");
    ASSERT_EQ(r.frames.size(), 2u);
    const auto& f0 = r.frames[0];
    const auto& f1 = r.frames[1];
    std::vector<bool> moving(f1.id.size());
    std::size_t n = 0;
    for (std::size_t i = 0; i < f1.id.size(); ++i) {
        moving[i] = f1.id[i] != 0 && std::hypot(f1.motion[2 * i], f1.motion[2 * i + 1]) > 0.5;
        n += moving[i];
    }
    const auto [wind_warped, wind_still] = warp_error(f0, f1, moving);
    std::cout << "wind: " << n << " pixels moved over 0.5 px; error warped " << wind_warped << ", unwarped " << wind_still << "\n";
    EXPECT_GT(n, 200u) << "the wind moved too little to test";
    EXPECT_LT(wind_warped, 0.8 * wind_still) << "the motion channel does not predict the wind's next frame";
}

TEST_F(RenderTest, ManyCamerasGiveTheSingleCameraImagesByteForByte) {
    const std::string base =
        R"("seed": 9, "forest": {"trees": 8}, "image": {"width": 256, "height": 160}, "output": {"format": "tar", "channels": ["colour", "motion"]})";
    const std::string a = R"({"position": [-30, 10, -30], "target": [0, 6, 0]})",
                      b = R"({"position": [25, 14, -20], "target": [0, 8, 0], "fov_deg": 35})";
    const auto many = test::render_json("{" + base + R"(, "cameras": [)" + a + "," + b + "]}");
    ASSERT_EQ(many.frames.size(), 2u);
    ASSERT_EQ(many.views, 2u);
    const std::string single[2] = {a, b};
    for (int v = 0; v < 2; ++v) {
        const auto one = test::render_json("{" + base + R"(, "camera": )" + single[v] + "}");
        const auto& x = many.frames[std::size_t(v)];
        const auto& y = one.image();
        EXPECT_EQ(x.rgba8, y.rgba8) << "view " << v;
        EXPECT_EQ(x.rgba_half, y.rgba_half) << "view " << v;
        EXPECT_EQ(x.id, y.id) << "view " << v;
        EXPECT_EQ(std::memcmp(x.depth.data(), y.depth.data(), x.depth.size() * 4), 0) << "view " << v;
        EXPECT_EQ(x.normal_half, y.normal_half) << "view " << v;
        EXPECT_EQ(std::memcmp(x.motion.data(), y.motion.data(), x.motion.size() * 4), 0) << "view " << v;
    }
    EXPECT_NE(many.frames[0].rgba8, many.frames[1].rgba8);
}

TEST_F(RenderTest, UnoccludedPixelsAreTheTreeDrawnAlone) {
    // A low camera in a dense stand: trees hide each other.
    const std::string json = R"({"seed": 5, "forest": {"trees": 20, "density": 800}, "image": {"width": 320, "height": 200},
        "camera": {"position": [-24, 5, -24], "target": [0, 8, 0]}, "quality": {"preset": "ground_truth"}, "output": {"format": "tar"}})";
    std::vector<unsigned char> tar;
    const auto r = render_bundle_scene(json, &tar);
    const auto meta = nlohmann::json::parse(untar(tar).at("000000.json"));
    EXPECT_EQ(meta["coverage_overflow_pixels"], 0u);
    auto& e = test::env();
    const auto spec = scene::parse_scene(json);
    auto plan = frame::plan_scene(frame::profile_of(*e.renderer), e.elements, e.species, spec);
    frame::FrameParams params = plan.params;
    params.ground_truth = false;
    int hidden = 0, checked = 0;
    for (const auto& tree : meta["trees"]) {
        if (tree["pixels"].get<int>() < 30 || checked >= 4) continue;
        const double occluded = tree["occluded_fraction"].get<double>();
        EXPECT_GE(occluded, 0.0);
        EXPECT_LT(occluded, 1.0);
        hidden += occluded > 0.2;
        // The tree posed alone (same pose: wind and rest pose are the tree's own) from the same camera.
        const std::size_t t = tree["id"].get<std::size_t>() - 1;
        const scene::Forest& f = *r.forest;
        model::PoseInput in{{&f.trees[t], 1}, {&f.placements[t], 1}, {&f.rest[t], 1}, {}, spec.time};
        in.wind.direction = spec.wind.direction;
        in.wind.strength = spec.wind.strength;
        in.wind.gustiness = spec.wind.gustiness;
        in.wind.turbulence = spec.wind.turbulence;
        model::FrameInstances alone;
        alone.pose(e.elements, in);
        alone.cull(e.elements, frame::lod_view(params));
        frame::FrameStats stats;
        const auto img = e.renderer->render(alone, params, stats);
        std::uint64_t drawn = 0;
        for (auto id : img.id) drawn += (id & frame::kIdTreeMask) == 1u;
        EXPECT_NEAR(double(tree["unoccluded_pixels"].get<std::uint64_t>()), double(drawn), 0.005 * double(drawn) + 2.0)
            << "tree " << t + 1 << ": drawn alone it covers " << drawn << " pixels";
        ++checked;
    }
    EXPECT_EQ(checked, 4);
    EXPECT_GE(hidden, 1) << "no tree of the dense stand is hidden by another";
}

namespace {

// The coverage record's two modes (shaders/include/coverage.glsl, FrameResources::
// clear_coverage): a bit a tree a pixel while w × h × ⌈trees / 32⌉ × 4 bytes ≤ 64 MiB, else six
// tree ids a pixel, a fragment that finds all six taken by other trees counted in
// coverage_overflow. The mode follows the frame's tree count, so a small frame reaches slot
// mode with many trees: at 320×200, 262 words (8 384 trees) is the most the bit set holds.
constexpr std::uint32_t kCovW = 320, kCovH = 200;
constexpr std::size_t kBitModeMaxTrees = (64u << 20) / (std::size_t(kCovW) * kCovH * 4) * 32;
static_assert(kBitModeMaxTrees == 8384);

constexpr std::size_t kCutElements = 80;

struct Stand {
    std::uint32_t prototype;  // the plan's tree it is
    glm::vec3 position;
};

// The trees of `stands` (ids 1 … stands.size()) drawn in a frame of `total` trees: the others
// are not posed (no element records: nothing of them is drawn; their crowns, for the ground's
// occlusion, stand 5 km behind the camera). They only make the frame's tree count.
frame::RenderedImage render_stands(const frame::ScenePlan& plan, const std::vector<Stand>& stands, std::size_t total) {
    auto& e = test::env();
    const scene::Forest& f = *plan.forest;
    std::vector<model::TreePlacement> placements(total);
    std::vector<std::uint32_t> prototype(total, 0), posed;
    std::vector<model::TreeData> rest(total);
    for (std::size_t t = 0; t < total; ++t) {
        const Stand s = t < stands.size() ? stands[t] : Stand{0, glm::vec3(0.0f, 0.0f, -5000.0f)};
        prototype[t] = s.prototype;
        placements[t] = f.placements[s.prototype];
        placements[t].position = s.position;
        rest[t].crown = glm::vec4(s.position + glm::vec3(0.0f, 8.0f, 0.0f), 4.0f);
        rest[t].base = glm::vec4(s.position, 0.3f);
        if (t < stands.size()) posed.push_back(std::uint32_t(t));
    }
    // Each tree cut to its first elements (parents come before children: a tree still) and
    // their leaf clouds: thirteen whole beeches cost 1.1 s to draw, these a tenth of it.
    std::vector<model::Tree> trees(f.trees.begin(), f.trees.end());
    for (auto& tree : trees) {
        tree.instances.resize(std::min<std::size_t>(tree.instances.size(), kCutElements));
        std::erase_if(tree.foliage, [](const model::FoliageInstance& c) { return c.instance >= kCutElements; });
    }
    model::PoseInput in{trees, placements, f.rest, {}, plan.spec.time};
    in.prototype = prototype;
    in.partial = true;
    in.posed = posed;
    in.rest_trees = rest;
    model::FrameInstances fi;
    fi.pose(e.elements, in);
    EXPECT_EQ(fi.trees(), total);
    EXPECT_EQ(fi.posed_trees(), stands.size());
    // What is drawn is all the record sees: no shadows (their pass records nothing), no
    // tessellation (the plain meshes cover what the tessellated ones do, at less cost).
    frame::FrameParams params = plan.params;
    params.shadows.enabled = false;
    params.tessellate = false;
    fi.cull(e.elements, frame::lod_view(params));
    frame::FrameStats stats;
    auto img = e.renderer->render(fi, params, stats);
    EXPECT_EQ(img.coverage.size(), total + 1);
    return img;
}

}  // namespace

TEST_F(RenderTest, CoverageSlotsAgreeWithTheBitSetAndCountTheSeventhTreeAsOverflow) {
    auto& e = test::env();
    // Two grown trees, no wind; the camera at 320×200 looks at where the stands are put.
    const auto spec = scene::parse_scene(R"({"seed": 3, "forest": {"trees": 2, "species": [{"name": "beech", "height": [9, 10]}]},
        "wind": {"strength": 0}, "image": {"width": 320, "height": 200}, "camera": {"position": [0, 3, -7], "target": [0, 3, 0]},
        "quality": {"preset": "ground_truth"}, "output": {"format": "tar"}})");
    const auto plan = frame::plan_scene(frame::profile_of(*e.renderer), e.elements, e.species, spec);
    ASSERT_EQ(plan.params.width, kCovW);
    ASSERT_EQ(plan.params.height, kCovH);
    ASSERT_TRUE(plan.params.ground_truth);
    ASSERT_EQ(plan.forest->trees.size(), 2u);
    ASSERT_TRUE(plan.forest->prototype.empty() || plan.forest->prototype == std::vector<std::uint32_t>({0, 1}));
    // Seven copies of tree 0 in one place on the left (ids 1–7: every pixel one of them is
    // drawn on, all seven are) and six of tree 1 on the right (ids 8–13: six a pixel, exactly
    // the slots), apart on the screen.
    std::vector<Stand> stands;
    for (int k = 0; k < 7; ++k) stands.push_back({0, glm::vec3(-2.0f, 0.0f, 0.0f)});
    for (int k = 0; k < 6; ++k) stands.push_back({1, glm::vec3(2.0f, 0.0f, 0.0f)});
    const auto bits = render_stands(plan, stands, stands.size());
    const auto bits_full = render_stands(plan, stands, kBitModeMaxTrees);
    const auto slots = render_stands(plan, stands, kBitModeMaxTrees + 1);
    test::write_artifact("coverage_slots", test::to_rgba8(slots));
    const std::uint64_t a = bits.coverage[1], b = bits.coverage[8];
    std::cout << "coverage: tree 0 ×7 on " << a << " px, tree 1 ×6 on " << b << " px; slot mode lost " << slots.coverage_overflow
              << " fragments\n";
    ASSERT_GT(a, 500u);
    ASSERT_GT(b, 500u);
    for (std::size_t t = 1; t <= 13; ++t) {
        // The bit set: every copy on the same pixels, and the same at the bit set's limit.
        EXPECT_EQ(bits.coverage[t], t <= 7 ? a : b) << "tree " << t;
        EXPECT_EQ(bits_full.coverage[t], bits.coverage[t]) << "tree " << t << " with " << kBitModeMaxTrees << " trees in the frame";
    }
    EXPECT_EQ(bits.coverage_overflow, 0u);
    EXPECT_EQ(bits_full.coverage_overflow, 0u);
    for (std::size_t t = 14; t <= kBitModeMaxTrees; ++t) ASSERT_EQ(bits_full.coverage[t], 0u) << "a tree not drawn counted: " << t;
    // Slots: six trees a pixel are counted exactly; of seven, one a pixel goes uncounted and
    // each of its fragments there is counted as overflow instead.
    std::uint64_t left = 0;
    for (std::size_t t = 1; t <= 13; ++t) {
        if (t <= 7) {
            EXPECT_LE(slots.coverage[t], a) << "tree " << t;
            left += slots.coverage[t];
        } else {
            EXPECT_EQ(slots.coverage[t], b) << "tree " << t << ": six trees a pixel fit the slots";
        }
    }
    EXPECT_EQ(left, 6 * a) << "seven trees on " << a << " pixels: six counted at each";
    // The overflow counts fragments, not pixels: measured 6 398 for the 2 080 pixels lost (a
    // pixel of a tree is drawn by about three of its fragments), so the metadata's
    // coverage_overflow_pixels bounds the uncounted pixels from above.
    EXPECT_GE(slots.coverage_overflow, a) << "each pixel of the seven has a fragment that found the slots full";
    for (std::size_t t = 14; t <= kBitModeMaxTrees + 1; ++t) ASSERT_EQ(slots.coverage[t], 0u) << "a tree not drawn counted: " << t;
}
