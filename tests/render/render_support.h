#pragma once
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "sylva/frame/scene_plan.h"
#include "sylva/model/element_set.h"
#include "sylva/model/rule_set.h"
#include "sylva/render/forest_renderer.h"
#include "sylva/scene/scene.h"
#include "sylva/texture/bark_library.h"
#include "sylva/vk/context.h"

namespace sylva::test {

// One Vulkan context (validation layers on) and one renderer for the whole suite.
struct RenderEnv {
    model::ElementSet elements;
    model::SpeciesLibrary species;
    texture::BarkLibrary bark;
    model::Foliage foliage;
    std::unique_ptr<vk::Context> ctx;
    std::unique_ptr<render::ForestRenderer> renderer;
};
RenderEnv& env();

// Fails the current test on any validation warning or error since the last call.
void expect_no_validation_problems();

frame::SceneResult render_json(const std::string& scene_json);

struct Rgba8 {
    std::uint32_t width = 0, height = 0;
    std::vector<std::uint8_t> pixels;
    const std::uint8_t* at(std::uint32_t x, std::uint32_t y) const { return &pixels[4 * (std::size_t(y) * width + x)]; }
};
Rgba8 to_rgba8(const frame::RenderedImage& img, float exposure = 1.0f);
// Each pixel's surface point in the world: the camera's ray through the pixel's centre at the
// distance channel's value (the camera itself where the distance is infinite). Not a fisheye.
std::vector<glm::vec3> pixel_points(const frame::RenderedImage& img, const scene::CameraMatrices& cam);
// Pixel i's linear colour (the half-float RGB the renderer read back).
glm::vec3 linear_rgb(const frame::RenderedImage& img, std::size_t i);

// Writes out/NAME.png (a test artifact to look at).
void write_artifact(const std::string& name, const Rgba8& img);

// Golden-image check: a pixel is bad when a channel differs by more than `threshold`;
// at most `allowed_bad_fraction` of the pixels may be bad. Always writes the actual image
// to out/NAME.actual.png; on failure also out/NAME.diff.png. `tests/render/approve.sh
// NAME...` copies the actual images of the goldens named over them (only those).
void expect_matches_golden(const std::string& name, const Rgba8& actual, int threshold = 10, double allowed_bad_fraction = 0.002);

// The goldens were made on lavapipe, and golden comparisons always run there: on a host
// whose default device is a GPU, a second context on lavapipe ("llvmpipe", validation on)
// with its own renderer; where env() is already lavapipe, env() itself. No lavapipe is a
// failure, not a skip.
RenderEnv& golden_env();
frame::SceneResult render_golden_json(const std::string& scene_json);

class RenderTest : public ::testing::Test {
protected:
    void SetUp() override { env().ctx->clear_validation_problems(); }
    void TearDown() override { expect_no_validation_problems(); }
};

}  // namespace sylva::test
