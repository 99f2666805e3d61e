// The benchmark (bench::run, as `sylva bench` and POST /v1/benchmark run it), short: small
// counts, few frames. Its report validates against schema/benchmark.schema.json and its
// counts are consistent with the batching; the full table is a benchmark, not a test.
#include <cstdio>

#include "render_support.h"
#include "sylva/bench/benchmark.h"
#include "sylva/frame/cost.h"
#include "sylva/model/frame_instances.h"
#include "sylva/scene/json_schema.h"

using namespace sylva;
using test::RenderTest;

namespace {

bench::Report short_run(bool ablations, double budget_s = 120.0) {
    bench::Options o;
    o.counts = {1, 4};
    o.frames = 2;
    o.width = 320;
    o.height = 180;
    o.ablations = ablations;
    o.no_lod_max_trees = 4;
    o.time_budget_s = budget_s;
    // Trees of a few dozen pixels would all be drawn whole: these rows check the element
    // path's counts (tests/render/test_forest_scale.cpp checks the tree switch).
    o.quality = nlohmann::json{{"lod", {{"tree_px", 0}}}};
    return bench::run(*test::env().renderer, test::env().elements, test::env().species, o);
}

const bench::VariantResult& variant(const bench::Report& r, const std::string& name) {
    for (const auto& v : r.variants)
        if (v.variant.name == name) return v;
    throw std::runtime_error("no variant " + name);
}

}  // namespace

TEST_F(RenderTest, BenchmarkReportValidatesAndItsCountsAgree) {
    const auto report = short_run(true);
    const scene::JsonSchema schema(nlohmann::json::parse(bench::report_schema_text()));
    const auto json = bench::to_json(report);
    const auto issues = schema.validate(json);
    for (const auto& i : issues) ADD_FAILURE() << i.field << ": " << i.message;
    EXPECT_EQ(json["format"], "sylva-benchmark/1");
    EXPECT_EQ(report.device, test::env().ctx->info().name);
    EXPECT_EQ(report.width, 320u);
    ASSERT_EQ(report.variants.size(), 11u);  // default (orbit), fixed_camera, nine ablations
    const std::size_t meshes = test::env().elements.size();
    for (const auto& v : report.variants) {
        SCOPED_TRACE(v.variant.name);
        ASSERT_EQ(v.rows.size(), 2u);
        for (const auto& row : v.rows) {
            ASSERT_TRUE(row.reached);
            EXPECT_EQ(row.frames, 2u);
            EXPECT_GT(row.fps, 0.0);
            EXPECT_GT(row.elements, 0u);
            EXPECT_EQ(row.instances, row.elements);
            EXPECT_LE(row.coarse + row.culled + row.tessellated, row.instances);
            EXPECT_GE(row.frame_ms_p95, row.frame_ms_p50);
            EXPECT_GT(row.primitives, 0u);
            // Shadow casters in every variant but no_shadows.
            if (v.variant.no_shadows) EXPECT_EQ(row.shadow_casters, 0u);
            else EXPECT_GT(row.shadow_casters, 0u);
            if (v.variant.no_lod) {
                EXPECT_EQ(row.tessellated, row.instances);  // every element, tessellated
                EXPECT_EQ(row.coarse + row.culled, 0u);
            }
        }
    }
    // The default's camera orbits: every timed frame is a new view, which bakes the
    // impostors again when its orientation enters the next kBakeStepDegrees step (4°, every
    // 8th frame of the orbit): at most once in these two frames; the fixed camera bakes in
    // its first warm-up frame and never again.
    for (const auto& v : report.variants) {
        SCOPED_TRACE(v.variant.name);
        EXPECT_EQ(bench::to_json(report)["variants"][&v - &report.variants[0]]["camera"], v.variant.fixed_camera ? "fixed" : "orbit");
        for (const auto& row : v.rows) {
            if (v.variant.foliage == scene::FoliageMode::Geometry) EXPECT_EQ(row.impostor_bakes, 0u);
            else EXPECT_LE(row.impostor_bakes, v.variant.fixed_camera ? 0u : 1u) << row.trees;
        }
    }
    // Every pass of the renderer has its device time, in the order they run; the impostor
    // bake takes time exactly when a timed frame baked (never with the fixed camera).
    auto pass_ms = [](const bench::Row& row, const std::string& name) {
        for (const auto& p : row.pass_device_ms)
            if (p.name == name) return p.ms;
        return -1.0;
    };
    const std::vector<std::string> passes{"far_tree_bake", "impostor_bake", "shadow", "ground_occlusion", "forest", "tone_map", "readback"};
    for (std::size_t i = 0; i < 2; ++i) {
        const bench::Row& orbit = variant(report, "default").rows[i];
        if (orbit.device_ms < 0) continue;  // no timestamps on this device
        ASSERT_EQ(orbit.pass_device_ms.size(), passes.size());
        for (std::size_t k = 0; k < passes.size(); ++k) EXPECT_EQ(orbit.pass_device_ms[k].name, passes[k]);
        EXPECT_GT(pass_ms(orbit, "forest"), 0.0);
        EXPECT_EQ(pass_ms(orbit, "impostor_bake") > 0.0, orbit.impostor_bakes > 0) << "the bake pass takes time when it bakes";
        EXPECT_EQ(pass_ms(variant(report, "fixed_camera").rows[i], "impostor_bake"), 0.0);
    }
    // The default's image check against no-LOD ran for both counts.
    for (const auto& row : variant(report, "default").rows) EXPECT_GE(row.ssim, 0.9) << row.trees << " trees";
    // Draw calls as recorded in a row's last timed frame. Instancing: bounded by the meshes
    // (sky, ground, the clouds in one or two draws — with their baked depth, then flat — one
    // a mesh and level), whatever the count; per element: one a drawn instance plus the same
    // three or four. An orbit's frame may also bake the impostors, one draw a layer (9
    // directions and the sun's × the yaw variants) for each leaf kind in the forest (at most
    // the five of the default mix); a fixed camera's timed frames never do. The shadow and
    // ground occlusion passes' draws are counted apart.
    const std::uint64_t per_kind = (9u + 1u) * model::kFoliageYawVariants;
    const std::uint64_t bake_draws = 5 * per_kind;
    for (const auto& row : variant(report, "instanced").rows) EXPECT_LE(row.draw_calls, 4 + 3 * meshes + bake_draws) << row.trees;
    for (const auto& row : variant(report, "fixed_camera").rows) EXPECT_LE(row.draw_calls, 4 + 3 * meshes) << row.trees;
    const auto& a = variant(report, "instanced").rows;
    EXPECT_GT(a[1].elements, 3 * a[0].elements / 2);
    for (const auto& row : variant(report, "per_element").rows) {
        const std::uint64_t drawn = row.instances - row.culled;
        ASSERT_GE(row.draw_calls, drawn + 3) << row.trees;
        const std::uint64_t other = row.draw_calls - drawn - 3;  // a second cloud draw, and the bake's
        EXPECT_TRUE(other % per_kind <= 1 && other / per_kind <= 5) << row.trees << ": " << other;
    }
    // Ablation ratios and the paper's columns are printed.
    const std::string md = bench::to_markdown(report);
    EXPECT_NE(md.find("GTX 980 Ti"), std::string::npos);
    EXPECT_NE(md.find("per_element"), std::string::npos);
    EXPECT_NE(md.find("×"), std::string::npos) << md;
    const std::string svg = bench::to_svg(report);
    EXPECT_EQ(svg.rfind("<svg", 0), 0u);
    EXPECT_NE(svg.find("polyline"), std::string::npos);
    std::printf("%s", md.c_str());
}

