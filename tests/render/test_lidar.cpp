// LiDAR scans checked as physics (issue: tree heights from the highest return per tree, the
// ground's share of the beam against the rendered gap fraction and the stand's LAI, stems at
// breast height against dbh, points against the image's ground truth) and as files (LAS
// bytes the same for the same request; files for the independent readers' check).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>

#include <nlohmann/json.hpp>

#include "render_support.h"
#include "sylva/frame/ground_truth.h"
#include "sylva/image/output.h"
#include "sylva/lidar/point_files.h"
#include "sylva/scene/forest_builder.h"

namespace sylva::test {
namespace {

frame::SceneResult scan_json(const std::string& json) {
    const scene::SceneSpec spec = scene::parse_scene(json);
    EXPECT_TRUE(spec.lidar.has_value());
    auto r = frame::render_scene(*env().renderer, env().elements, env().species, spec);
    EXPECT_TRUE(r.scan) << "no scan";
    EXPECT_TRUE(r.frames.empty());
    return r;
}

std::vector<model::TreeDimensions> dimensions(const frame::SceneResult& r) {
    return frame::measure_forest(*r.forest, env().elements, env().species, r.cloud_radius);
}

// A stand of 40 trees at 400 stems/ha, no wind, flown at 100 m with 160 pulses/m².
const char* kStand =
    R"({"seed": 11, "forest": {"trees": 40, "density": 400}, "wind": {"strength": 0}, "ground": {"undergrowth": {"density": 0}},
  "lidar": {"altitude_m": 100, "speed_mps": 5, "scan_angle_deg": 20, "pulse_rate_hz": 60000, "line_spacing_m": 500}})";

TEST(Lidar, HighestReturnPerTreeIsItsHeight) {
    const auto r = scan_json(kStand);
    const auto dims = dimensions(r);
    std::map<std::uint32_t, float> top;
    for (const auto& p : r.scan->points)
        if (p.tree) top[p.tree] = std::max(top.count(p.tree) ? top[p.tree] : -1e9f, p.position.y);
    int checked = 0;
    float worst = 0.0f, sum = 0.0f;
    for (std::size_t t = 0; t < r.forest->placements.size(); ++t) {
        const auto& pl = r.forest->placements[t];
        if (pl.suppressed) continue;  // under the canopy: its top may be hidden
        ASSERT_TRUE(top.count(std::uint32_t(t + 1))) << "canopy tree " << t + 1 << " has no return";
        const float err = top[std::uint32_t(t + 1)] - pl.position.y - dims[t].height_m;
        EXPECT_LT(std::abs(err), 0.5f) << "tree " << t + 1 << " (" << dims[t].height_m << " m tall)";
        worst = std::max(worst, std::abs(err));
        sum += std::abs(err);
        ++checked;
    }
    std::printf("heights: %d canopy trees, mean |error| %.3f m, worst %.3f m; %llu points of %llu pulses\n", checked, sum / float(checked),
                worst, static_cast<unsigned long long>(r.scan->points.size()), static_cast<unsigned long long>(r.scan->stats.pulses));
    EXPECT_GE(checked, 25);
}

TEST(Lidar, SameRequestSameBytes) {
    const scene::SceneSpec spec = scene::parse_scene(kStand);
    const auto a = scan_json(kStand), b = scan_json(kStand);
    const auto d = image::deliver(spec, scene::OutputFormat::Las);
    EXPECT_EQ(image::encode(d, a, spec, env().elements, env().species), image::encode(d, b, spec, env().elements, env().species));
}

