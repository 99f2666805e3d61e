#pragma once
// The readback pass: copies what the frame's representation uses into host-visible
// buffers — the tone map pass's 8-bit colour (PNG, JPEG, WebP, GIF), and/or the linear
// half colour with, with the aux outputs, the view distance and tree id (EXR) — and makes
// the writes visible to the host; read() then fills a RenderedImage from them after the
// frame's fence. The linear colour is sampled after the forest pass (by the tone map
// pass): it is moved to TransferSrc first.
#include "render_targets.h"
#include "sylva/frame/rendered_image.h"
#include "sylva/vk/commands.h"

namespace sylva::render {

struct ReadbackSet {
    bool colour8 = true;  // the tone map pass's target
    bool linear = false;  // the linear colour (and the aux targets, where the config has them)
};

struct ReadbackPass {
    static void record(vk::CommandList& cmd, const RenderTargets& targets, ReadbackSet what);
    static void read(const RenderTargets& targets, ReadbackSet what, RenderedImage& image);
};

}  // namespace sylva::render