TEST_F(RenderTest, BenchmarkRowsPastTheBudgetAreNotReachedNotInvented) {
    const auto report = short_run(false, 0.05);
    ASSERT_EQ(report.variants.size(), 3u);  // default, fixed_camera, elements_only
    const auto& rows = report.variants[0].rows;
    ASSERT_EQ(rows.size(), 2u);
    EXPECT_FALSE(rows[1].reached);
    EXPECT_EQ(rows[1].frames, 0u);
    EXPECT_EQ(rows[1].fps, 0.0);
    const auto json = bench::to_json(report);
    EXPECT_FALSE(json["variants"][0]["rows"][1].contains("fps"));
    EXPECT_TRUE(scene::JsonSchema(nlohmann::json::parse(bench::report_schema_text())).validate(json).empty());
}

// Admission by cost, the rules themselves: device memory over the budget names the image
// when render targets dominate and the trees when instances do; work over it names the
// frames of an animation.
TEST(Cost, AdmitNamesWhatToLower) {
    frame::CostBudget b;
    b.device_bytes = 1000;
    b.work_ms = 100.0;
    // The field admit() names, "" when it admits.
    auto refused_field = [&](const frame::CostEstimate& c) -> std::string {
        try {
            frame::admit(c, b, "dev");
            return "";
        } catch (const frame::OverBudget& e) {
            EXPECT_NE(std::string(e.what()).find("lower"), std::string::npos);
            return e.issues().front().field;
        }
    };
    frame::CostEstimate c;
    c.target_bytes = 900;
    c.frame_bytes = 50;
    EXPECT_EQ(refused_field(c), "");
    c.target_bytes = 2000;
    EXPECT_EQ(refused_field(c), "/image/width");
    c.target_bytes = 10;
    c.frame_bytes = 5000;
    EXPECT_EQ(refused_field(c), "/forest/trees");
    c.frame_bytes = 10;
    c.geometry_ms = 90.0;
    c.cpu_ms = 20.0;
    c.frames = 30;
    EXPECT_EQ(refused_field(c), "/output/frames");
}

// The estimate follows the frame: more trees, more primitives and frame bytes; tessellation
// multiplies the near instances' primitives.
TEST_F(RenderTest, CostEstimateGrowsWithTheScene) {
    const auto small = test::render_json(R"({"forest": {"trees": 2}, "image": {"width": 160, "height": 90}})");
    const auto big = test::render_json(R"({"forest": {"trees": 20}, "image": {"width": 160, "height": 90}})");
    EXPECT_GT(big.cost.primitives, small.cost.primitives);
    EXPECT_GT(big.cost.frame_bytes, 5 * small.cost.frame_bytes);
    // The frame's pixels and every shadow cascade's texels (the device default: 2 × 1024²).
    EXPECT_EQ(small.cost.pixels, 160u * 90u + 2u * 1024u * 1024u);
    EXPECT_GT(small.cost.work_ms(), 0.0);
}
