// Forest scale (tree-level detail, model/far_trees.h): 10 000 and 100 000 trees render, every
// tree counted and carrying its id; across the switch band a tree dissolves from its elements
// into its impostor without a jump larger than the dolly's own; trees drawn whole hide each
// other and meet the ground by their baked depth, cast shadows and carry their id and class;
// and many cameras over a forest of representatives give the single-camera images.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <set>

#include <glm/gtc/matrix_transform.hpp>

#include "render_support.h"
#include "sylva/frame/cost.h"
#include "sylva/frame/ground_truth.h"
#include "sylva/model/far_trees.h"
#include "sylva/scene/forest_cache.h"

using namespace sylva;
using test::RenderTest;

namespace {

// A few trees of one species, each one of its representatives (so drawn by its elements it
// is the tree its impostor shows), posed and drawn through the renderer directly.
struct FarStand {
    std::vector<model::Tree> trees;
    std::vector<model::RestPose> rest;
    std::vector<model::TreePlacement> placements;
    std::vector<std::uint32_t> prototype, representative, posed;
    std::vector<model::TreeData> rest_trees;
    model::FrameInstances frame;

    FarStand(int species, const std::vector<glm::vec3>& positions, float height) {
        auto& e = test::env();
        for (std::size_t i = 0; i < positions.size(); ++i) {
            model::TreePlacement p;
            p.position = positions[i];
            p.yaw = 0.4f + 1.3f * float(i);
            p.height_m = height;
            p.species = species;
            p.seed = 1000 + i;
            const std::uint32_t k = model::representative_of(p.seed);
            auto r = model::grow_representative(e.elements, e.species.species()[std::size_t(species)], species, k);
            trees.push_back(std::move(r.tree));
            rest.push_back(std::move(r.rest));
            model::size_tree(p, trees.back());
            placements.push_back(p);
            prototype.push_back(static_cast<std::uint32_t>(i));
            representative.push_back(k);
        }
        model::FrameInstances at_rest;
        at_rest.pose(e.elements, input());
        rest_trees = at_rest.tree_data();
    }
    model::PoseInput input() const {
        model::PoseInput in{};
        in.trees = trees;
        in.placements = placements;
        in.rest = rest;
        in.prototype = prototype;
        in.representative = representative;
        in.rest_trees = rest_trees;
        in.tree_lod = true;
        in.partial = !posed.empty() || posed_nothing;
        in.posed = posed;
        return in;
    }
    bool posed_nothing = false;
    // Posed for `p`'s view (only the trees it draws by their elements), switched, culled, drawn.
    frame::RenderedImage render(const frame::FrameParams& p) {
        auto& e = test::env();
        const model::LodView lv = frame::lod_view(p);
        model::element_trees(rest_trees, placements, {&lv, 1}, posed);
        posed_nothing = posed.empty();
        const model::PoseInput in = input();
        frame.pose(e.elements, in);
        frame.select_trees(in, lv);
        frame.cull(e.elements, lv);
        frame::FrameStats stats;
        return e.renderer->render(frame, p, stats);
    }
};

int species_index(const char* name) { return test::env().species.find(name); }

frame::FrameParams params_for(std::uint32_t w, std::uint32_t h, const glm::vec3& eye, const glm::vec3& target, float tree_px,
                              float band = 0.25f) {
    const auto spec = scene::parse_scene(R"({"image": {"width": )" + std::to_string(w) + R"(, "height": )" + std::to_string(h) +
                                         R"(}, "output": {"format": "exr"}, "light": {"sun_direction": [0.6, 0.55, 0.3]}})");
    frame::FrameParams p = frame::frame_params(*test::env().renderer, spec, frame::read_everything(spec));
    scene::SceneSpec cam = spec;
    cam.camera.automatic = false;
    cam.camera.position = eye;
    cam.camera.target = target;
    p.camera = scene::resolve_camera(cam, glm::vec3(0.0f), glm::vec3(1.0f));
    p.lod.tree_px = tree_px;
    p.lod.tree_band = band;
    return p;
}

double luma(const std::uint8_t* px) { return 0.2126 * px[0] + 0.7152 * px[1] + 0.0722 * px[2]; }

frame::SceneResult render_cached(const std::string& json, scene::ForestCache& cache) {
    auto& e = test::env();
    return frame::render_plan(*e.renderer, e.elements,
                              frame::plan_scene(frame::profile_of(*e.renderer), e.elements, e.species, scene::parse_scene(json),
                                                frame::PlanOptions{{}, nullptr, 0, &cache}));
}

// Two renders of the same view compared over the trees' pixels (a pixel where either has a
// tree): the mean 8-bit sRGB colour of each one's tree pixels, and the mean SSIM of the
// luma over 8×8 windows (stride 4) that are mostly tree in the reference `b`.
struct TreeLook {
    double mean_a[3] = {0, 0, 0}, mean_b[3] = {0, 0, 0};
    double ssim = 0.0;
    std::size_t windows = 0, px_a = 0, px_b = 0;
};
TreeLook compare_trees(const frame::RenderedImage& a, const frame::RenderedImage& b) {
    TreeLook t;
    const auto ca = test::to_rgba8(a), cb = test::to_rgba8(b);
    const std::uint32_t w = a.width, h = a.height;
    std::vector<double> la(std::size_t(w) * h), lb(la.size());
    for (std::size_t k = 0; k < la.size(); ++k) {
        la[k] = luma(&ca.pixels[4 * k]);
        lb[k] = luma(&cb.pixels[4 * k]);
        const bool ta = (a.id[k] & model::kTreeIndexMask) != 0, tb = (b.id[k] & model::kTreeIndexMask) != 0;
        for (int c = 0; c < 3; ++c) {
            if (ta) t.mean_a[c] += ca.pixels[4 * k + c];
            if (tb) t.mean_b[c] += cb.pixels[4 * k + c];
        }
        t.px_a += ta;
        t.px_b += tb;
    }
    for (int c = 0; c < 3; ++c) {
        t.mean_a[c] /= double(std::max<std::size_t>(t.px_a, 1));
        t.mean_b[c] /= double(std::max<std::size_t>(t.px_b, 1));
    }
    const double c1 = (0.01 * 255) * (0.01 * 255), c2 = (0.03 * 255) * (0.03 * 255);
    double sum = 0.0;
    for (std::uint32_t y0 = 0; y0 + 8 <= h; y0 += 4)
        for (std::uint32_t x0 = 0; x0 + 8 <= w; x0 += 4) {
            double ma = 0, mb = 0, va = 0, vb = 0, cov = 0;
            int trees = 0;
            for (std::uint32_t y = y0; y < y0 + 8; ++y)
                for (std::uint32_t x = x0; x < x0 + 8; ++x) {
                    const std::size_t k = std::size_t(y) * w + x;
                    trees += (b.id[k] & model::kTreeIndexMask) != 0;
                    ma += la[k];
                    mb += lb[k];
                }
            if (trees < 32) continue;
            ma /= 64.0;
            mb /= 64.0;
            for (std::uint32_t y = y0; y < y0 + 8; ++y)
                for (std::uint32_t x = x0; x < x0 + 8; ++x) {
                    const std::size_t k = std::size_t(y) * w + x;
                    va += (la[k] - ma) * (la[k] - ma) / 63.0;
                    vb += (lb[k] - mb) * (lb[k] - mb) / 63.0;
                    cov += (la[k] - ma) * (lb[k] - mb) / 63.0;
                }
            sum += (2 * ma * mb + c1) * (2 * cov + c2) / ((ma * ma + mb * mb + c1) * (va + vb + c2));
            ++t.windows;
        }
    t.ssim = t.windows ? sum / double(t.windows) : 0.0;
    return t;
}

// The lower half of an 8-bit sRGB frame: its mean luma (Rec. 709 weights on the encoded
// values, 0..1) and mean HSV saturation.
std::pair<double, double> lower_half_luminance_and_saturation(const test::Rgba8& img) {
    double luma = 0.0, saturation = 0.0;
    std::size_t n = 0;
    for (std::uint32_t y = img.height / 2; y < img.height; ++y)
        for (std::uint32_t x = 0; x < img.width; ++x) {
            const std::uint8_t* p = img.at(x, y);
            const double r = p[0] / 255.0, g = p[1] / 255.0, b = p[2] / 255.0;
            luma += 0.2126 * r + 0.7152 * g + 0.0722 * b;
            const double hi = std::max({r, g, b}), lo = std::min({r, g, b});
            saturation += hi > 0.0 ? (hi - lo) / hi : 0.0;
            ++n;
        }
    return {luma / double(n), saturation / double(n)};
}

}  // namespace

