// What the renderer draws: golden images, and content checks that catch a black, empty or
// wrong frame.
#include <cmath>
#include <set>

#include "render_support.h"
#include "sylva/frame/ground_truth.h"
#include "sylva/image/encode.h"

using namespace sylva;
using test::RenderTest;

namespace {
const char* kSmall = R"({"seed": 1, "forest": {"trees": 12}, "image": {"width": 320, "height": 180}})";

bool is_sky(const frame::RenderedImage& img, std::size_t i) { return img.id[i] == 0 && std::isinf(img.depth[i]); }
}  // namespace

TEST_F(RenderTest, DefaultForestMatchesGolden) {
    const auto r = test::render_golden_json(kSmall);
    test::expect_matches_golden("forest-320x180", test::to_rgba8(r.image()));
}

TEST_F(RenderTest, MsaaForestMatchesGolden) {
    const auto r = test::render_golden_json(
        R"({"seed": 4, "forest": {"trees": 30, "species": [{"name": "spruce", "height": [13, 14]}, {"name": "birch", "height": [11, 12]}]},
            "image": {"width": 320, "height": 180, "msaa": 4}})");
    EXPECT_FALSE(r.image().has_aux);
    test::expect_matches_golden("forest-msaa-320x180", test::to_rgba8(r.image()));
}

TEST_F(RenderTest, FrameShowsTreesSkyAndGround) {
    const auto r = test::render_json(kSmall);
    const auto& img = r.image();
    ASSERT_TRUE(img.has_aux);
    const auto rgb = test::to_rgba8(img);
    const std::uint32_t w = img.width, h = img.height;
    // Trees where the camera looks: the middle third of the frame holds tree pixels, and
    // every tree pixel carries a valid tree id.
    std::size_t tree_px = 0, centre_tree_px = 0;
    std::set<std::uint32_t> ids;
    for (std::uint32_t y = 0; y < h; ++y)
        for (std::uint32_t x = 0; x < w; ++x) {
            const std::size_t i = std::size_t(y) * w + x;
            if (img.id[i] == 0) continue;
            ++tree_px;
            ids.insert(img.id[i] & 0x7fffffu);  // bit 31 marks leaves, bit 30 the trunk
            EXPECT_LE(img.id[i] & 0x7fffffu, 12u);
            if (x > w / 3 && x < 2 * w / 3 && y > h / 4 && y < 3 * h / 4) ++centre_tree_px;
        }
    EXPECT_GT(tree_px, w * h / 100) << "trees cover under 1 % of the frame";
    EXPECT_GT(centre_tree_px, 0u);
    EXPECT_GE(ids.size(), 8u) << "most of the 12 trees are visible";
    // Sky at the top: blue over red, nothing hit. Ground at the bottom: finite depth,
    // green over blue.
    for (std::uint32_t x = 0; x < w; x += 16) {
        const std::size_t top = x;
        EXPECT_TRUE(is_sky(img, top)) << x;
        EXPECT_GT(rgb.at(x, 0)[2], rgb.at(x, 0)[0]) << x;
        const std::size_t bottom = std::size_t(h - 1) * w + x;
        EXPECT_FALSE(std::isinf(img.depth[bottom])) << x;
        EXPECT_GT(rgb.at(x, h - 1)[1], rgb.at(x, h - 1)[2]) << x;
    }
    // Not black, not flat: real contrast between the darkest and brightest pixels.
    int lo = 255, hi = 0;
    for (std::size_t i = 0; i < rgb.pixels.size(); i += 4) {
        const int l = (rgb.pixels[i] + rgb.pixels[i + 1] + rgb.pixels[i + 2]) / 3;
        lo = std::min(lo, l);
        hi = std::max(hi, l);
    }
    EXPECT_GT(hi - lo, 100);
    EXPECT_GT(hi, 120);
}

