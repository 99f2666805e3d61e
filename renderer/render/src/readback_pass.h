#pragma once
// The readback pass: copies the forest pass's results (the colour, with the aux outputs the
// view distance and tree id) into host-visible buffers and makes the writes visible to the
// host; read() then fills a RenderedImage from them after the frame's fence.
#include "render_targets.h"
#include "sylva/frame/rendered_image.h"
#include "sylva/vk/commands.h"

namespace sylva::render {

struct ReadbackPass {
    static void record(vk::CommandList& cmd, const RenderTargets& targets);
    static void read(const RenderTargets& targets, RenderedImage& image);
};

}  // namespace sylva::render