TEST_F(RenderTest, TenAndAHundredThousandTreesRenderEachCountedWithItsId) {
    scene::ForestCache cache;  // the 100 000-tree forest grown once for its three views
    for (const std::uint32_t n : {10000u, 100000u}) {
        SCOPED_TRACE(std::to_string(n) + " trees");
        // A camera 120 m above the forest's south-west corner, looking across it.
        const float side = 1.6f * 3.0f * std::sqrt(float(n)), half = 0.5f * side;
        char json[640];
        std::snprintf(
            json, sizeof json,
            R"({"seed": 2, "forest": {"trees": %u, "area": {"width": %.1f, "depth": %.1f}}, "image": {"width": 320, "height": 180},
                          "camera": {"position": [%.1f, 120, %.1f], "target": [0, 0, 0], "far": %.1f},
                          "output": {"format": "exr", "channels": ["colour", "id"]}})",
            n, side, side, -half - 10.0f, -half - 10.0f, 3.0f * half + 200.0f);
        const auto r = render_cached(json, cache);
        EXPECT_EQ(r.trees, n);
        // The element count reported is every planted tree's elements (each the tree it is
        // drawn as: its representative), summed here from the forest's own trees.
        ASSERT_TRUE(r.forest);
        ASSERT_EQ(r.forest->placements.size(), std::size_t(n));
        std::uint64_t elements = 0;
        std::size_t fewest = SIZE_MAX;
        for (std::size_t t = 0; t < r.forest->placements.size(); ++t) {
            elements += r.forest->tree_at(t).instances.size();
            fewest = std::min(fewest, r.forest->tree_at(t).instances.size());
        }
        EXPECT_EQ(r.elements, elements);
        EXPECT_GE(fewest, 20u) << "every tree is grown, not a trunk alone";
        // Nearly every tree is in the view, drawn whole; few by their elements.
        EXPECT_GT(r.stats.far_trees, n * 7 / 10);
        EXPECT_LT(r.stats.posed_trees, n / 20);
        const auto& img = r.image();
        ASSERT_EQ(img.id.size(), std::size_t(img.width) * img.height);
        std::set<std::uint32_t> ids;
        std::size_t tree_px = 0, foliage_px = 0, far_half = 0;
        for (const std::uint32_t id : img.id) {
            const std::uint32_t t = id & model::kTreeIndexMask;
            if (!t) continue;
            ++tree_px;
            foliage_px += (id & frame::kIdFoliageBit) != 0;
            ids.insert(t);
            EXPECT_LE(t, n);
            far_half += t > n / 2;
        }
        // Trees from the whole planting (ids are in planting order, not by distance), and
        // a frame that is mostly forest.
        EXPECT_GT(ids.size(), 800u);
        EXPECT_GT(far_half, tree_px / 4);
        EXPECT_GT(tree_px, img.id.size() / 4);
        EXPECT_GT(foliage_px, tree_px / 2);
        const test::Rgba8 shown = test::to_rgba8(img);
        test::write_artifact("forest-scale-" + std::to_string(n), shown);
        // Not a milky veil: a sunlit canopy seen from above in clear air is dark and green
        // (forest albedo is about a tenth). With the old haze (0.0015 per metre: a visibility
        // of 2.6 km) the lower half measured luminance 0.75 and saturation 0.10.
        const auto [luminance, saturation] = lower_half_luminance_and_saturation(shown);
        EXPECT_LT(luminance, 0.6) << "a bright veil over the canopy";
        EXPECT_GT(saturation, 0.3) << "a grey veil over the canopy";
        if (n == 10000u) {
            // The automatic camera's view of the same stand (from the south-west, 15° up).
            char automatic[256];
            std::snprintf(
                automatic, sizeof automatic,
                R"({"seed": 2, "forest": {"trees": %u, "area": {"width": %.1f, "depth": %.1f}}, "image": {"width": 320, "height": 180}})",
                n, side, side);
            const test::Rgba8 framed = test::to_rgba8(render_cached(automatic, cache).image());
            test::write_artifact("forest-scale-10000-automatic", framed);
            const auto [l, sat] = lower_half_luminance_and_saturation(framed);
            EXPECT_LT(l, 0.6) << "a bright veil over the stand";
            EXPECT_GT(sat, 0.3) << "a grey veil over the stand";
        }
        if (n != 100000u) continue;
        // The far trees look like the same trees drawn by their elements: the forest's west
        // edge seen from 250 m outside it, the far plane 35 m into it (nothing nearer in the
        // view, so every tree in it is drawn whole), then with the switch lowered to 0.01 px
        // so every tree in the view is drawn by its elements. No haze: a black or wrongly lit
        // impostor is not hidden by it.
        char patch[640];
        std::snprintf(patch, sizeof patch,
                      R"({"seed": 2, "forest": {"trees": %u, "area": {"width": %.1f, "depth": %.1f}}, "image": {"width": 160, "height": 96},
                          "camera": {"position": [%.1f, 14, 0], "target": [%.1f, 14, 0], "fov_deg": 10, "far": 285}, "light": {"haze": 0},
                          "output": {"format": "exr", "channels": ["colour", "id"]}, "quality": {"lod": {"tree_px": %s}}})",
                      n, side, side, -half - 250.0f, -half, "%s");
        auto patch_json = [&](const char* switch_px) {
            std::string j = patch;
            j.replace(j.find("%s"), 2, switch_px);
            return j;
        };
        const auto whole = render_cached(patch_json("256"), cache);
        const auto by_elements = render_cached(patch_json("0.01"), cache);
        EXPECT_EQ(whole.stats.posed_trees, 0u) << "every tree of the patch drawn whole";
        EXPECT_GT(whole.stats.far_trees, 50u);
        EXPECT_EQ(by_elements.stats.far_trees, 0u) << "every tree of the patch drawn by its elements";
        EXPECT_GT(by_elements.stats.posed_trees, 50u);
        test::write_artifact("forest-scale-patch-whole", test::to_rgba8(whole.image()));
        test::write_artifact("forest-scale-patch-elements", test::to_rgba8(by_elements.image()));
        const TreeLook look = compare_trees(whole.image(), by_elements.image());
        // The control: the same impostors against the by-elements picture mirrored left to
        // right (the same forest's colours and coverage, other trees in each place).
        frame::RenderedImage mirrored = by_elements.image();
        {
            const auto& src = by_elements.image();
            const std::uint32_t w = src.width;
            for (std::uint32_t y = 0; y < src.height; ++y)
                for (std::uint32_t x = 0; x < w; ++x) {
                    const std::size_t to = std::size_t(y) * w + x, from = std::size_t(y) * w + (w - 1 - x);
                    mirrored.id[to] = src.id[from];
                    for (int c = 0; c < 4; ++c) mirrored.rgba_half[4 * to + c] = src.rgba_half[4 * from + c];
                }
        }
        const double control = compare_trees(whole.image(), mirrored).ssim;
        std::printf(
            "patch of the 100 000: %zu tree px whole, %zu by elements; mean sRGB whole (%.1f, %.1f, %.1f), by elements (%.1f, %.1f, %.1f); "
            "SSIM of luma %.3f over %zu windows (against the mirrored picture %.3f)\n",
            look.px_a, look.px_b, look.mean_a[0], look.mean_a[1], look.mean_a[2], look.mean_b[0], look.mean_b[1], look.mean_b[2], look.ssim,
            look.windows, control);
        ASSERT_GT(look.px_b, std::size_t(whole.image().width) * whole.image().height / 4) << "the view is mostly trees";
        EXPECT_NEAR(double(look.px_a), double(look.px_b), 0.15 * double(look.px_b)) << "as many tree pixels whole as by elements";
        // Measured (lavapipe): whole (57.7, 88.2, 33.9) against (44.5, 69.9, 26.2) by elements,
        // the impostors ~1.3× brighter (their foliage lit as a volume about the crown, not leaf
        // by leaf); the bound allows 1.45× and catches black, unlit or wrongly coloured ones.
        for (int c = 0; c < 3; ++c)
            EXPECT_NEAR(look.mean_a[c], look.mean_b[c], 0.45 * look.mean_b[c] + 3.0) << "channel " << c << " of the trees' mean colour";
        EXPECT_GT(look.mean_a[1], look.mean_a[0]) << "the far crowns are green";
        EXPECT_GT(look.mean_b[1], 30.0) << "the reference itself is lit";
        // SSIM measured 0.317 against the same trees, 0.013 against the mirrored picture.
        ASSERT_GT(look.windows, 200u);
        EXPECT_GT(look.ssim, 0.25) << "the impostors show the trees' own structure";
        EXPECT_GT(look.ssim, control + 0.08) << "closer to their own trees than to other trees";
    }
}

