#pragma once
// The tone map pass: one triangle over the frame that reads the forest pass's linear colour
// (the resolve target with MSAA) and writes the 8-bit sRGB target — exposure, filmic curve
// and sRGB on the device (shaders/tone.frag) — so a PNG, JPEG, WebP or GIF frame is read
// back as 4 bytes a pixel, ready to encode. Reads: the colour result (sampled). Writes: the
// tone target, copied out by the readback pass (TransferSrc before, by the last frame's
// readback, and after).
#include "render_targets.h"
#include "sylva/vk/commands.h"
#include "sylva/vk/render_pass.h"

namespace sylva::render {

struct ToneMapPass {
    static vk::RenderPassDesc attachments();
    static void record(vk::CommandList& cmd, VkRenderPass pass, VkPipeline pipeline, VkPipelineLayout layout, const RenderTargets& targets,
                       float exposure);
};

}  // namespace sylva::render
