#pragma once
// `sylva render SCENE.json -o OUT.{png,exr}`: one frame, headless.
#include <filesystem>
#include <ostream>
#include <string>

#include "assets.h"

namespace sylva::app {

struct RenderOptions {
    std::filesystem::path scene;   // "-" reads standard input
    std::filesystem::path output = "frame.png";
    std::string device;            // name substring or index; empty: $SYLVA_DEVICE or auto
    bool validation = false;       // Vulkan validation layers; any warning fails the run
};

// Returns 0 on success; bad scenes throw scene::SceneError, device problems vk::VulkanError
// or std::runtime_error.
int cmd_render(const Assets& assets, const RenderOptions& opt, std::ostream& out);

}  // namespace sylva::app