TEST_F(RenderTest, TheTreeSwitchDissolvesWithoutAJumpBeyondTheDollysOwn) {
    // One spruce, 18 m, the camera dollying back from 24 m to 80 m: its height on screen falls
    // from about 150 px to 45, across the switch at 90 px (band 68 to 112 px).
    FarStand stand(species_index("spruce"), {glm::vec3(0.0f)}, 18.0f);
    const int steps = 40;
    auto run = [&](float tree_px, float band, std::vector<double>& jumps, std::vector<double>* whole) {
        std::vector<std::uint8_t> prev;
        std::vector<std::uint32_t> prev_id;
        for (int i = 0; i < steps; ++i) {
            const float d = 24.0f * std::pow(80.0f / 24.0f, float(i) / float(steps - 1));
            const auto p = params_for(256, 192, glm::vec3(0.0f, 9.0f, -d), glm::vec3(0.0f, 9.0f, 0.0f), tree_px, band);
            const auto img = stand.render(p);
            const auto rgb = test::to_rgba8(img).pixels;
            if (whole) whole->push_back(stand.frame.far_trees().empty() ? 0.0 : double(stand.frame.far_trees()[0].size.y));
            if (!prev.empty()) {
                double sum = 0.0;
                std::size_t n = 0;
                for (std::size_t k = 0; k < img.id.size(); ++k) {
                    if (!(img.id[k] & model::kTreeIndexMask) && !(prev_id[k] & model::kTreeIndexMask)) continue;
                    for (int c = 0; c < 3; ++c) sum += std::abs(int(rgb[4 * k + c]) - int(prev[4 * k + c]));
                    n += 3;
                }
                jumps.push_back(n ? sum / double(n) : 0.0);
            }
            prev = rgb;
            prev_id = img.id;
        }
    };
    std::vector<double> banded, elements, hard, fade;
    run(90.0f, 0.25f, banded, &fade);
    run(0.0f, 0.25f, elements, nullptr);
    run(90.0f, 0.0f, hard, nullptr);
    // The dolly passed through the band: elements at first, whole at the end, both between.
    ASSERT_EQ(fade.front(), 0.0);
    ASSERT_EQ(fade.back(), 1.0);
    EXPECT_GT(std::count_if(fade.begin(), fade.end(), [](double f) { return f > 0.0 && f < 1.0; }), 5);
    const double worst_banded = *std::max_element(banded.begin(), banded.end());
    const double worst_elements = *std::max_element(elements.begin(), elements.end());
    const double worst_hard = *std::max_element(hard.begin(), hard.end());
    std::printf(
        "largest step change of the tree's pixels (mean |Δ| of 8-bit channels): elements only %.2f, switch with band %.2f, hard switch "
        "%.2f\n",
        worst_elements, worst_banded, worst_hard);
    // The statistic: the largest frame-to-frame change of the tree's pixels along the dolly.
    // With the band it stays within 1.5× of the element-drawn tree's own; a hard switch is
    // what it catches (it jumps further than the banded switch does).
    EXPECT_LE(worst_banded, 1.5 * worst_elements);
    EXPECT_GT(worst_hard, worst_banded);
}

