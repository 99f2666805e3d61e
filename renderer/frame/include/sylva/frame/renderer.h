#pragma once
// The renderer interface (Renderer): what the scene planner, the benchmark and the render
// service ask of a device, its errors, and the RendererFactory that makes one.
#include <cstdint>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "sylva/frame/device_caps.h"
#include "sylva/frame/frame_params.h"
#include "sylva/frame/rendered_image.h"
#include "sylva/model/leaf_cloud.h"
#include "sylva/texture/bark_library.h"

namespace sylva::frame {

// A device failure, as the renderer's callers see it (the Vulkan result stays in the
// message). Any of these leaves the device in doubt: its owner re-creates it.
enum class DeviceErrorKind { DeviceLost, OutOfDeviceMemory, OutOfHostMemory, Other };
const char* to_string(DeviceErrorKind kind);  // "device_lost", "device_out_of_memory", "out_of_memory", "device_error"

class DeviceError : public std::runtime_error {
public:
    DeviceError(DeviceErrorKind kind, const std::string& what) : std::runtime_error(what), kind_(kind) {}
    DeviceErrorKind kind() const { return kind_; }

private:
    DeviceErrorKind kind_;
};

// What the scene planner, the benchmark and the render service ask of a device — its caps
// and loaded bark, one frame drawn, bark prepared. render::ForestRenderer (sylva_render, Vulkan) implements it; tests implement
// it without a device.
class Renderer {
public:
    virtual ~Renderer() = default;
    virtual const DeviceCaps& caps() const = 0;
    virtual const BarkCatalogue& bark() const = 0;
    // Triangles of the leaf-cloud mesh (0 without foliage).
    virtual std::uint32_t leaf_triangles() const = 0;
    // The leaf cloud's radius in model units (a cloud of radius w metres reaches w · this).
    virtual float cloud_radius() const { return 1.0f; }
    // The leaf cloud and its textures the renderer draws (null: none), for the LiDAR scan.
    virtual const model::Foliage* foliage() const { return nullptr; }
    // The bark tiles it was made with (null: none), for the glTF export's bark textures.
    virtual const texture::BarkLibrary* bark_library() const { return nullptr; }
    // Draws one frame (and reads it back unless params.readback is false). Throws
    // DeviceError, or std::invalid_argument for frames over the documented limits.
    virtual RenderedImage render(const model::FrameInstances& frame, const FrameParams& params, FrameStats& stats) = 0;
    // Uploads every bark configuration now (a server does at start-up).
    virtual void prepare_bark() = 0;
};

struct RendererOptions {
    std::string device;       // name substring or index; empty: $SYLVA_DEVICE, else a GPU, else lavapipe
    bool validation = false;  // Vulkan validation layers
    // Fault injection (a factory that makes FaultInjection renderers honours it): the new
    // renderer's first shader module fails.
    bool fail_shader_load = false;
};

// Makes a renderer (warm, bark prepared); throws what the device's creation throws. The
// service re-creates its renderer with one after a device fault.
using RendererFactory = std::function<std::unique_ptr<Renderer>(const RendererOptions&)>;

}  // namespace sylva::frame
