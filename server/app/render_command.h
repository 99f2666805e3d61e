#pragma once
// `sylva render SCENE.json -o OUT.{png,exr}`: one frame, headless.
#include <filesystem>
#include <ostream>
#include <string>

#include "assets.h"
#include "sylva/render/forest_renderer.h"

namespace sylva::app {

struct RenderOptions {
    std::filesystem::path scene;  // "-" reads standard input
    std::filesystem::path output = "frame.png";
    std::string device;       // name substring or index; empty: $SYLVA_DEVICE or auto
    bool validation = false;  // Vulkan validation layers; any warning fails the run
    bool flat = false;        // glb: output.gltf.flat (`sylva export --flat`)
};

// The validation layers' problems of a run, one line each: 3 when there were any, else 0.
int report_validation(const render::ForestRenderer& renderer, std::ostream& out);

// A file's bytes, or standard input's for "-". Throws std::runtime_error naming the file.
std::string read_input(const std::filesystem::path& p);

// Returns 0 on success; bad scenes throw scene::SceneError, device problems frame::DeviceError
// or std::runtime_error.
int cmd_render(const Assets& assets, const RenderOptions& opt, std::ostream& out);

}  // namespace sylva::app
