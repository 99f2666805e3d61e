// Animated output: frames at two times, the GIF, a posed tree's golden image.
#include <cmath>
#include <cstring>

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include "render_support.h"
#include "sylva/image/encode.h"

using namespace sylva;
using test::RenderTest;

TEST_F(RenderTest, FramesAtTwoTimesDifferInTheCrownNotOnTheGround) {
    const char* scene = R"({"seed": 6, "forest": {"trees": 6}, "wind": {"strength": 12, "gustiness": 0.8},
                           "image": {"width": 320, "height": 200}, "output": {"frames": 2, "fps": 1},
                           "quality": {"shadows": {"enabled": false}, "ambient_occlusion": false}})";
    // Without shadows and occlusion (both follow the swaying crowns onto the ground: that is
    // test_lighting_render's WindMovesTheShadowsAndCalmDoesNot).
    const auto r = test::render_json(scene);
    ASSERT_EQ(r.frames.size(), 2u);
    const auto& a = r.frames[0];
    const auto& b = r.frames[1];
    std::size_t tree_px = 0, tree_changed = 0, ground_px = 0, ground_changed = 0;
    for (std::size_t i = 0; i < a.id.size(); ++i) {
        const bool colour_differs = std::memcmp(&a.rgba_half[4 * i], &b.rgba_half[4 * i], 8) != 0;
        if (a.id[i] != 0 || b.id[i] != 0) {
            ++tree_px;
            tree_changed += colour_differs || a.id[i] != b.id[i];
        } else if (std::isfinite(a.depth[i])) {
            ++ground_px;
            ground_changed += colour_differs;
        }
    }
    ASSERT_GT(tree_px, 500u);
    ASSERT_GT(ground_px, 10000u);
    EXPECT_GT(tree_changed, tree_px / 5) << "the crowns move in the wind";
    EXPECT_EQ(ground_changed, 0u) << "the ground stays where it is";
}

TEST_F(RenderTest, GifOfNFramesDecodesToNFramesOfTheRequestedSize) {
    const auto r = test::render_json(R"({"forest": {"trees": 4}, "wind": {"strength": 8},
                                         "image": {"width": 160, "height": 96}, "output": {"frames": 5, "fps": 10}})");
    const auto bytes = image::encode_gif(r.frames, 1.0f, 10.0f);
    OIIO::Filesystem::IOMemReader mem(bytes.data(), bytes.size());
    auto in = OIIO::ImageInput::open("anim.gif", nullptr, &mem);
    ASSERT_TRUE(in) << OIIO::geterror();
    int frames = 0;
    while (in->seek_subimage(frames, 0)) {
        EXPECT_EQ(in->spec().width, 160);
        EXPECT_EQ(in->spec().height, 96);
        ++frames;
    }
    EXPECT_EQ(frames, 5);
}

TEST_F(RenderTest, PosedTreeMatchesGolden) {
    const auto r = test::render_golden_json(R"({"seed": 3, "forest": {"trees": 1, "species": [{"name": "oak", "height": [8, 9]}]},
                                         "ground": {"undergrowth": {"density": 0}},
                                         "camera": {"position": [-9, 5, -9], "target": [0, 4, 0]},
                                         "wind": {"strength": 10, "gustiness": 0.7, "turbulence": 0.4}, "time": 2.5,
                                         "image": {"width": 320, "height": 240}, "quality": {"tessellation": {"max_level": 1}}})");
    test::expect_matches_golden("posed-oak-t2.5", test::to_rgba8(r.image()));
}

TEST_F(RenderTest, BarkCloseUpOnAForkMatchesGolden) {
    // The oak's bole close: Wang-tile bark across quads and the joins.
    const auto r = test::render_golden_json(R"({"seed": 2, "forest": {"trees": 1, "species": [{"name": "oak", "height": [8, 9]}]},
                                         "ground": {"undergrowth": {"density": 0}},
                                         "camera": {"position": [-1.9, 1.5, -1.9], "target": [0, 1.4, 0], "fov_deg": 40},
                                         "wind": {"strength": 0}, "image": {"width": 320, "height": 240},
                                         "quality": {"tessellation": {"max_level": 4}, "foliage": "none"}})");
    test::expect_matches_golden("bark-fork-closeup", test::to_rgba8(r.image()));
}