TEST_F(RenderTest, TreesDrawnWholeHideEachOtherMeetTheGroundCastShadowsAndCarryTheirIds) {
    const int oak = species_index("oak");
    // Tree 1 in front, tree 2 behind it and to the side, seen from 40 m; the sun from the
    // east-south-east throws their shadows across the ground to the west.
    const glm::vec3 eye(0.0f, 6.0f, -40.0f), target(0.0f, 7.0f, 0.0f);
    FarStand two(oak, {glm::vec3(0.0f), glm::vec3(4.0f, 0.0f, 14.0f)}, 16.0f);
    FarStand one(oak, {glm::vec3(0.0f)}, 16.0f);
    FarStand none(oak, {glm::vec3(0.0f, 0.0f, 900.0f)}, 16.0f);  // out of the view: bare ground
    const auto whole = params_for(320, 240, eye, target, 4096.0f);
    auto elements = whole;
    elements.lod.tree_px = 0.0f;
    const auto a = two.render(whole), b = one.render(whole), g = none.render(whole);
    ASSERT_FALSE(two.frame.far_trees().empty());
    EXPECT_EQ(two.frame.posed_trees(), 0u);
    const auto e = one.render(elements);
    test::write_artifact("forest-scale-whole-trees", test::to_rgba8(a));
    test::write_artifact("forest-scale-one-whole", test::to_rgba8(b));
    test::write_artifact("forest-scale-one-by-elements", test::to_rgba8(e));
    std::size_t front = 0, front_kept = 0, behind = 0, foliage = 0, trunk = 0;
    for (std::size_t k = 0; k < a.id.size(); ++k) {
        const std::uint32_t t = a.id[k] & model::kTreeIndexMask;
        foliage += t && (a.id[k] & frame::kIdFoliageBit);
        trunk += t && (a.id[k] & frame::kIdTrunkBit);
        behind += t == 2;
        if ((b.id[k] & model::kTreeIndexMask) == 1) {
            ++front;
            front_kept += t == 1;
        }
    }
    EXPECT_GT(foliage, 500u);
    EXPECT_GT(trunk, 20u);
    EXPECT_GT(behind, 200u);
    // The nearer tree hides the one behind where they overlap (depth, not drawing order).
    EXPECT_GE(double(front_kept), 0.98 * double(front));
    // Its depth is the geometry's: against the tree drawn by its elements, over the pixels
    // both cover, the median distance differs by under a metre.
    std::vector<float> diff;
    for (std::size_t k = 0; k < b.id.size(); ++k)
        if ((b.id[k] & model::kTreeIndexMask) == 1 && (e.id[k] & model::kTreeIndexMask) == 1)
            diff.push_back(std::abs(b.depth[k] - e.depth[k]));
    ASSERT_GT(diff.size(), 500u);
    std::nth_element(diff.begin(), diff.begin() + std::ptrdiff_t(diff.size() / 2), diff.end());
    EXPECT_LT(diff[diff.size() / 2], 1.0f);
    // The trunk meets the ground: below the tree's lowest pixel in each of the trunk's columns,
    // the ground is as far as the tree's base (no gap, no floating).
    int checked = 0, base_row = -1;
    std::vector<int> lowest_in(b.width, -1);
    for (std::uint32_t x = 0; x < b.width; ++x)
        for (std::uint32_t y = 0; y < b.height; ++y)
            if ((b.id[std::size_t(y) * b.width + x] & frame::kIdTrunkBit)) lowest_in[x] = int(y), base_row = std::max(base_row, int(y));
    for (std::uint32_t x = 0; x < b.width; ++x) {
        const int lowest = lowest_in[x];
        if (lowest < base_row - 1 || lowest + 2 >= int(b.height)) continue;  // the trunk's foot only
        const float tree_d = b.depth[std::size_t(lowest) * b.width + x];
        const float ground_d = b.depth[std::size_t(lowest + 2) * b.width + x];
        if ((b.id[std::size_t(lowest + 2) * b.width + x] & model::kTreeIndexMask) != 0) continue;
        EXPECT_NEAR(tree_d, ground_d, 1.5f) << "column " << x;
        ++checked;
    }
    EXPECT_GT(checked, 0);
    // Its shadow, on its own: ground pixels darker by a fifth with the tree than the bare
    // ground (whose light neither term changes: nothing casts or occludes there), with
    // shadows alone (occlusion off); the occlusion alone (shadows off) and neither term
    // cannot make that count (the shadow check is not met by the ground's occlusion).
    const auto cg = test::to_rgba8(g);
    auto shaded = [&](const frame::FrameParams& p, const char* artifact, double darker = 0.8) {
        const auto img = one.render(p);
        const auto c = test::to_rgba8(img);
        test::write_artifact(artifact, c);
        std::size_t n = 0;
        for (std::size_t k = 0; k < img.id.size(); ++k)
            if (!(img.id[k] & model::kTreeIndexMask) && luma(&c.pixels[4 * k]) < darker * luma(&cg.pixels[4 * k])) ++n;
        return n;
    };
    auto shadow_only = whole, occlusion_only = whole, neither = whole;
    shadow_only.ambient_occlusion = false;
    occlusion_only.shadows.enabled = false;
    neither.ambient_occlusion = false;
    neither.shadows.enabled = false;
    const std::size_t by_shadow = shaded(shadow_only, "forest-scale-one-whole-shadow-only"),
                      by_occlusion = shaded(occlusion_only, "forest-scale-one-whole-occlusion-only"),

                      by_neither = shaded(neither, "forest-scale-one-whole-unlit-terms");
    std::printf("ground pixels darker by a fifth with the whole tree: shadows alone %zu, occlusion alone %zu, neither %zu\n", by_shadow,
                by_occlusion, by_neither);
    EXPECT_GT(by_shadow, 300u) << "the tree drawn whole casts its shadow";
    // The occlusion alone darkens no ground pixel by a fifth (measured 0; 5 by 3 %): the
    // shadow count above is the shadow's, not the occlusion's.
    EXPECT_LT(by_occlusion, 300u);
    EXPECT_LE(by_neither, 5u) << "with neither term the tree does not darken the ground";
}

