// Recording and reading of the readback pass (see readback_pass.h).
#include "readback_pass.h"

#include <cstring>

namespace sylva::render {

void ReadbackPass::record(vk::CommandList& cmd, const RenderTargets& t) {
    cmd.copy_image_to_buffer(t.colour_result(), t.colour_read.get(), t.width, t.height);
    if (t.config.aux) {
        cmd.copy_image_to_buffer(t.distance.get(), t.distance_read.get(), t.width, t.height);
        cmd.copy_image_to_buffer(t.id.get(), t.id_read.get(), t.width, t.height);
    }
    cmd.transfer_to_host_barrier();
}

void ReadbackPass::read(const RenderTargets& t, RenderedImage& img) {
    img.width = t.width;
    img.height = t.height;
    const std::size_t px = std::size_t(t.width) * t.height;
    img.rgba_half.resize(px * 4);
    std::memcpy(img.rgba_half.data(), t.colour_read.mapped(), px * 8);
    img.has_aux = t.config.aux;
    if (img.has_aux) {
        img.depth.resize(px);
        img.id.resize(px);
        std::memcpy(img.depth.data(), t.distance_read.mapped(), px * 4);
        std::memcpy(img.id.data(), t.id_read.mapped(), px * 4);
    }
}

}  // namespace sylva::render