// Near-nadir pulses: the share of the beam on the ground is the gap fraction the renderer's
// orthographic nadir view shows of the same forest, and their relation to the stand's LAI is
// Beer–Lambert's with a clumping index below 1.
TEST(Lidar, GroundShareIsTheGapFraction) {
    const std::string forest = R"("seed": 5, "forest": {"trees": 60, "density": 500}, "wind": {"strength": 0},
        "ground": {"undergrowth": {"density": 0}})";
    const auto r = scan_json("{" + forest + R"(, "lidar": {"altitude_m": 300, "speed_mps": 1, "scan_angle_deg": 1, "pulse_rate_hz": 200000,
        "line_spacing_m": 1, "divergence_mrad": 0, "area": {"width": 3, "depth": 3}})" +
                             "}");
    const scene::SceneSpec spec = scene::parse_scene("{" + forest + "}");
    // A 3 m square in the middle at 3 mm a pixel: the leaf texture's finest levels, as the scan
    // sees it (far off, the leaves' shader raises a blurred level's alpha to keep a shoot's
    // coverage, and a coarser view covers more).
    const float w = 1.5f;
    const auto img =
        render_json("{" + forest + R"(, "quality": {"preset": "ground_truth"}, "image": {"width": 1000, "height": 1000, "msaa": 1},
        "camera": {"projection": "orthographic", "position": [0, 200, 0], "target": [0, 0, 0], "up": [0, 0, -1], "ortho_height_m": )" +
                    std::to_string(2.0f * w) + "}}");
    const auto& f = img.image();
    std::size_t ground = 0, n = 0;
    for (std::size_t i = 0; i < f.id.size(); ++i) {
        ++n;
        ground += frame::semantic_class(f.id[i], f.depth[i]) == frame::SemanticClass::Ground;
    }
    const double image_gap = double(ground) / double(n);
    // The scan's pulses over the same square (the flight covers it, a little beyond).
    std::size_t in = 0, on_ground = 0;
    for (const auto& p : r.scan->points)
        if (p.return_number == p.returns && std::abs(p.position.x) < w && std::abs(p.position.z) < w) {
            ++in;
            on_ground += p.surface == lidar::SurfaceClass::Ground;
        }
    const double scan_gap = double(on_ground) / double(in);
    const scene::Stand stand = scene::describe_stand(spec, *r.forest, env().species);
    const double clumping = -std::log(scan_gap) / (0.5 * stand.leaf_area_index);
    std::printf("gap fraction: scan %.4f (%zu pulses), rendered nadir %.4f; stand LAI %.2f, Beer-Lambert clumping %.2f\n", scan_gap, in,
                image_gap, stand.leaf_area_index, clumping);
    EXPECT_NEAR(scan_gap, image_gap, 0.01 + 0.25 * image_gap);
    // Clumped leaves leave more gaps than leaves spread at random would (Ω < 1).
    EXPECT_GT(clumping, 0.05);
    EXPECT_LT(clumping, 1.0);
}

// Kåsa's algebraic circle fit: the centre and radius minimising Σ (|p − c|² − r²)².
bool fit_circle(const std::vector<glm::dvec2>& p, glm::dvec2& c, double& r) {
    double sx = 0, sy = 0, sxx = 0, syy = 0, sxy = 0, sxz = 0, syz = 0, sz = 0;
    for (const auto& q : p) {
        const double z = q.x * q.x + q.y * q.y;
        sx += q.x, sy += q.y, sxx += q.x * q.x, syy += q.y * q.y, sxy += q.x * q.y, sxz += q.x * z, syz += q.y * z, sz += z;
    }
    const double n = double(p.size());
    // [sxx sxy sx; sxy syy sy; sx sy n] (a b c) = (sxz syz sz), circle x² + y² = a x + b y + c.
    const glm::dmat3 m(sxx, sxy, sx, sxy, syy, sy, sx, sy, n);
    if (std::abs(glm::determinant(m)) < 1e-12) return false;
    const glm::dvec3 s = glm::inverse(m) * glm::dvec3(sxz, syz, sz);
    c = {s.x / 2, s.y / 2};
    r = std::sqrt(s.z + glm::dot(c, c));
    return true;
}

TEST(Lidar, StemsAtBreastHeightFitTheirDbh) {
    const auto r =
        scan_json(R"({"seed": 2, "forest": {"trees": 8, "density": 250}, "wind": {"strength": 0}, "ground": {"undergrowth": {"density": 0}},
        "lidar": {"scanner": "terrestrial", "positions": [[-9, 1.5, -9], [9, 1.5, -9], [0, 1.5, 9]], "horizontal_step_deg": 0.08,
                  "vertical_step_deg": 0.08, "elevation_deg": [-12, 12], "divergence_mrad": 0}})");
    const auto dims = dimensions(r);
    std::map<std::uint32_t, std::vector<glm::dvec2>> band;
    for (const auto& p : r.scan->points) {
        if (p.surface != lidar::SurfaceClass::Trunk) continue;
        const auto& pl = r.forest->placements[p.tree - 1];
        const float h = p.position.y - pl.position.y;
        if (h > 1.2f && h < 1.4f) band[p.tree].push_back({p.position.x, p.position.z});
    }
    int checked = 0;
    for (const auto& [tree, pts] : band) {
        const float dbh = dims[tree - 1].dbh_m;
        if (pts.size() < 40 || dbh <= 0.0f) continue;
        glm::dvec2 c;
        double rad = 0;
        ASSERT_TRUE(fit_circle(pts, c, rad));
        const double err = 2.0 * rad / dbh - 1.0;
        std::printf("tree %u: %zu stem points, fitted %.3f m against dbh %.3f m (%+.1f %%)\n", tree, pts.size(), 2.0 * rad, dbh,
                    100.0 * err);
        EXPECT_LT(std::abs(err), 0.10) << "tree " << tree;
        ++checked;
    }
    EXPECT_GE(checked, 5);
}

