// Graphics pipelines from descriptions, and the persisted pipeline cache (see pipeline.h).
#include "sylva/vk/pipeline.h"

#include <fstream>
#include <iterator>
#include <system_error>

namespace sylva::vk {

PipelineCache::PipelineCache(const Context& ctx, std::filesystem::path file) : ctx_(ctx), file_(std::move(file)) {
    std::vector<char> data;
    if (!file_.empty()) {
        std::ifstream in(file_, std::ios::binary);
        if (in) data.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    }
    VkPipelineCacheCreateInfo ci{VK_STRUCTURE_TYPE_PIPELINE_CACHE_CREATE_INFO};
    ci.initialDataSize = data.size();
    ci.pInitialData = data.empty() ? nullptr : data.data();
    VkPipelineCache cache = VK_NULL_HANDLE;
    if (vkCreatePipelineCache(ctx.device(), &ci, nullptr, &cache) != VK_SUCCESS) {
        // Data the driver refuses outright: start empty.
        ci.initialDataSize = 0;
        ci.pInitialData = nullptr;
        data.clear();
        check(vkCreatePipelineCache(ctx.device(), &ci, nullptr, &cache), "vkCreatePipelineCache");
    }
    loaded_bytes_ = data.size();
    ctx.set_name(VK_OBJECT_TYPE_PIPELINE_CACHE, cache, "pipeline cache");
    cache_ = {ctx.device(), cache, vkDestroyPipelineCache};
}

std::size_t PipelineCache::save() const {
    if (file_.empty() || !cache_) return 0;
    std::size_t size = 0;
    if (vkGetPipelineCacheData(ctx_.device(), cache_.get(), &size, nullptr) != VK_SUCCESS || size == 0) return 0;
    std::vector<char> data(size);
    if (vkGetPipelineCacheData(ctx_.device(), cache_.get(), &size, data.data()) != VK_SUCCESS) return 0;
    std::error_code ec;
    std::filesystem::create_directories(file_.parent_path(), ec);
    const auto tmp = file_.string() + ".tmp";
    {
        std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
        out.write(data.data(), static_cast<std::streamsize>(size));
        if (!out) return 0;
    }
    std::filesystem::rename(tmp, file_, ec);
    return ec ? 0 : size;
}

Unique<VkPipeline> create_graphics_pipeline(const Context& ctx, const PipelineCache* cache, const GraphicsPipelineDesc& d) {
    auto module = [&](ShaderCode s) {
        return s ? create_shader_module(ctx, reinterpret_cast<const std::uint32_t*>(s.code), s.size) : Unique<VkShaderModule>{};
    };
    const bool tessellated = static_cast<bool>(d.tess_control);
    auto vm = module(d.vertex), fm = module(d.fragment);
    Unique<VkShaderModule> cm, em;
    if (tessellated) {
        cm = module(d.tess_control);
        em = module(d.tess_evaluation);
    }
    std::vector<VkSpecializationMapEntry> entries(d.specialization.size());
    for (std::size_t i = 0; i < entries.size(); ++i)
        entries[i] = {std::uint32_t(i), std::uint32_t(i * sizeof(std::uint32_t)), sizeof(std::uint32_t)};
    const VkSpecializationInfo spec{std::uint32_t(entries.size()), entries.data(), d.specialization.size() * sizeof(std::uint32_t),
                                    d.specialization.data()};
    VkPipelineShaderStageCreateInfo stages[4]{};
    for (auto& st : stages) {
        st.sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO;
        st.pName = "main";
        st.pSpecializationInfo = entries.empty() ? nullptr : &spec;
    }
    std::uint32_t stage_count = 0;
    auto add_stage = [&](VkShaderStageFlagBits stage, VkShaderModule m) {
        stages[stage_count].stage = stage;
        stages[stage_count++].module = m;
    };
    add_stage(VK_SHADER_STAGE_VERTEX_BIT, vm.get());
    if (fm.get()) add_stage(VK_SHADER_STAGE_FRAGMENT_BIT, fm.get());
    if (tessellated) {
        add_stage(VK_SHADER_STAGE_TESSELLATION_CONTROL_BIT, cm.get());
        add_stage(VK_SHADER_STAGE_TESSELLATION_EVALUATION_BIT, em.get());
    }
    const VkVertexInputBindingDescription binding{0, d.vertex_stride, VK_VERTEX_INPUT_RATE_VERTEX};
    VkPipelineVertexInputStateCreateInfo vi{VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO};
    if (d.vertex_stride) {
        vi.vertexBindingDescriptionCount = 1;
        vi.pVertexBindingDescriptions = &binding;
        vi.vertexAttributeDescriptionCount = static_cast<std::uint32_t>(d.attributes.size());
        vi.pVertexAttributeDescriptions = d.attributes.data();
    }
    VkPipelineInputAssemblyStateCreateInfo ia{VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO};
    ia.topology = tessellated ? VK_PRIMITIVE_TOPOLOGY_PATCH_LIST : VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;
    VkPipelineTessellationStateCreateInfo ts{VK_STRUCTURE_TYPE_PIPELINE_TESSELLATION_STATE_CREATE_INFO};
    ts.patchControlPoints = 4;
    VkPipelineViewportStateCreateInfo vp{VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO};
    vp.viewportCount = 1;
    vp.scissorCount = 1;
    VkPipelineRasterizationStateCreateInfo rs{VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO};
    rs.polygonMode = VK_POLYGON_MODE_FILL;
    rs.cullMode = d.cull;
    rs.frontFace = VK_FRONT_FACE_COUNTER_CLOCKWISE;
    rs.lineWidth = 1.0f;
    if (d.depth_bias_constant != 0.0f || d.depth_bias_slope != 0.0f) {
        rs.depthBiasEnable = VK_TRUE;
        rs.depthBiasConstantFactor = d.depth_bias_constant;
        rs.depthBiasSlopeFactor = d.depth_bias_slope;
    }
    VkPipelineMultisampleStateCreateInfo ms{VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO};
    ms.rasterizationSamples = static_cast<VkSampleCountFlagBits>(d.samples);
    VkPipelineDepthStencilStateCreateInfo ds{VK_STRUCTURE_TYPE_PIPELINE_DEPTH_STENCIL_STATE_CREATE_INFO};
    ds.depthTestEnable = d.depth_test ? VK_TRUE : VK_FALSE;
    ds.depthWriteEnable = d.depth_write;
    ds.depthCompareOp = d.depth_write ? VK_COMPARE_OP_LESS : VK_COMPARE_OP_LESS_OR_EQUAL;
    // Identical states (independentBlend is optional); single-channel targets ignore the
    // extra components.
    std::vector<VkPipelineColorBlendAttachmentState> blend(d.colour_attachments);
    for (auto& b : blend) {
        b.colorWriteMask = 0xf;
        if (d.multiply_blend) {
            b.blendEnable = VK_TRUE;
            b.srcColorBlendFactor = b.srcAlphaBlendFactor = VK_BLEND_FACTOR_DST_COLOR;
            b.dstColorBlendFactor = b.dstAlphaBlendFactor = VK_BLEND_FACTOR_ZERO;
            b.colorBlendOp = b.alphaBlendOp = VK_BLEND_OP_ADD;
        }
    }
    VkPipelineColorBlendStateCreateInfo cb{VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO};
    cb.attachmentCount = d.colour_attachments;
    cb.pAttachments = blend.data();
    const VkDynamicState dyn[2] = {VK_DYNAMIC_STATE_VIEWPORT, VK_DYNAMIC_STATE_SCISSOR};
    VkPipelineDynamicStateCreateInfo dy{VK_STRUCTURE_TYPE_PIPELINE_DYNAMIC_STATE_CREATE_INFO};
    dy.dynamicStateCount = 2;
    dy.pDynamicStates = dyn;
    VkGraphicsPipelineCreateInfo gi{VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO};
    gi.stageCount = stage_count;
    gi.pStages = stages;
    gi.pTessellationState = tessellated ? &ts : nullptr;
    gi.pVertexInputState = &vi;
    gi.pInputAssemblyState = &ia;
    gi.pViewportState = &vp;
    gi.pRasterizationState = &rs;
    gi.pMultisampleState = &ms;
    gi.pDepthStencilState = &ds;
    gi.pColorBlendState = &cb;
    gi.pDynamicState = &dy;
    gi.layout = d.layout;
    gi.renderPass = d.pass;
    VkPipeline p;
    check(vkCreateGraphicsPipelines(ctx.device(), cache ? cache->get() : VK_NULL_HANDLE, 1, &gi, nullptr, &p), "vkCreateGraphicsPipelines");
    ctx.set_name(VK_OBJECT_TYPE_PIPELINE, p, d.name);
    return {ctx.device(), p, vkDestroyPipeline};
}

}  // namespace sylva::vk