TEST_F(RenderTest, TreePixelsLookLikeBark) {
    // Tree pixels differ from the ground around them: darker or lighter, not green; and they
    // are lit (a black or unlit frame has r equal to g everywhere and must not pass).
    const auto r = test::render_json(
        R"({"seed": 2, "forest": {"trees": 6, "species": [{"name": "oak", "height": [8, 9]}]}, "image": {"width": 320, "height": 180}})");
    const auto rgb = test::to_rgba8(r.image());
    test::write_artifact("oak-bark-pixels", rgb);
    double tree[3] = {0, 0, 0}, ground[3] = {0, 0, 0};
    std::size_t n = 0, m = 0, redder = 0;
    for (std::size_t i = 0; i < r.image().id.size(); ++i) {
        const std::uint8_t* px = &rgb.pixels[4 * i];
        if ((r.image().id[i] & frame::kIdTreeMask) && !(r.image().id[i] & frame::kIdFoliageBit)) {  // wood, not leaves
            for (int c = 0; c < 3; ++c) tree[c] += px[c];
            redder += px[0] > px[1];
            ++n;
        } else if (!r.image().id[i] && std::isfinite(r.image().depth[i])) {
            for (int c = 0; c < 3; ++c) ground[c] += px[c];
            ++m;
        }
    }
    ASSERT_GT(n, 100u);
    ASSERT_GT(m, 1000u);
    for (int c = 0; c < 3; ++c) tree[c] /= double(n), ground[c] /= double(m);
    const double distance = std::sqrt((tree[0] - ground[0]) * (tree[0] - ground[0]) + (tree[1] - ground[1]) * (tree[1] - ground[1]) +
                                      (tree[2] - ground[2]) * (tree[2] - ground[2]));
    std::printf("oak wood: %zu px, mean sRGB (%.1f, %.1f, %.1f), %.0f %% redder than green; ground (%.1f, %.1f, %.1f), %.1f apart\n", n,
                tree[0], tree[1], tree[2], 100.0 * double(redder) / double(n), ground[0], ground[1], ground[2], distance);
    EXPECT_GE(tree[0], tree[1]) << "oak bark is brown, not green";
    EXPECT_GT(tree[0] + tree[1] + tree[2], 3 * 25.0) << "the bark is lit, not black";
    EXPECT_GT(double(redder), 0.5 * double(n)) << "most wood pixels are redder than green (a black pixel is not)";
    EXPECT_GT(distance, 15.0) << "the wood stands out from the ground";
}

TEST_F(RenderTest, DifferentSeedsGiveDifferentImages) {
    const auto a = test::render_json(R"({"seed": 1, "image": {"width": 160, "height": 90}})");
    const auto b = test::render_json(R"({"seed": 2, "image": {"width": 160, "height": 90}})");
    EXPECT_NE(a.image().id, b.image().id);
    EXPECT_NE(a.image().rgba_half, b.image().rgba_half);
}

TEST_F(RenderTest, SameRequestGivesIdenticalBytes) {
    const auto a = test::render_json(kSmall);
    const auto b = test::render_json(kSmall);
    EXPECT_EQ(image::encode_png(a.image(), 1.0f), image::encode_png(b.image(), 1.0f));
    EXPECT_EQ(image::encode_exr(a.image()), image::encode_exr(b.image()));
}

TEST_F(RenderTest, ReportsTheDeviceWithEveryFrame) {
    const auto r = test::render_json(kSmall);
    EXPECT_EQ(r.stats.device, test::env().ctx->info().name);
    EXPECT_FALSE(r.stats.driver.empty());
    EXPECT_EQ(r.trees, 12u);
}

TEST_F(RenderTest, ImagesOfAnySizeWithinTheLimit) {
    // The smallest, odd sizes, and the largest side (16 to 4096) each way. A fixed camera:
    // the automatic one fits the forest into the horizontal field of view.
    for (const auto& [w, h] : {std::pair{16u, 16u}, {17u, 311u}, {311u, 17u}, {4096u, 16u}, {16u, 4096u}}) {
        const auto r = test::render_json(R"({"forest": {"trees": 2}, "camera": {"position": [-20, 6, -20], "target": [0, 3, 0]},
                                             "image": {"width": )" +
                                         std::to_string(w) + R"(, "height": )" + std::to_string(h) + "}}");
        const auto& img = r.image();
        ASSERT_EQ(img.width, w);
        ASSERT_EQ(img.height, h);
        EXPECT_EQ(img.rgba_half.size(), std::size_t(w) * h * 4u) << w << "x" << h;
        ASSERT_EQ(img.id.size(), std::size_t(w) * h) << w << "x" << h;
        ASSERT_EQ(img.depth.size(), std::size_t(w) * h) << w << "x" << h;
        // A real frame at every size: sky above, something hit below.
        std::size_t sky = 0;
        for (const float d : img.depth) sky += std::isinf(d);
        EXPECT_GT(sky, 0u) << w << "x" << h;
        EXPECT_LT(sky, img.depth.size()) << w << "x" << h;
    }
}
