#include "render_support.h"

#include <cmath>
#include <cstdio>
#include <filesystem>

#include <OpenImageIO/imageio.h>
#include <glm/gtc/packing.hpp>

#include "sylva/image/assets.h"
#include "sylva/image/encode.h"

namespace sylva::test {

namespace {
RenderEnv* make_env(const std::string& device) {
    auto* r = new RenderEnv{model::ElementSet::load(std::filesystem::path(SYLVA_TEST_ASSETS) / "elements"), {}, {}, {}, {}, {}};
    r->species = model::SpeciesLibrary::load(std::filesystem::path(SYLVA_TEST_ASSETS) / "species", r->elements);
    r->bark = image::load_bark_library(std::filesystem::path(SYLVA_TEST_ASSETS) / "bark",
                                       std::filesystem::path(SYLVA_RENDER_OUT) / "tile-cache", 256ull << 20, image::shipped_bark_configs());
    r->foliage = image::load_foliage(std::filesystem::path(SYLVA_TEST_ASSETS) / "foliage");
    r->species.set_leaf_areas(r->foliage);
    r->ctx = vk::Context::create({device, true});
    r->renderer = std::make_unique<render::ForestRenderer>(*r->ctx, r->elements, r->species, &r->bark, &r->foliage);
    return r;
}
bool is_lavapipe(const RenderEnv& e) { return e.ctx->info().name.find("llvmpipe") != std::string::npos; }
RenderEnv* golden_env_if_made = nullptr;
}  // namespace

RenderEnv& env() {
    static RenderEnv* e = make_env("");
    return *e;
}

RenderEnv& golden_env() {
    static RenderEnv* e = [] {
        if (is_lavapipe(env())) return &env();
        std::printf("goldens: the default device is %s; comparing on a second context on lavapipe\n", env().ctx->info().name.c_str());
        return golden_env_if_made = make_env("llvmpipe");
    }();
    return *e;
}

void expect_no_validation_problems() {
    for (RenderEnv* e : {&env(), golden_env_if_made}) {
        if (!e) continue;
        const auto problems = e->ctx->validation_problems();
        EXPECT_TRUE(problems.empty()) << problems.size() << " validation messages on " << e->ctx->info().name
                                      << ", first: " << (problems.empty() ? "" : problems[0]);
        e->ctx->clear_validation_problems();
    }
}

frame::SceneResult render_json(const std::string& scene_json) {
    const auto spec = scene::parse_scene(scene_json);
    return frame::render_scene(*env().renderer, env().elements, env().species, spec);
}

Rgba8 to_rgba8(const frame::RenderedImage& img, float exposure) { return {img.width, img.height, image::to_srgb8(img, exposure)}; }

frame::SceneResult render_golden_json(const std::string& scene_json) {
    RenderEnv& g = golden_env();
    EXPECT_TRUE(is_lavapipe(g)) << "golden comparisons run on lavapipe, got " << g.ctx->info().name;
    const auto spec = scene::parse_scene(scene_json);
    return frame::render_scene(*g.renderer, g.elements, g.species, spec);
}

namespace {
void write_png(const std::filesystem::path& p, const Rgba8& img) {
    auto out = OIIO::ImageOutput::create(p.string());
    ASSERT_TRUE(out);
    OIIO::ImageSpec spec(int(img.width), int(img.height), 4, OIIO::TypeDesc::UINT8);
    ASSERT_TRUE(out->open(p.string(), spec));
    ASSERT_TRUE(out->write_image(OIIO::TypeDesc::UINT8, img.pixels.data()));
    out->close();
}
}  // namespace

void write_artifact(const std::string& name, const Rgba8& img) {
    const std::filesystem::path out_dir = SYLVA_RENDER_OUT;
    std::filesystem::create_directories(out_dir);
    write_png(out_dir / (name + ".png"), img);
}

void expect_matches_golden(const std::string& name, const Rgba8& actual, int threshold, double allowed_bad_fraction) {
    const std::filesystem::path out_dir = SYLVA_RENDER_OUT;
    std::filesystem::create_directories(out_dir);
    write_png(out_dir / (name + ".actual.png"), actual);
    const std::filesystem::path golden = std::filesystem::path(SYLVA_GOLDEN_DIR) / (name + ".png");
    auto in = OIIO::ImageInput::open(golden.string());
    ASSERT_TRUE(in) << "no golden image " << golden << "; look at " << (out_dir / (name + ".actual.png"))
                    << " and approve it with tests/render/approve.sh " << name;
    const auto& spec = in->spec();
    ASSERT_EQ(std::uint32_t(spec.width), actual.width);
    ASSERT_EQ(std::uint32_t(spec.height), actual.height);
    std::vector<std::uint8_t> g(std::size_t(spec.width) * spec.height * 4);
    ASSERT_TRUE(in->read_image(0, 0, 0, 4, OIIO::TypeDesc::UINT8, g.data()));
    in->close();
    Rgba8 diff{actual.width, actual.height, std::vector<std::uint8_t>(g.size(), 255)};
    std::size_t bad = 0;
    int worst = 0;
    for (std::size_t i = 0; i < g.size() / 4; ++i) {
        int d = 0;
        for (int c = 0; c < 3; ++c) d = std::max(d, std::abs(int(g[4 * i + c]) - int(actual.pixels[4 * i + c])));
        worst = std::max(worst, d);
        const bool is_bad = d > threshold;
        bad += is_bad;
        diff.pixels[4 * i + 0] = is_bad ? 255 : std::uint8_t(std::min(255, d * 8));
        diff.pixels[4 * i + 1] = is_bad ? 0 : std::uint8_t(std::min(255, d * 8));
        diff.pixels[4 * i + 2] = is_bad ? 0 : std::uint8_t(std::min(255, d * 8));
    }
    const double fraction = double(bad) / double(g.size() / 4);
    if (fraction > allowed_bad_fraction) write_png(out_dir / (name + ".diff.png"), diff);
    EXPECT_LE(fraction, allowed_bad_fraction) << name << ": " << bad << " pixels differ by more than " << threshold << " (worst " << worst
                                              << "); see " << (out_dir / (name + ".diff.png"));
}

std::vector<glm::vec3> pixel_points(const frame::RenderedImage& img, const scene::CameraMatrices& cam) {
    const glm::mat4 inv = glm::inverse(cam.proj * cam.view);
    std::vector<glm::vec3> out(std::size_t(img.width) * img.height);
    for (std::uint32_t y = 0; y < img.height; ++y)
        for (std::uint32_t x = 0; x < img.width; ++x) {
            const std::size_t i = std::size_t(y) * img.width + x;
            const glm::vec4 far = inv * glm::vec4((float(x) + 0.5f) / float(img.width) * 2.0f - 1.0f,
                                                  (float(y) + 0.5f) / float(img.height) * 2.0f - 1.0f, 1.0f, 1.0f);
            const glm::vec3 dir = glm::normalize(glm::vec3(far) / far.w - cam.position);
            out[i] = cam.position + dir * (std::isfinite(img.depth[i]) ? img.depth[i] : 0.0f);
        }
    return out;
}

glm::vec3 linear_rgb(const frame::RenderedImage& img, std::size_t i) {
    return {glm::unpackHalf1x16(img.rgba_half[4 * i]), glm::unpackHalf1x16(img.rgba_half[4 * i + 1]),
            glm::unpackHalf1x16(img.rgba_half[4 * i + 2])};
}

}  // namespace sylva::test