// Where the camera and a scanner at the camera see the same surface (the point's distance
// is the pixel's), the point's tree and class are the pixel's.
TEST(Lidar, PointsAgreeWithTheImageGroundTruth) {
    const std::string forest =
        R"("seed": 9, "forest": {"trees": 30, "density": 400}, "wind": {"strength": 0}, "ground": {"undergrowth": {"density": 0}})";
    const std::string eye = "[-20, 1.7, 18]";
    const auto r =
        scan_json("{" + forest + R"(, "lidar": {"scanner": "terrestrial", "positions": [)" + eye +
                  R"(], "horizontal_step_deg": 0.3, "vertical_step_deg": 0.3, "elevation_deg": [-30, 50], "divergence_mrad": 0})" + "}");
    const auto img =
        render_json("{" + forest + R"(, "quality": {"preset": "ground_truth"}, "image": {"width": 480, "height": 320, "msaa": 1},
        "camera": {"position": )" +
                    eye + R"(, "target": [0, 6, 0], "fov_deg": 60})" + "}");
    const auto& f = img.image();
    const auto& cam = img.cameras.front();
    std::size_t same = 0, compared = 0;
    for (const auto& p : r.scan->points) {
        const glm::vec4 clip = cam.proj * cam.view * glm::vec4(p.position, 1.0f);
        if (clip.w <= 0.0f) continue;
        const glm::vec2 ndc = glm::vec2(clip) / clip.w;
        if (std::abs(ndc.x) >= 1.0f || std::abs(ndc.y) >= 1.0f) continue;
        const auto x = std::uint32_t((ndc.x * 0.5f + 0.5f) * float(f.width)), y = std::uint32_t((ndc.y * 0.5f + 0.5f) * float(f.height));
        const std::size_t i = std::size_t(y) * f.width + x;
        if (std::abs(f.depth[i] - glm::distance(p.position, cam.position)) > 0.05f) continue;
        ++compared;
        const auto cls = frame::semantic_class(f.id[i], f.depth[i]);
        same += (f.id[i] & frame::kIdTreeMask) == p.tree && std::uint8_t(cls) == std::uint8_t(p.surface);
    }
    const double agree = double(same) / double(compared);
    std::printf("image ground truth: %zu points on the pixel's surface, %.2f %% with its tree and class\n", compared, 100.0 * agree);
    EXPECT_GT(compared, 5000u);
    EXPECT_GT(agree, 0.95);
}

// Files for tests/lidar/reader (the independent readers' check): a small scan as LAS and
// PLY, and the values a reader must find, from the scan itself.
TEST(Lidar, WritesFilesForTheIndependentReaders) {
    const std::string json = R"({"seed": 4, "forest": {"trees": 6, "density": 300}, "wind": {"strength": 0},
      "lidar": {"scanner": "drone", "altitude_m": 40, "speed_mps": 8, "pulse_rate_hz": 20000, "classification": "sylva"}})";
    const auto r = scan_json(json);
    const scene::SceneSpec spec = scene::parse_scene(json);
    const std::filesystem::path dir = std::filesystem::path(SYLVA_RENDER_OUT) / "lidar_reader";
    std::filesystem::create_directories(dir);
    for (const auto format : {scene::OutputFormat::Las, scene::OutputFormat::Ply}) {
        const auto bytes = image::encode(image::deliver(spec, format), r, spec, env().elements, env().species);
        std::ofstream(dir / (format == scene::OutputFormat::Las ? "scan.las" : "scan.ply"), std::ios::binary)
            .write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
    }
    nlohmann::json expect;
    expect["count"] = r.scan->points.size();
    nlohmann::json pts = nlohmann::json::array();
    std::map<int, std::size_t> classes;
    for (std::size_t i = 0; i < r.scan->points.size(); ++i) {
        const auto& p = r.scan->points[i];
        ++classes[p.classification];
        if (i >= 2000) continue;
        pts.push_back({{"x", p.position.x},
                       {"y", -p.position.z},
                       {"z", p.position.y},
                       {"intensity", p.intensity},
                       {"return_number", p.return_number},
                       {"number_of_returns", p.returns},
                       {"classification", p.classification},
                       {"gps_time", p.gps_time},
                       {"tree_id", p.tree},
                       {"species", p.species},
                       {"sylva_class", int(p.surface)}});
    }
    expect["points"] = pts;
    for (const auto& [c, n] : classes) expect["classification_counts"][std::to_string(c)] = n;
    std::ofstream(dir / "expected.json") << expect.dump();
    EXPECT_GT(classes[66], 0u) << "foliage points in Sylva's class";
    EXPECT_GT(classes[2], 0u) << "ground points";
}

}  // namespace
}  // namespace sylva::test
