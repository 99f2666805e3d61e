// Bark on rendered frames: seams across real mesh edges, the scene's bark choice.
#include <cmath>

#include <glm/gtc/packing.hpp>

#include "render_support.h"

namespace sylva {
namespace {
using test::RenderTest;

constexpr const char* kForkCloseUp = R"({"seed": 2, "forest": {"trees": 1, "species": [{"name": "oak", "height": [8, 9]}]},
    "camera": {"position": [-1.9, 1.5, -1.9], "target": [0, 1.4, 0], "fov_deg": 20},
    "wind": {"strength": 0}, "image": {"width": 640, "height": 480}, "light": {"haze": 0},
    "quality": {"tessellation": {"max_level": 4}, "foliage": "none"}})";

render::SceneResult render_with(const std::string& json, render::BarkDiagnostic d) {
    const auto spec = scene::parse_scene(json);
    return render::render_scene(*test::env().renderer, test::env().elements, test::env().species, spec, d);
}

glm::vec3 rgb(const render::RenderedImage& img, std::size_t i) {
    return {glm::unpackHalf1x16(img.rgba_half[4 * i]), glm::unpackHalf1x16(img.rgba_half[4 * i + 1]),
            glm::unpackHalf1x16(img.rgba_half[4 * i + 2])};
}

struct SeamMeasure {
    double across = 0.0, inside = 0.0;  // mean squared colour difference of neighbouring pixels
    std::size_t across_pairs = 0, inside_pairs = 0;
    double across_dir[2] = {0, 0};
    double pairs_dir[2] = {0, 0};
};

// Neighbouring pixels (right and down) on the same surface — both bark, depths within a
// few centimetres — are "across" when the quad-id frame says they lie on two quads, else
// "inside" one quad.
SeamMeasure measure(const render::RenderedImage& shaded, const render::RenderedImage& ids) {
    SeamMeasure m;
    const std::uint32_t W = shaded.width, H = shaded.height;
    for (std::uint32_t y = 0; y + 1 < H; ++y)
        for (std::uint32_t x = 0; x + 1 < W; ++x) {
            const std::size_t a = std::size_t(y) * W + x;
            for (const std::size_t b : {a + 1, a + W}) {
                if (ids.id[a] == 0 || ids.id[b] == 0) continue;
                if (std::abs(ids.depth[a] - ids.depth[b]) > 0.03f) continue;
                const glm::vec3 d = rgb(shaded, a) - rgb(shaded, b);
                const double e = double(glm::dot(d, d)) / 3.0;
                if (rgb(ids, a) != rgb(ids, b)) {
                    m.across += e;
                    ++m.across_pairs;
                    m.across_dir[b == a + 1] += e;
                    m.pairs_dir[b == a + 1]++;
                } else {
                    m.inside += e;
                    ++m.inside_pairs;
                }
            }
        }
    if (m.across_pairs) m.across /= double(m.across_pairs);
    if (m.inside_pairs) m.inside /= double(m.inside_pairs);
    return m;
}

TEST_F(RenderTest, BarkSeamsAcrossRenderedEdgesAreFarBelowRandomTiles) {
    // The oak's first fork close up (the Y crotch rotates UV frames; joins included).
    const auto ids = render_with(kForkCloseUp, render::BarkDiagnostic::QuadIds);
    // The bark texels as rendered (unlit, so shading across faceted edges does not count).
    const auto matched = render_with(kForkCloseUp, render::BarkDiagnostic::Albedo);
    const auto random = render_with(kForkCloseUp, render::BarkDiagnostic::RandomAlbedo);
    test::write_artifact("bark-seams-matched", test::to_rgba8(matched.image(), 4.0f));
    test::write_artifact("bark-seams-random", test::to_rgba8(random.image(), 4.0f));
    test::write_artifact("bark-seams-quads", test::to_rgba8(ids.image()));
    const SeamMeasure mm = measure(matched.image(), ids.image());
    const SeamMeasure mr = measure(random.image(), ids.image());
    std::printf("rendered seams: %zu pixel pairs across quad edges, %zu inside; MSE across matched %.6f, random %.6f "
                "(ratio %.3f); inside matched %.6f\n",
                mm.across_pairs, mm.inside_pairs, mm.across, mr.across, mm.across / mr.across, mm.inside);
    std::printf("vertical pairs %.0f %.6f / %.6f horizontal %.0f %.6f / %.6f\n", mm.pairs_dir[0], mm.across_dir[0] / mm.pairs_dir[0], mr.across_dir[0] / mr.pairs_dir[0],
                mm.pairs_dir[1], mm.across_dir[1] / mm.pairs_dir[1], mr.across_dir[1] / mr.pairs_dir[1]);
    ASSERT_GT(mm.across_pairs, 2000u) << "the close-up must show many quad edges";
    ASSERT_GT(mm.inside_pairs, 20000u);
    EXPECT_LE(mm.across, 0.25 * mr.across);
    // Matched seams look like the bark inside a quad, not like a visible line.
    EXPECT_LE(mm.across, 2.5 * mm.inside);
}

TEST_F(RenderTest, SceneBarkChoosesExemplarAndTiles) {
    const auto base = test::render_json(kForkCloseUp);
    auto with = [](const std::string& bark) {
        std::string j = kForkCloseUp;
        j.insert(1, "\"bark\": " + bark + ", ");
        return test::render_json(j);
    };
    const auto plated = with(R"({"exemplar": "plated"})");
    const auto big = with(R"({"tile_size": 128, "edge_colors": 3})");
    auto differ = [](const render::RenderedImage& a, const render::RenderedImage& b) {
        std::size_t n = 0;
        for (std::size_t i = 0; i < std::size_t(a.width) * a.height; ++i)
            if (glm::length(rgb(a, i) - rgb(b, i)) > 0.02f) ++n;
        return double(n) / (double(a.width) * a.height);
    };
    EXPECT_GT(differ(base.image(), plated.image()), 0.05) << "another exemplar changes the bark";
    EXPECT_GT(differ(base.image(), big.image()), 0.05) << "other tiles change the bark";
    {
        std::string j = kForkCloseUp;
        j.insert(1, R"("bark": {"exemplar": "plated"}, )");
        test::expect_matches_golden("bark-fork-plated", test::to_rgba8(test::render_golden_json(j).image()));
    }
    try {
        with(R"({"exemplar": "marble"})");
        ADD_FAILURE() << "an unknown exemplar must be refused";
    } catch (const scene::SceneError& e) {
        EXPECT_EQ(e.issues().at(0).field, "/bark/exemplar");
        EXPECT_NE(std::string(e.what()).find("furrowed"), std::string::npos) << e.what();
    }
}

}  // namespace
}  // namespace sylva