TEST_F(RenderTest, ManyCamerasOverAForestOfRepresentativesGiveTheSingleCameraImages) {
    const std::string base =
        R"("seed": 4, "forest": {"trees": 700}, "image": {"width": 200, "height": 120}, "output": {"format": "exr", "channels": ["colour", "id"]})";
    const std::string a = R"({"position": [-60, 12, -60], "target": [0, 6, 0]})",
                      b = R"({"position": [50, 30, -30], "target": [0, 4, 0], "fov_deg": 40})";
    const auto many = test::render_json("{" + base + R"(, "cameras": [)" + a + "," + b + "]}");
    ASSERT_EQ(many.frames.size(), 2u);
    const std::string single[2] = {a, b};
    for (int v = 0; v < 2; ++v) {
        const auto one = test::render_json("{" + base + R"(, "camera": )" + single[v] + "}");
        EXPECT_GT(one.stats.far_trees, 0u);
        EXPECT_EQ(many.frames[std::size_t(v)].rgba8, one.image().rgba8) << "view " << v;
        EXPECT_EQ(many.frames[std::size_t(v)].id, one.image().id) << "view " << v;
    }
}

TEST_F(RenderTest, AHundredThousandTreesAreAdmittedOrRefusedByTheirEstimate) {
    auto& e = test::env();
    auto spec = scene::parse_scene(R"({"seed": 2, "forest": {"trees": 100000, "area": {"width": 1518, "depth": 1518}},
        "image": {"width": 1280, "height": 720}, "camera": {"position": [-770, 120, -770], "target": [0, 0, 0], "far": 2500}})");
    const frame::DeviceProfile device = frame::profile_of(*e.renderer);
    const frame::CostBudget budget = frame::default_budget(device.caps, 60.0);
    // Admitted: its estimate (trees drawn whole and their bakes counted) fits, and only the
    // few trees near the camera were posed.
    const auto plan = frame::plan_scene(device, e.elements, e.species, spec, frame::PlanOptions{{}, &budget});
    EXPECT_LT(plan.posed.size(), 1000u);
    EXPECT_GT(plan.first_frame.far_trees().size(), 80000u);
    EXPECT_GT(plan.cost.frame_bytes, plan.first_frame.far_trees().size() * sizeof(model::FarTreeData));
    EXPECT_LT(plan.cost.device_bytes(), budget.device_bytes);
    // Refused by the estimate, before anything is drawn, when the budget is smaller.
    frame::CostBudget tight = budget;
    tight.device_bytes = plan.cost.device_bytes() / 2;
    EXPECT_THROW(frame::plan_scene(device, e.elements, e.species, spec, frame::PlanOptions{{}, &tight}), frame::OverBudget);
    // Every tree by its elements would not fit a frame: refused before posing, naming the fix.
    spec.lod.tree_px = 0.0f;
    try {
        frame::plan_scene(device, e.elements, e.species, spec);
        ADD_FAILURE() << "100 000 trees by their elements were planned";
    } catch (const scene::SceneError& err) {
        EXPECT_NE(std::string(err.what()).find("tree_px"), std::string::npos) << err.what();
    }
}
