#include "sylva/render/forest_renderer.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <chrono>
#include <cstring>
#include <stdexcept>

#include <glm/gtc/matrix_transform.hpp>

#include "shaders.h"
#include "sylva/texture/colour.h"
#include "sylva/vk/resources.h"

namespace sylva::render {

namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t) {
    return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

constexpr VkFormat kColourFormat = VK_FORMAT_R16G16B16A16_SFLOAT;
constexpr VkFormat kDistanceFormat = VK_FORMAT_R32_SFLOAT;
constexpr VkFormat kIdFormat = VK_FORMAT_R32_UINT;
constexpr VkFormat kDepthFormat = VK_FORMAT_D32_SFLOAT;

// std140 mirror of shaders/include/frame.glsl.
struct FrameUniforms {
    glm::mat4 view_proj;
    glm::mat4 inv_view_proj;
    glm::vec4 camera_pos;
    glm::vec4 sun_dir;
    glm::vec4 sun_colour;
    glm::vec4 sky_colour;
    glm::vec4 horizon_colour;
    glm::vec4 ground;
    glm::vec4 bark[16];       // rgb tint, w first texture layer of the species' exemplar
    glm::uvec4 bark_params;   // x edge colours, y variants, z enabled, w BarkDiagnostic
    glm::vec4 leaf[16];       // per species: rgb leaf colour
    glm::vec4 impostor_dirs[9];
    glm::uvec4 impostor_params;  // x directions, y yaw variants, z flat billboards
    glm::vec4 cloud;             // x leaf cloud radius
};

// Per quad of every element mesh (shaders/include/bark.glsl): edge identities S, E, N, W
// and the quad's polygon type and base UV.
struct QuadData {
    glm::uvec4 edges;
    glm::vec4 base;  // u, v of corner a; z polygon type
};

struct Vertex {
    glm::vec3 position;
    glm::vec3 normal;
    glm::vec2 uv;
    glm::u16vec4 joints;
    glm::vec4 weights;
};

struct MeshRange {
    std::uint32_t first_index = 0;
    std::uint32_t index_count = 0;
    std::int32_t vertex_offset = 0;
    std::uint32_t first_patch_index = 0;  // 4 indices a quad, for the tessellation pipeline
    std::uint32_t quads = 0;
    std::uint32_t first_coarse_index = 0;  // the coarse level of detail (Element::coarse_triangles)
    std::uint32_t coarse_index_count = 0;
};

// Push constants of the tessellation stages (shaders/include/tessellation.glsl).
struct TessellationConstants {
    float max_level, alpha, full_detail_distance, half_distance, lod_distance;
};

// Two render-target configurations: one sample with the depth and id outputs (what EXR
// needs), or 4× MSAA colour only (resolved).
struct Config {
    std::uint32_t samples = 1;
    bool aux = true;  // the depth and id outputs (1 sample only)
    bool resolves() const { return samples > 1; }
    bool operator<(const Config& o) const { return samples != o.samples ? samples < o.samples : aux < o.aux; }
};

struct Pipelines {
    vk::Unique<VkRenderPass> pass;
    vk::Unique<VkPipeline> sky, ground, branch, branch_tess, leaves, impostor;
};

struct LeafVertex {
    glm::vec3 position;
    glm::vec3 normal;
    glm::vec2 uv;
};

// The impostor bake (method §6): directions × yaw variants layers of RGBA16F (lit colour,
// alpha the depth offset along the direction in cloud radii; 4 where no leaf is).
constexpr VkFormat kImpostorFormat = VK_FORMAT_R16G16B16A16_SFLOAT;
constexpr std::uint32_t kMaxImpostorDirections = 9;

struct Targets {
    std::uint32_t width = 0, height = 0;
    Config config;
    vk::Image colour, distance, id, depth, resolve;
    vk::Unique<VkFramebuffer> framebuffer;
    vk::Buffer colour_read, distance_read, id_read;
};

}  // namespace

struct ForestRenderer::Impl {
    vk::Context& ctx;
    std::vector<MeshRange> meshes;
    std::uint64_t mesh_bytes = 0;
    vk::Buffer vertices, indices;
    vk::Buffer uniforms;
    vk::Buffer instances;  // host-visible, grown on demand
    vk::Buffer palette;    // joint poses, host-visible, grown on demand
    vk::Unique<VkDescriptorSetLayout> set_layout;
    vk::Unique<VkPipelineLayout> layout;
    vk::Unique<VkDescriptorPool> pool;
    VkDescriptorSet set = VK_NULL_HANDLE;
    std::map<Config, Pipelines> pipelines;
    Targets targets;
    std::array<glm::vec4, 16> bark{};
    vk::Unique<VkQueryPool> stats_pool;  // pipeline statistics: clipping invocations, patches
    vk::Unique<VkQueryPool> time_pool;   // timestamps: frame start, after the bake, frame end
    vk::Buffer quads;                    // QuadData of every element
    std::vector<std::uint32_t> quad_base;  // first quad of each element
    // Per bark configuration (tile size × edge colours): the Wang tiles of every exemplar
    // as one texture array with mipmaps, and the descriptor set (set 1) that binds it.
    struct BarkArray {
        vk::Image image;
        glm::uvec4 params{2, 2, 0, 0};  // edge colours, variants, enabled
        std::uint32_t layers_per_set = 0;
        VkDescriptorSet set = VK_NULL_HANDLE;
    };
    vk::Unique<VkDescriptorSetLayout> bark_layout;
    vk::Unique<VkDescriptorPool> bark_pool;
    vk::Unique<VkSampler> bark_sampler;
    std::vector<BarkArray> bark_arrays;
    const texture::BarkLibrary* bark_library = nullptr;  // outlives the renderer
    std::vector<int> species_exemplar;  // per species: its exemplar in the bark library
    // Foliage: the leaf-cloud mesh and texture, the clouds of the frame, the impostor bake.
    vk::Buffer leaf_vertices, leaf_indices;
    std::uint32_t leaf_index_count = 0;
    float cloud_radius = 1.0f;
    vk::Image leaf_texture;
    vk::Unique<VkSampler> leaf_sampler, impostor_sampler;
    vk::Buffer clouds;  // FoliageData, host-visible, grown on demand
    vk::Unique<VkDescriptorSetLayout> foliage_layout;
    vk::Unique<VkDescriptorPool> foliage_pool;
    VkDescriptorSet foliage_set = VK_NULL_HANDLE;
    std::uint32_t impostor_size = 0, impostor_layers = 0;
    vk::Image impostor_image, impostor_depth;
    std::vector<vk::Unique<VkImageView>> impostor_views;
    std::vector<vk::Unique<VkFramebuffer>> impostor_framebuffers;
    vk::Unique<VkRenderPass> bake_pass;
    vk::Unique<VkPipeline> bake_pipeline;
    std::array<glm::vec4, 16> leaf{};
    // What the last bake depended on (directions, light, layers): the bake is redone only
    // when the view direction or the light changes (method §6), not for every frame.
    struct BakeKey {
        glm::vec4 dirs[9];
        glm::vec4 sun_dir, sun_colour, sky_colour, ground;
        glm::uvec4 params;
        bool operator==(const BakeKey& o) const { return std::memcmp(this, &o, sizeof *this) == 0; }
    };
    BakeKey last_bake{}, bake_key{};
    bool bake_valid = false;
    std::vector<std::string> bark_names;             // the library's exemplars
    std::vector<texture::WangParams> bark_configs;   // the library's configurations

    explicit Impl(vk::Context& c) : ctx(c) {
        if (ctx.info().pipeline_statistics) {
            VkQueryPoolCreateInfo qi{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
            qi.queryType = VK_QUERY_TYPE_PIPELINE_STATISTICS;
            qi.queryCount = 1;
            qi.pipelineStatistics = VK_QUERY_PIPELINE_STATISTIC_CLIPPING_INVOCATIONS_BIT |
                                    (ctx.info().tessellation ? VkQueryPipelineStatisticFlags(VK_QUERY_PIPELINE_STATISTIC_TESSELLATION_CONTROL_SHADER_PATCHES_BIT) : VkQueryPipelineStatisticFlags(0));
            VkQueryPool pool_handle;
            vk::check(vkCreateQueryPool(ctx.device(), &qi, nullptr, &pool_handle), "vkCreateQueryPool");
            stats_pool = {ctx.device(), pool_handle, vkDestroyQueryPool};
        }
        if (ctx.info().limits.timestampComputeAndGraphics) {
            VkQueryPoolCreateInfo qi{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
            qi.queryType = VK_QUERY_TYPE_TIMESTAMP;
            qi.queryCount = 3;
            VkQueryPool pool_handle;
            vk::check(vkCreateQueryPool(ctx.device(), &qi, nullptr, &pool_handle), "vkCreateQueryPool");
            time_pool = {ctx.device(), pool_handle, vkDestroyQueryPool};
        }
    }

    vk::Unique<VkShaderModule> module(const unsigned char* code, std::size_t size) {
        return vk::create_shader_module(ctx, reinterpret_cast<const std::uint32_t*>(code), size);
    }

    void upload_meshes(const model::ElementSet& elements) {
        std::vector<Vertex> v;
        std::vector<std::uint32_t> idx;
        for (const auto& e : elements.elements()) {
            MeshRange r;
            r.first_index = static_cast<std::uint32_t>(idx.size());
            r.vertex_offset = static_cast<std::int32_t>(v.size());
            for (std::size_t i = 0; i < e.mesh.positions.size(); ++i)
                v.push_back({e.mesh.positions[i], e.mesh.normals[i], e.mesh.uvs[i], e.mesh.joints[i], e.mesh.weights[i]});
            for (const auto& q : e.mesh.quads) idx.insert(idx.end(), {q[0], q[1], q[2], q[0], q[2], q[3]});
            r.index_count = static_cast<std::uint32_t>(idx.size()) - r.first_index;
            r.quads = static_cast<std::uint32_t>(e.mesh.quads.size());
            meshes.push_back(r);
        }
        for (std::size_t k = 0; k < elements.size(); ++k) {
            meshes[k].first_patch_index = static_cast<std::uint32_t>(idx.size());
            for (const auto& q : elements[k].mesh.quads) idx.insert(idx.end(), {q[0], q[1], q[2], q[3]});
        }
        for (std::size_t k = 0; k < elements.size(); ++k) {
            meshes[k].first_coarse_index = static_cast<std::uint32_t>(idx.size());
            meshes[k].coarse_index_count = static_cast<std::uint32_t>(elements[k].coarse_triangles.size());
            idx.insert(idx.end(), elements[k].coarse_triangles.begin(), elements[k].coarse_triangles.end());
        }
        std::vector<QuadData> qd;
        for (const auto& e : elements.elements()) {
            quad_base.push_back(static_cast<std::uint32_t>(qd.size()));
            for (std::size_t q = 0; q < e.mesh.quads.size(); ++q) {
                const auto& ed = e.quad_edges[q];
                const glm::vec2 uv = e.mesh.uvs[e.mesh.quads[q][0]];
                qd.push_back({glm::uvec4(ed[0], ed[1], ed[2], ed[3]),
                              glm::vec4(uv.x, uv.y, static_cast<float>(e.mesh.polygon_types[q]), 0.0f)});
            }
        }
        quads = vk::Buffer(ctx, qd.size() * sizeof(QuadData), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, true);
        std::memcpy(quads.mapped(), qd.data(), qd.size() * sizeof(QuadData));
        const VkDeviceSize vb = v.size() * sizeof(Vertex), ib = idx.size() * sizeof(std::uint32_t);
        mesh_bytes = vb + ib;
        vk::Buffer staging(ctx, vb + ib, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, true);
        std::memcpy(staging.mapped(), v.data(), vb);
        std::memcpy(static_cast<char*>(staging.mapped()) + vb, idx.data(), ib);
        vertices = vk::Buffer(ctx, vb, VK_BUFFER_USAGE_VERTEX_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT, false);
        indices = vk::Buffer(ctx, ib, VK_BUFFER_USAGE_INDEX_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT, false);
        ctx.submit_and_wait([&](VkCommandBuffer cmd) {
            VkBufferCopy a{0, 0, vb}, b{vb, 0, ib};
            vkCmdCopyBuffer(cmd, staging.get(), vertices.get(), 1, &a);
            vkCmdCopyBuffer(cmd, staging.get(), indices.get(), 1, &b);
        });
    }

    void create_layout() {
        VkDescriptorSetLayoutBinding b[5]{};
        const VkDescriptorType types[5] = {VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER,
                                           VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER,
                                           VK_DESCRIPTOR_TYPE_STORAGE_BUFFER};
        const std::uint32_t bindings[5] = {0, 1, 2, 4, 5};
        const VkShaderStageFlags stages[5] = {
            VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT | VK_SHADER_STAGE_TESSELLATION_CONTROL_BIT |
                VK_SHADER_STAGE_TESSELLATION_EVALUATION_BIT,
            VK_SHADER_STAGE_VERTEX_BIT, VK_SHADER_STAGE_VERTEX_BIT, VK_SHADER_STAGE_FRAGMENT_BIT, VK_SHADER_STAGE_VERTEX_BIT};
        for (int i = 0; i < 5; ++i) {
            b[i].binding = bindings[i];
            b[i].descriptorType = types[i];
            b[i].descriptorCount = 1;
            b[i].stageFlags = stages[i];
        }
        VkDescriptorSetLayoutCreateInfo li{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
        li.bindingCount = 5;
        li.pBindings = b;
        VkDescriptorSetLayout sl;
        vk::check(vkCreateDescriptorSetLayout(ctx.device(), &li, nullptr, &sl), "vkCreateDescriptorSetLayout");
        set_layout = {ctx.device(), sl, vkDestroyDescriptorSetLayout};
        VkDescriptorSetLayoutBinding tb{};
        tb.binding = 0;
        tb.descriptorType = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
        tb.descriptorCount = 1;
        tb.stageFlags = VK_SHADER_STAGE_FRAGMENT_BIT;
        li.bindingCount = 1;
        li.pBindings = &tb;
        VkDescriptorSetLayout bl;
        vk::check(vkCreateDescriptorSetLayout(ctx.device(), &li, nullptr, &bl), "vkCreateDescriptorSetLayout");
        bark_layout = {ctx.device(), bl, vkDestroyDescriptorSetLayout};
        // Set 2: the leaf texture and the impostor array.
        VkDescriptorSetLayoutBinding fb[2]{};
        for (std::uint32_t i = 0; i < 2; ++i) {
            fb[i].binding = i;
            fb[i].descriptorType = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
            fb[i].descriptorCount = 1;
            fb[i].stageFlags = VK_SHADER_STAGE_FRAGMENT_BIT;
        }
        li.bindingCount = 2;
        li.pBindings = fb;
        VkDescriptorSetLayout fl;
        vk::check(vkCreateDescriptorSetLayout(ctx.device(), &li, nullptr, &fl), "vkCreateDescriptorSetLayout");
        foliage_layout = {ctx.device(), fl, vkDestroyDescriptorSetLayout};
        VkPushConstantRange push[3] = {
            {VK_SHADER_STAGE_TESSELLATION_CONTROL_BIT | VK_SHADER_STAGE_TESSELLATION_EVALUATION_BIT, 0, sizeof(TessellationConstants)},
            {VK_SHADER_STAGE_FRAGMENT_BIT, 32, 8},  // first quad of the element, primitives a quad
            {VK_SHADER_STAGE_VERTEX_BIT, 48, 4}};   // impostor layer being baked
        const VkDescriptorSetLayout set_layouts[3] = {sl, bl, fl};
        VkPipelineLayoutCreateInfo pi{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
        pi.setLayoutCount = 3;
        pi.pSetLayouts = set_layouts;
        pi.pushConstantRangeCount = 3;
        pi.pPushConstantRanges = push;
        VkPipelineLayout pl;
        vk::check(vkCreatePipelineLayout(ctx.device(), &pi, nullptr, &pl), "vkCreatePipelineLayout");
        layout = {ctx.device(), pl, vkDestroyPipelineLayout};
        VkDescriptorPoolSize sizes[2] = {{VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 1}, {VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 4}};
        VkDescriptorPoolCreateInfo dp{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
        dp.maxSets = 1;
        dp.poolSizeCount = 2;
        dp.pPoolSizes = sizes;
        VkDescriptorPool p;
        vk::check(vkCreateDescriptorPool(ctx.device(), &dp, nullptr, &p), "vkCreateDescriptorPool");
        pool = {ctx.device(), p, vkDestroyDescriptorPool};
        VkDescriptorSetAllocateInfo ai{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
        ai.descriptorPool = p;
        ai.descriptorSetCount = 1;
        ai.pSetLayouts = &sl;
        vk::check(vkAllocateDescriptorSets(ctx.device(), &ai, &set), "vkAllocateDescriptorSets");
        uniforms = vk::Buffer(ctx, sizeof(FrameUniforms), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT, true);
        ensure_buffers(1024, 4096, 256);
        VkDescriptorBufferInfo qb{quads.get(), 0, VK_WHOLE_SIZE};
        VkWriteDescriptorSet w{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
        w.dstSet = set;
        w.dstBinding = 4;
        w.descriptorCount = 1;
        w.descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
        w.pBufferInfo = &qb;
        vkUpdateDescriptorSets(ctx.device(), 1, &w, 0, nullptr);
    }

    // Grows the instance and palette buffers (capacity doubling, capped at one storage
    // buffer's range) and points the descriptor set at them.
    void ensure_buffers(std::size_t instance_count, std::size_t joint_count, std::size_t cloud_count) {
        auto grow = [&](vk::Buffer& buf, std::size_t count, std::size_t stride, std::size_t cap_count) {
            const VkDeviceSize need = std::max<std::size_t>(count, 1) * stride;
            if (buf.get() && buf.size() >= need) return false;
            VkDeviceSize cap = buf.get() ? buf.size() : 0;
            while (cap < need) cap = std::max<VkDeviceSize>(cap * 2, 64 * 1024);
            cap = std::min<VkDeviceSize>(cap, cap_count * stride);
            buf = vk::Buffer(ctx, cap, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, true);
            return true;
        };
        const bool a = grow(instances, instance_count, sizeof(model::InstanceData), kMaxInstancesPerFrame);
        const bool b = grow(palette, joint_count, sizeof(model::JointPose), kMaxJointsPerFrame);
        const bool c = grow(clouds, cloud_count, sizeof(model::FoliageData), kMaxCloudsPerFrame);
        if (!a && !b && !c) return;
        VkDescriptorBufferInfo info[4] = {{uniforms.get(), 0, sizeof(FrameUniforms)},
                                          {instances.get(), 0, VK_WHOLE_SIZE},
                                          {palette.get(), 0, VK_WHOLE_SIZE},
                                          {clouds.get(), 0, VK_WHOLE_SIZE}};
        const std::uint32_t bindings[4] = {0, 1, 2, 5};
        VkWriteDescriptorSet w[4]{};
        for (int i = 0; i < 4; ++i) {
            w[i].sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET;
            w[i].dstSet = set;
            w[i].dstBinding = bindings[i];
            w[i].descriptorCount = 1;
            w[i].descriptorType = i == 0 ? VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER : VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
            w[i].pBufferInfo = &info[i];
        }
        vkUpdateDescriptorSets(ctx.device(), 4, w, 0, nullptr);
    }

    // An sRGB RGBA8 texture (array) with mipmaps: level 0 as given (square, `size` a side,
    // `layers` of them), each further level the 2×2 box filter of the one above in linear
    // light (decoded, averaged, encoded again) on the CPU, so every device gets the same
    // texels. Alpha is averaged as is.
    vk::Image upload_srgb(const std::uint8_t* texels, std::uint32_t size, std::uint32_t layers, bool array) {
        static const texture::Srgb8Encoder srgb;
        std::uint32_t mips = 1;
        while ((size >> mips) > 0) ++mips;
        std::size_t total = 0;
        for (std::uint32_t m = 0; m < mips; ++m) total += std::size_t(std::max(1u, size >> m)) * std::max(1u, size >> m) * 4 * layers;
        vk::Buffer staging(ctx, total, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, true);
        auto* dst = static_cast<std::uint8_t*>(staging.mapped());
        std::memcpy(dst, texels, std::size_t(size) * size * 4 * layers);
        std::vector<VkBufferImageCopy> regions;
        std::size_t offset = 0;
        for (std::uint32_t m = 0; m < mips; ++m) {
            const std::uint32_t s = std::max(1u, size >> m);
            VkBufferImageCopy r{};
            r.bufferOffset = offset;
            r.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, m, 0, layers};
            r.imageExtent = {s, s, 1};
            regions.push_back(r);
            offset += std::size_t(s) * s * 4 * layers;
        }
        std::vector<glm::vec4> level, next;
        for (std::uint32_t l = 0; l < layers && mips > 1; ++l) {
            const std::uint8_t* t = dst + std::size_t(l) * size * size * 4;
            level.resize(std::size_t(size) * size);
            for (std::size_t i = 0; i < level.size(); ++i)
                level[i] = glm::vec4(srgb.decode(t[4 * i]), srgb.decode(t[4 * i + 1]), srgb.decode(t[4 * i + 2]), float(t[4 * i + 3]) / 255.0f);
            std::uint32_t cur = size;
            for (std::uint32_t m = 1; m < mips; ++m) {
                const std::uint32_t h = cur / 2;
                next.resize(std::size_t(h) * h);
                for (std::uint32_t y = 0; y < h; ++y)
                    for (std::uint32_t x = 0; x < h; ++x)
                        next[y * h + x] = 0.25f * (level[(2 * y) * cur + 2 * x] + level[(2 * y) * cur + 2 * x + 1] +
                                                   level[(2 * y + 1) * cur + 2 * x] + level[(2 * y + 1) * cur + 2 * x + 1]);
                level.swap(next);
                cur = h;
                std::uint8_t* o = dst + regions[m].bufferOffset + std::size_t(l) * h * h * 4;
                for (std::size_t i = 0; i < level.size(); ++i) {
                    o[4 * i] = srgb(level[i].x);
                    o[4 * i + 1] = srgb(level[i].y);
                    o[4 * i + 2] = srgb(level[i].z);
                    o[4 * i + 3] = static_cast<std::uint8_t>(std::lround(std::clamp(level[i].w, 0.0f, 1.0f) * 255.0f));
                }
            }
        }
        vk::Image image(ctx, {VK_FORMAT_R8G8B8A8_SRGB, size, size, VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT,
                              VK_SAMPLE_COUNT_1_BIT, VK_IMAGE_ASPECT_COLOR_BIT, mips, layers, array});
        ctx.submit_and_wait([&](VkCommandBuffer cmd) {
            VkImageMemoryBarrier b{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER};
            b.srcQueueFamilyIndex = b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
            b.image = image.get();
            b.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, mips, 0, layers};
            b.oldLayout = VK_IMAGE_LAYOUT_UNDEFINED;
            b.newLayout = VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL;
            b.dstAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
            vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT, 0, 0, nullptr, 0, nullptr, 1, &b);
            vkCmdCopyBufferToImage(cmd, staging.get(), image.get(), VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                                   static_cast<std::uint32_t>(regions.size()), regions.data());
            b.oldLayout = VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL;
            b.newLayout = VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL;
            b.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
            b.dstAccessMask = VK_ACCESS_SHADER_READ_BIT;
            vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_FRAGMENT_SHADER_BIT, 0, 0, nullptr, 0, nullptr, 1, &b);
        });
        return image;
    }

    // Every bark configuration's Wang tiles as one sRGB texture array with box-filtered
    // mipmaps, each with its descriptor set; without a bark library one white layer, and
    // the shaders use the species colour alone.
    void upload_bark(const texture::BarkLibrary* lib) {
        const bool have = lib && !lib->empty();
        const std::size_t count = have ? lib->configs.size() : 1;
        VkSamplerCreateInfo si{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
        si.magFilter = si.minFilter = VK_FILTER_LINEAR;
        si.mipmapMode = VK_SAMPLER_MIPMAP_MODE_LINEAR;
        si.addressModeU = si.addressModeV = si.addressModeW = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
        si.maxLod = VK_LOD_CLAMP_NONE;
        // Anisotropic filtering where the device has it (branches are seen at grazing
        // angles); not on CPU devices, where it measured 3.6× the bark's cost.
        si.anisotropyEnable = (ctx.info().anisotropy && !ctx.info().is_cpu) ? VK_TRUE : VK_FALSE;
        si.maxAnisotropy = si.anisotropyEnable ? std::min(8.0f, ctx.info().limits.maxSamplerAnisotropy) : 1.0f;
        VkSampler sampler;
        vk::check(vkCreateSampler(ctx.device(), &si, nullptr, &sampler), "vkCreateSampler");
        bark_sampler = {ctx.device(), sampler, vkDestroySampler};
        VkDescriptorPoolSize size{VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, static_cast<std::uint32_t>(count)};
        VkDescriptorPoolCreateInfo dp{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
        dp.maxSets = static_cast<std::uint32_t>(count);
        dp.poolSizeCount = 1;
        dp.pPoolSizes = &size;
        VkDescriptorPool p;
        vk::check(vkCreateDescriptorPool(ctx.device(), &dp, nullptr, &p), "vkCreateDescriptorPool");
        bark_pool = {ctx.device(), p, vkDestroyDescriptorPool};
        bark_arrays.resize(count);
        bark_library = have ? lib : nullptr;
        ensure_bark(0);
    }

    // Configurations go to the device on first use (or all at once: prepare_bark()).
    BarkArray& ensure_bark(std::size_t c) {
        BarkArray& a = bark_arrays[c];
        if (!a.image.get()) upload_bark_array(a, bark_library ? &bark_library->configs[c] : nullptr);
        return a;
    }

    void upload_bark_array(BarkArray& out, const texture::BarkConfig* config) {
        const std::uint8_t white[4] = {255, 255, 255, 255};
        std::uint32_t size = 1, layers = 1;
        if (config) {
            size = static_cast<std::uint32_t>(config->params.tile_size);
            out.layers_per_set = static_cast<std::uint32_t>(config->layers_per_set);
            layers = static_cast<std::uint32_t>(config->texels.size() / config->tile_bytes());
            out.params = glm::uvec4(config->params.colours, config->params.variants, 1, 0);
        }
        out.image = upload_srgb(config ? config->texels.data() : white, size, layers, true);
        VkDescriptorSetLayout bl = bark_layout.get();
        VkDescriptorSetAllocateInfo ai{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
        ai.descriptorPool = bark_pool.get();
        ai.descriptorSetCount = 1;
        ai.pSetLayouts = &bl;
        vk::check(vkAllocateDescriptorSets(ctx.device(), &ai, &out.set), "vkAllocateDescriptorSets");
        VkDescriptorImageInfo ii{bark_sampler.get(), out.image.view(), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
        VkWriteDescriptorSet w{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
        w.dstSet = out.set;
        w.dstBinding = 0;
        w.descriptorCount = 1;
        w.descriptorType = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
        w.pImageInfo = &ii;
        vkUpdateDescriptorSets(ctx.device(), 1, &w, 0, nullptr);
    }

    // The leaf cloud (vertex and index buffers), the leaf texture, the samplers, set 2.
    void upload_foliage(const model::Foliage* f) {
        VkSamplerCreateInfo si{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
        si.magFilter = si.minFilter = VK_FILTER_LINEAR;
        si.mipmapMode = VK_SAMPLER_MIPMAP_MODE_LINEAR;
        si.addressModeU = si.addressModeV = si.addressModeW = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
        si.maxLod = VK_LOD_CLAMP_NONE;
        VkSampler sampler;
        vk::check(vkCreateSampler(ctx.device(), &si, nullptr, &sampler), "vkCreateSampler");
        leaf_sampler = {ctx.device(), sampler, vkDestroySampler};
        // Impostor texels hold depth offsets (and a "no leaf" marker): never blended.
        si.magFilter = si.minFilter = VK_FILTER_NEAREST;
        si.mipmapMode = VK_SAMPLER_MIPMAP_MODE_NEAREST;
        si.maxLod = 0.0f;
        vk::check(vkCreateSampler(ctx.device(), &si, nullptr, &sampler), "vkCreateSampler");
        impostor_sampler = {ctx.device(), sampler, vkDestroySampler};
        if (!f || f->cloud.indices.empty()) return;
        std::vector<LeafVertex> v;
        for (std::size_t i = 0; i < f->cloud.positions.size(); ++i) v.push_back({f->cloud.positions[i], f->cloud.normals[i], f->cloud.uvs[i]});
        leaf_vertices = vk::Buffer(ctx, v.size() * sizeof(LeafVertex), VK_BUFFER_USAGE_VERTEX_BUFFER_BIT, true);
        std::memcpy(leaf_vertices.mapped(), v.data(), v.size() * sizeof(LeafVertex));
        leaf_indices = vk::Buffer(ctx, f->cloud.indices.size() * 4, VK_BUFFER_USAGE_INDEX_BUFFER_BIT, true);
        std::memcpy(leaf_indices.mapped(), f->cloud.indices.data(), f->cloud.indices.size() * 4);
        leaf_index_count = static_cast<std::uint32_t>(f->cloud.indices.size());
        cloud_radius = f->cloud.radius;
        if (f->texture_rgba8.size() != std::size_t(f->texture_size) * f->texture_size * 4 || f->texture_size == 0)
            throw std::invalid_argument("the leaf texture must be square RGBA");
        leaf_texture = upload_srgb(f->texture_rgba8.data(), f->texture_size, 1, false);
        VkDescriptorPoolSize size{VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 2};
        VkDescriptorPoolCreateInfo dp{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
        dp.maxSets = 1;
        dp.poolSizeCount = 1;
        dp.pPoolSizes = &size;
        VkDescriptorPool pool_handle;
        vk::check(vkCreateDescriptorPool(ctx.device(), &dp, nullptr, &pool_handle), "vkCreateDescriptorPool");
        foliage_pool = {ctx.device(), pool_handle, vkDestroyDescriptorPool};
        VkDescriptorSetLayout fl = foliage_layout.get();
        VkDescriptorSetAllocateInfo ai{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
        ai.descriptorPool = pool_handle;
        ai.descriptorSetCount = 1;
        ai.pSetLayouts = &fl;
        vk::check(vkAllocateDescriptorSets(ctx.device(), &ai, &foliage_set), "vkAllocateDescriptorSets");
        bake_pass = make_bake_pass();
        bake_pipeline = make_pipeline(bake_pass.get(), Config{1, false}, kLeavesBakeVert, kLeavesBakeVert_size, kLeavesBakeFrag,
                                      kLeavesBakeFrag_size, Vertices::Leaf, true, false, 1);
        ensure_impostors(128, kMaxImpostorDirections * model::kFoliageYawVariants);
    }

    vk::Unique<VkRenderPass> make_bake_pass() {
        VkAttachmentDescription att[2]{};
        att[0].format = kImpostorFormat;
        att[0].samples = VK_SAMPLE_COUNT_1_BIT;
        att[0].loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
        att[0].storeOp = VK_ATTACHMENT_STORE_OP_STORE;
        att[0].stencilLoadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
        att[0].stencilStoreOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
        att[0].initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
        att[0].finalLayout = VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL;
        att[1] = att[0];
        att[1].format = kDepthFormat;
        att[1].storeOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
        att[1].finalLayout = VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL;
        VkAttachmentReference colour_ref{0, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL};
        VkAttachmentReference depth_ref{1, VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL};
        VkSubpassDescription sp{};
        sp.pipelineBindPoint = VK_PIPELINE_BIND_POINT_GRAPHICS;
        sp.colorAttachmentCount = 1;
        sp.pColorAttachments = &colour_ref;
        sp.pDepthStencilAttachment = &depth_ref;
        VkSubpassDependency deps[2]{};
        deps[0].srcSubpass = VK_SUBPASS_EXTERNAL;
        deps[0].dstSubpass = 0;
        deps[0].srcStageMask = VK_PIPELINE_STAGE_FRAGMENT_SHADER_BIT | VK_PIPELINE_STAGE_LATE_FRAGMENT_TESTS_BIT;
        deps[0].dstStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT | VK_PIPELINE_STAGE_EARLY_FRAGMENT_TESTS_BIT;
        deps[0].srcAccessMask = VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT;
        deps[0].dstAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT | VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT;
        deps[1].srcSubpass = 0;
        deps[1].dstSubpass = VK_SUBPASS_EXTERNAL;
        deps[1].srcStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
        deps[1].dstStageMask = VK_PIPELINE_STAGE_FRAGMENT_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT;
        deps[1].srcAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
        deps[1].dstAccessMask = VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_TRANSFER_READ_BIT;
        VkRenderPassCreateInfo ri{VK_STRUCTURE_TYPE_RENDER_PASS_CREATE_INFO};
        ri.attachmentCount = 2;
        ri.pAttachments = att;
        ri.subpassCount = 1;
        ri.pSubpasses = &sp;
        ri.dependencyCount = 2;
        ri.pDependencies = deps;
        VkRenderPass rp;
        vk::check(vkCreateRenderPass(ctx.device(), &ri, nullptr, &rp), "vkCreateRenderPass");
        return {ctx.device(), rp, vkDestroyRenderPass};
    }

    // The impostor array (size² × layers), one framebuffer a layer, and set 2 pointing at it.
    void ensure_impostors(std::uint32_t size, std::uint32_t layers) {
        if (impostor_image.get() && impostor_size == size && impostor_layers == layers) return;
        impostor_framebuffers.clear();
        impostor_views.clear();
        impostor_size = size;
        impostor_layers = layers;
        bake_valid = false;
        impostor_image = vk::Image(ctx, {kImpostorFormat, size, size,
                                         VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT,
                                         VK_SAMPLE_COUNT_1_BIT, VK_IMAGE_ASPECT_COLOR_BIT, 1, layers, true});
        impostor_depth = vk::Image(ctx, {kDepthFormat, size, size, VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT, VK_SAMPLE_COUNT_1_BIT,
                                         VK_IMAGE_ASPECT_DEPTH_BIT});
        for (std::uint32_t l = 0; l < layers; ++l) {
            VkImageViewCreateInfo vi{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
            vi.image = impostor_image.get();
            vi.viewType = VK_IMAGE_VIEW_TYPE_2D;
            vi.format = kImpostorFormat;
            vi.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, l, 1};
            VkImageView view;
            vk::check(vkCreateImageView(ctx.device(), &vi, nullptr, &view), "vkCreateImageView");
            impostor_views.emplace_back(ctx.device(), view, vkDestroyImageView);
            const VkImageView att[2] = {view, impostor_depth.view()};
            VkFramebufferCreateInfo fi{VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO};
            fi.renderPass = bake_pass.get();
            fi.attachmentCount = 2;
            fi.pAttachments = att;
            fi.width = fi.height = size;
            fi.layers = 1;
            VkFramebuffer fb;
            vk::check(vkCreateFramebuffer(ctx.device(), &fi, nullptr, &fb), "vkCreateFramebuffer");
            impostor_framebuffers.emplace_back(ctx.device(), fb, vkDestroyFramebuffer);
        }
        // Until the first bake the array is undefined: clear it so set 2 is always valid.
        ctx.submit_and_wait([&](VkCommandBuffer cmd) {
            VkImageMemoryBarrier b{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER};
            b.srcQueueFamilyIndex = b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
            b.image = impostor_image.get();
            b.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, layers};
            b.oldLayout = VK_IMAGE_LAYOUT_UNDEFINED;
            b.newLayout = VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL;
            b.dstAccessMask = VK_ACCESS_SHADER_READ_BIT;
            vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, VK_PIPELINE_STAGE_FRAGMENT_SHADER_BIT, 0, 0, nullptr, 0, nullptr, 1, &b);
        });
        VkDescriptorImageInfo ii[2] = {{leaf_sampler.get(), leaf_texture.view(), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL},
                                       {impostor_sampler.get(), impostor_image.view(), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL}};
        VkWriteDescriptorSet w[2]{};
        for (std::uint32_t i = 0; i < 2; ++i) {
            w[i].sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET;
            w[i].dstSet = foliage_set;
            w[i].dstBinding = i;
            w[i].descriptorCount = 1;
            w[i].descriptorType = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
            w[i].pImageInfo = &ii[i];
        }
        vkUpdateDescriptorSets(ctx.device(), 2, w, 0, nullptr);
    }

    vk::Unique<VkRenderPass> make_pass(Config c) {
        std::vector<VkAttachmentDescription> att;
        std::vector<VkAttachmentReference> colour_refs;
        const auto samples = static_cast<VkSampleCountFlagBits>(c.samples);
        auto colour = [&](VkFormat f, bool store) {
            VkAttachmentDescription a{};
            a.format = f;
            a.samples = samples;
            a.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
            a.storeOp = store ? VK_ATTACHMENT_STORE_OP_STORE : VK_ATTACHMENT_STORE_OP_DONT_CARE;
            a.stencilLoadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
            a.stencilStoreOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
            a.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
            a.finalLayout = store ? VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL : VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
            colour_refs.push_back({static_cast<std::uint32_t>(att.size()), VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL});
            att.push_back(a);
        };
        colour(kColourFormat, !c.resolves());
        if (c.aux) {
            colour(kDistanceFormat, true);
            colour(kIdFormat, true);
        }
        VkAttachmentDescription d{};
        d.format = kDepthFormat;
        d.samples = samples;
        d.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
        d.storeOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
        d.stencilLoadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
        d.stencilStoreOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
        d.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
        d.finalLayout = VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL;
        VkAttachmentReference depth_ref{static_cast<std::uint32_t>(att.size()), VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL};
        att.push_back(d);
        VkAttachmentReference resolve_ref{};
        if (c.resolves()) {
            VkAttachmentDescription r{};
            r.format = kColourFormat;
            r.samples = VK_SAMPLE_COUNT_1_BIT;
            r.loadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
            r.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
            r.stencilLoadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
            r.stencilStoreOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
            r.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
            r.finalLayout = VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
            resolve_ref = {static_cast<std::uint32_t>(att.size()), VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL};
            att.push_back(r);
        }
        VkSubpassDescription sp{};
        sp.pipelineBindPoint = VK_PIPELINE_BIND_POINT_GRAPHICS;
        sp.colorAttachmentCount = static_cast<std::uint32_t>(colour_refs.size());
        sp.pColorAttachments = colour_refs.data();
        sp.pResolveAttachments = c.resolves() ? &resolve_ref : nullptr;
        sp.pDepthStencilAttachment = &depth_ref;
        VkSubpassDependency deps[2]{};
        deps[0].srcSubpass = VK_SUBPASS_EXTERNAL;
        deps[0].dstSubpass = 0;
        deps[0].srcStageMask = VK_PIPELINE_STAGE_TRANSFER_BIT;
        deps[0].dstStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT | VK_PIPELINE_STAGE_EARLY_FRAGMENT_TESTS_BIT;
        deps[0].srcAccessMask = VK_ACCESS_TRANSFER_READ_BIT;
        deps[0].dstAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT | VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT;
        deps[1].srcSubpass = 0;
        deps[1].dstSubpass = VK_SUBPASS_EXTERNAL;
        deps[1].srcStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
        deps[1].dstStageMask = VK_PIPELINE_STAGE_TRANSFER_BIT;
        deps[1].srcAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
        deps[1].dstAccessMask = VK_ACCESS_TRANSFER_READ_BIT;
        VkRenderPassCreateInfo ri{VK_STRUCTURE_TYPE_RENDER_PASS_CREATE_INFO};
        ri.attachmentCount = static_cast<std::uint32_t>(att.size());
        ri.pAttachments = att.data();
        ri.subpassCount = 1;
        ri.pSubpasses = &sp;
        ri.dependencyCount = 2;
        ri.pDependencies = deps;
        VkRenderPass rp;
        vk::check(vkCreateRenderPass(ctx.device(), &ri, nullptr, &rp), "vkCreateRenderPass");
        return {ctx.device(), rp, vkDestroyRenderPass};
    }

    enum class Vertices { None, Element, Leaf };
    vk::Unique<VkPipeline> make_pipeline(VkRenderPass pass, Config c, const unsigned char* vs, std::size_t vs_size,
                                         const unsigned char* fs, std::size_t fs_size, Vertices layout_kind, bool depth_write,
                                         bool tessellated = false, std::uint32_t colour_attachments = 0) {
        const bool mesh = layout_kind != Vertices::None;
        auto vm = module(vs, vs_size), fm = module(fs, fs_size);
        vk::Unique<VkShaderModule> cm, em;
        if (tessellated) {
            cm = module(kBranchTesc, kBranchTesc_size);
            em = module(kBranchTese, kBranchTese_size);
        }
        VkPipelineShaderStageCreateInfo stages[4]{};
        for (auto& st : stages) {
            st.sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO;
            st.pName = "main";
        }
        stages[0].stage = VK_SHADER_STAGE_VERTEX_BIT;
        stages[0].module = vm.get();
        stages[1].stage = VK_SHADER_STAGE_FRAGMENT_BIT;
        stages[1].module = fm.get();
        stages[2].stage = VK_SHADER_STAGE_TESSELLATION_CONTROL_BIT;
        stages[2].module = cm.get();
        stages[3].stage = VK_SHADER_STAGE_TESSELLATION_EVALUATION_BIT;
        stages[3].module = em.get();
        const bool leaf_mesh = layout_kind == Vertices::Leaf;
        VkVertexInputBindingDescription binding{0, leaf_mesh ? std::uint32_t(sizeof(LeafVertex)) : std::uint32_t(sizeof(Vertex)),
                                                VK_VERTEX_INPUT_RATE_VERTEX};
        VkVertexInputAttributeDescription attrs[5] = {
            {0, 0, VK_FORMAT_R32G32B32_SFLOAT, offsetof(Vertex, position)},
            {1, 0, VK_FORMAT_R32G32B32_SFLOAT, offsetof(Vertex, normal)},
            {2, 0, VK_FORMAT_R32G32_SFLOAT, offsetof(Vertex, uv)},
            {3, 0, VK_FORMAT_R16G16B16A16_UINT, offsetof(Vertex, joints)},
            {4, 0, VK_FORMAT_R32G32B32A32_SFLOAT, offsetof(Vertex, weights)}};
        static_assert(offsetof(LeafVertex, position) == offsetof(Vertex, position) && offsetof(LeafVertex, normal) == offsetof(Vertex, normal) &&
                      offsetof(LeafVertex, uv) == offsetof(Vertex, uv));
        VkPipelineVertexInputStateCreateInfo vi{VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO};
        if (mesh) {
            vi.vertexBindingDescriptionCount = 1;
            vi.pVertexBindingDescriptions = &binding;
            vi.vertexAttributeDescriptionCount = leaf_mesh ? 3u : 5u;
            vi.pVertexAttributeDescriptions = attrs;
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
        // Element quads are wound counter-clockwise seen from outside; the projection flips
        // y for Vulkan, which keeps that winding counter-clockwise on screen.
        rs.cullMode = layout_kind == Vertices::Element ? VK_CULL_MODE_BACK_BIT : VK_CULL_MODE_NONE;  // leaves: both sides
        rs.frontFace = VK_FRONT_FACE_COUNTER_CLOCKWISE;
        rs.lineWidth = 1.0f;
        VkPipelineMultisampleStateCreateInfo ms{VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO};
        ms.rasterizationSamples = static_cast<VkSampleCountFlagBits>(c.samples);
        VkPipelineDepthStencilStateCreateInfo ds{VK_STRUCTURE_TYPE_PIPELINE_DEPTH_STENCIL_STATE_CREATE_INFO};
        // Without depth writes: the background (the sky, at the far plane), drawn last and
        // shaded only where nothing else is.
        ds.depthTestEnable = VK_TRUE;
        ds.depthWriteEnable = depth_write;
        ds.depthCompareOp = depth_write ? VK_COMPARE_OP_LESS : VK_COMPARE_OP_LESS_OR_EQUAL;
        VkPipelineColorBlendAttachmentState blend[3]{};
        // Identical states (independentBlend is optional); single-channel targets ignore
        // the extra components.
        for (auto& b : blend) b.colorWriteMask = 0xf;
        VkPipelineColorBlendStateCreateInfo cb{VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO};
        cb.attachmentCount = colour_attachments ? colour_attachments : (c.aux ? 3u : 1u);
        cb.pAttachments = blend;
        VkDynamicState dyn[2] = {VK_DYNAMIC_STATE_VIEWPORT, VK_DYNAMIC_STATE_SCISSOR};
        VkPipelineDynamicStateCreateInfo dy{VK_STRUCTURE_TYPE_PIPELINE_DYNAMIC_STATE_CREATE_INFO};
        dy.dynamicStateCount = 2;
        dy.pDynamicStates = dyn;
        VkGraphicsPipelineCreateInfo gi{VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO};
        gi.stageCount = tessellated ? 4u : 2u;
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
        gi.layout = layout.get();
        gi.renderPass = pass;
        VkPipeline p;
        vk::check(vkCreateGraphicsPipelines(ctx.device(), VK_NULL_HANDLE, 1, &gi, nullptr, &p), "vkCreateGraphicsPipelines");
        return {ctx.device(), p, vkDestroyPipeline};
    }

    Pipelines& pipelines_for(Config c) {
        auto it = pipelines.find(c);
        if (it != pipelines.end()) return it->second;
        Pipelines p;
        p.pass = make_pass(c);
        const bool a = c.aux;
        p.sky = make_pipeline(p.pass.get(), c, kSkyVert, kSkyVert_size, a ? kSkyFragAux : kSkyFrag,
                              a ? kSkyFragAux_size : kSkyFrag_size, Vertices::None, false);
        p.ground = make_pipeline(p.pass.get(), c, kGroundVert, kGroundVert_size, a ? kGroundFragAux : kGroundFrag,
                                 a ? kGroundFragAux_size : kGroundFrag_size, Vertices::None, true);
        p.branch = make_pipeline(p.pass.get(), c, kBranchVert, kBranchVert_size, a ? kBranchFragAux : kBranchFrag,
                                 a ? kBranchFragAux_size : kBranchFrag_size, Vertices::Element, true);
        if (ctx.info().tessellation)
            p.branch_tess = make_pipeline(p.pass.get(), c, kBranchTessVert, kBranchTessVert_size, a ? kBranchFragAux : kBranchFrag,
                                          a ? kBranchFragAux_size : kBranchFrag_size, Vertices::Element, true, true);
        if (leaf_index_count) {
            p.leaves = make_pipeline(p.pass.get(), c, kLeavesVert, kLeavesVert_size, a ? kLeavesFragAux : kLeavesFrag,
                                     a ? kLeavesFragAux_size : kLeavesFrag_size, Vertices::Leaf, true);
            p.impostor = make_pipeline(p.pass.get(), c, kImpostorVert, kImpostorVert_size, a ? kImpostorFragAux : kImpostorFrag,
                                       a ? kImpostorFragAux_size : kImpostorFrag_size, Vertices::None, true);
        }
        return pipelines.emplace(c, std::move(p)).first->second;
    }

    void ensure_targets(std::uint32_t w, std::uint32_t h, Config c, VkRenderPass pass) {
        if (targets.framebuffer && targets.width == w && targets.height == h && targets.config.samples == c.samples &&
            targets.config.aux == c.aux)
            return;
        targets = Targets{};
        targets.width = w;
        targets.height = h;
        targets.config = c;
        const auto s = static_cast<VkSampleCountFlagBits>(c.samples);
        const VkImageUsageFlags attach = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT;
        std::vector<VkImageView> views;
        targets.colour = vk::Image(ctx, {kColourFormat, w, h, attach | (c.resolves() ? VkImageUsageFlags(0) : VkImageUsageFlags(VK_IMAGE_USAGE_TRANSFER_SRC_BIT)), s});
        views.push_back(targets.colour.view());
        if (c.aux) {
            targets.distance = vk::Image(ctx, {kDistanceFormat, w, h, attach | VK_IMAGE_USAGE_TRANSFER_SRC_BIT, s});
            targets.id = vk::Image(ctx, {kIdFormat, w, h, attach | VK_IMAGE_USAGE_TRANSFER_SRC_BIT, s});
            views.push_back(targets.distance.view());
            views.push_back(targets.id.view());
        }
        targets.depth = vk::Image(ctx, {kDepthFormat, w, h, VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT, s, VK_IMAGE_ASPECT_DEPTH_BIT});
        views.push_back(targets.depth.view());
        if (c.resolves()) {
            targets.resolve = vk::Image(ctx, {kColourFormat, w, h, attach | VK_IMAGE_USAGE_TRANSFER_SRC_BIT, VK_SAMPLE_COUNT_1_BIT});
            views.push_back(targets.resolve.view());
        }
        VkFramebufferCreateInfo fi{VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO};
        fi.renderPass = pass;
        fi.attachmentCount = static_cast<std::uint32_t>(views.size());
        fi.pAttachments = views.data();
        fi.width = w;
        fi.height = h;
        fi.layers = 1;
        VkFramebuffer fb;
        vk::check(vkCreateFramebuffer(ctx.device(), &fi, nullptr, &fb), "vkCreateFramebuffer");
        targets.framebuffer = {ctx.device(), fb, vkDestroyFramebuffer};
        const VkDeviceSize px = VkDeviceSize(w) * h;
        targets.colour_read = vk::Buffer(ctx, px * 8, VK_BUFFER_USAGE_TRANSFER_DST_BIT, true);
        if (c.aux) {
            targets.distance_read = vk::Buffer(ctx, px * 4, VK_BUFFER_USAGE_TRANSFER_DST_BIT, true);
            targets.id_read = vk::Buffer(ctx, px * 4, VK_BUFFER_USAGE_TRANSFER_DST_BIT, true);
        }
    }

    void write_uniforms(const FrameParams& p) {
        FrameUniforms u{};
        u.view_proj = p.camera.proj * p.camera.view;
        u.inv_view_proj = glm::inverse(u.view_proj);
        u.camera_pos = glm::vec4(p.camera.position, 1.0f);
        u.sun_dir = glm::vec4(p.light.sun_direction, p.light.sun_intensity);
        u.sun_colour = glm::vec4(p.light.sun_colour, 0.0f);
        u.sky_colour = glm::vec4(p.light.sky_colour, p.light.ambient);
        u.horizon_colour = glm::vec4(p.light.horizon_colour, p.light.haze);
        u.ground = glm::vec4(p.light.ground_colour, p.far_m * 0.9f);
        // Bark: the scene's configuration, and per species the first layer of its exemplar
        // (or of the scene's exemplar for every species).
        const BarkArray& ba = ensure_bark(std::size_t(p.bark_config));
        for (std::size_t i = 0; i < 16; ++i) {
            const int ex = p.bark_exemplar >= 0 ? p.bark_exemplar : (i < species_exemplar.size() ? species_exemplar[i] : 0);
            u.bark[i] = glm::vec4(glm::vec3(bark[i]), static_cast<float>(std::uint32_t(std::max(ex, 0)) * ba.layers_per_set));
        }
        u.bark_params = ba.params;
        u.bark_params.w = static_cast<std::uint32_t>(p.bark_diagnostic);
        for (std::size_t i = 0; i < 16; ++i) u.leaf[i] = leaf[i];
        // Impostor bake directions: the camera's central direction, or the directions through
        // a 3×3 grid of points across the view (NDC ±2/3 and 0).
        const std::uint32_t dirs = p.impostor_directions == 1 ? 1u : kMaxImpostorDirections;
        for (std::uint32_t i = 0; i < dirs; ++i) {
            const glm::vec2 ndc = dirs == 1 ? glm::vec2(0.0f) : glm::vec2(float(i % 3) - 1.0f, float(i / 3) - 1.0f) * (2.0f / 3.0f);
            const glm::vec4 far_point = u.inv_view_proj * glm::vec4(ndc, 1.0f, 1.0f);
            u.impostor_dirs[i] = glm::vec4(glm::normalize(glm::vec3(far_point) / far_point.w - p.camera.position), 0.0f);
        }
        u.impostor_params = glm::uvec4(dirs, model::kFoliageYawVariants, p.foliage == scene::FoliageMode::Billboard ? 1u : 0u, 0u);
        u.cloud = glm::vec4(cloud_radius, 0.0f, 0.0f, 0.0f);
        std::memset(&bake_key, 0, sizeof bake_key);
        for (std::size_t i = 0; i < 9; ++i) bake_key.dirs[i] = u.impostor_dirs[i];
        bake_key.sun_dir = u.sun_dir;
        bake_key.sun_colour = u.sun_colour;
        bake_key.sky_colour = u.sky_colour;
        bake_key.ground = u.ground;
        bake_key.params = glm::uvec4(u.impostor_params.x, u.impostor_params.y, impostor_size, impostor_layers);
        std::memcpy(uniforms.mapped(), &u, sizeof u);
    }
};

ForestRenderer::ForestRenderer(vk::Context& ctx, const model::ElementSet& elements, const model::SpeciesLibrary& species,
                               const texture::BarkLibrary* bark, const model::Foliage* foliage)
    : ctx_(ctx), impl_(std::make_unique<Impl>(ctx)) {
    impl_->upload_meshes(elements);
    impl_->create_layout();
    impl_->upload_bark(bark);
    impl_->upload_foliage(foliage);
    if (bark && !bark->empty()) {
        impl_->bark_names = bark->names;
        for (const auto& c : bark->configs) impl_->bark_configs.push_back(c.params);
    }
    for (std::size_t i = 0; i < species.species().size() && i < 16; ++i) {
        const auto& sp = species.species()[i];
        int first_layer = 0;  // the exemplar's index
        if (bark && !bark->empty()) {
            first_layer = bark->find(sp.bark_exemplar);
            if (first_layer < 0) throw std::invalid_argument("species '" + sp.name + "' names bark exemplar '" + sp.bark_exemplar + "', which is not loaded");
        }
        impl_->bark[i] = glm::vec4(sp.bark_colour, 0.0f);
        impl_->leaf[i] = glm::vec4(sp.leaf_colour, 0.0f);
        impl_->species_exemplar.push_back(first_layer);
    }
    // Create and warm every pipeline of both configurations with a real draw: lavapipe
    // compiles shaders on first use (~17 ms a pipeline), which must not land on a request.
    // The warm-up frame is one element of every mesh, just in front of the camera, so the
    // plain and the tessellation pipelines both draw.
    model::Tree tree;
    std::vector<model::TreePlacement> placement(1);
    for (std::uint32_t e = 0; e < elements.size(); ++e) {
        model::ElementInstance inst;
        inst.element = e;
        tree.instances.push_back(inst);
    }
    tree.trunk_radius_m = 0.1f;
    for (std::uint32_t e = 0; e < elements.size(); ++e)
        if (!elements[e].foliage_anchors.empty()) {
            tree.foliage.push_back({e, 0, 1.0f});
            break;
        }
    const std::vector<model::Tree> trees{tree};
    model::FrameInstances warm;
    warm.pose(elements, {trees, placement, {}, {}, 0.0f});
    FrameParams p;
    p.width = p.height = 32;
    p.camera.position = glm::vec3(0.0f, 0.2f, -1.0f);
    p.camera.view = glm::lookAt(p.camera.position, glm::vec3(0.0f, 0.2f, 0.0f), glm::vec3(0.0f, 1.0f, 0.0f));
    p.camera.proj = glm::perspective(1.0f, 1.0f, 0.05f, 100.0f);
    p.light.sun_direction = glm::vec3(0, 1, 0);
    FrameStats s;
    for (const Config c : {Config{4, false}, Config{1, true}, Config{1, false}}) {
        p.msaa = c.samples;
        p.aux = c.aux;
        p.tessellate = false;
        p.foliage = scene::FoliageMode::Geometry;
        render(warm, p, s);
        p.foliage = scene::FoliageMode::Impostor;
        render(warm, p, s);
        if (ctx_.info().tessellation) {
            p.tessellate = true;
            p.tess = default_tessellation(ctx_.info());
            p.tess.max_level = std::max(2.0f, p.tess.max_level);
            model::LodView all;
            all.camera = p.camera.position;
            all.lod_distance = 1000.0f;
            warm.cull(elements, all);
            render(warm, p, s);
            warm.pose(elements, {trees, placement, {}, {}, 0.0f});
        }
    }
}

ForestRenderer::~ForestRenderer() = default;

FrameParams::Lod default_lod(const vk::DeviceInfo& device) {
    FrameParams::Lod l;
    l.coarse_px = device.is_cpu ? 6.0f : 3.0f;
    l.cull_px = device.is_cpu ? 1.0f : 0.25f;
    return l;
}

model::LodView lod_view(const FrameParams& p) {
    model::LodView v;
    v.camera = p.camera.position;
    v.lod_distance = p.tessellate ? p.tess.lod_distance : 0.0f;
    v.focal_px = 0.5f * float(p.height) * std::abs(p.camera.proj[1][1]);
    v.coarse_px = p.lod.coarse_px;
    v.cull_px = p.lod.cull_px;
    v.frustum = p.lod.frustum;
    // Gribb–Hartmann planes of clip = P·V, Vulkan clip space: −w ≤ x, y ≤ w, 0 ≤ z ≤ w.
    const glm::mat4 m = p.camera.proj * p.camera.view;
    const glm::vec4 r0(m[0][0], m[1][0], m[2][0], m[3][0]), r1(m[0][1], m[1][1], m[2][1], m[3][1]),
        r2(m[0][2], m[1][2], m[2][2], m[3][2]), r3(m[0][3], m[1][3], m[2][3], m[3][3]);
    const glm::vec4 planes[6] = {r3 + r0, r3 - r0, r3 + r1, r3 - r1, r2, r3 - r2};
    for (int i = 0; i < 6; ++i) v.planes[i] = planes[i] / glm::length(glm::vec3(planes[i]));
    return v;
}

std::uint32_t ForestRenderer::leaf_triangles() const { return impl_->leaf_index_count / 3; }

model::TessellationParams default_tessellation(const vk::DeviceInfo& device) {
    model::TessellationParams t;
    if (device.is_cpu) {
        t.max_level = 4.0f;
        t.full_detail_distance = 3.0f;
        t.half_distance = 4.0f;
        t.lod_distance = 12.0f;
    } else {
        t.max_level = 16.0f;
        t.full_detail_distance = 8.0f;
        t.half_distance = 12.0f;
        t.lod_distance = 60.0f;
    }
    t.max_level = std::min(t.max_level, static_cast<float>(device.limits.maxTessellationGenerationLevel));
    if (!device.tessellation) t.max_level = 1.0f;
    return t;
}

std::vector<std::uint16_t> ForestRenderer::read_impostor(std::uint32_t layer, std::uint32_t& size) {
    Impl& m = *impl_;
    size = m.impostor_size;
    if (!m.impostor_image.get() || layer >= m.impostor_layers) throw std::invalid_argument("no such impostor layer");
    vk::Buffer read(ctx_, VkDeviceSize(size) * size * 8, VK_BUFFER_USAGE_TRANSFER_DST_BIT, true);
    ctx_.submit_and_wait([&](VkCommandBuffer cmd) {
        VkImageMemoryBarrier b{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER};
        b.srcQueueFamilyIndex = b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
        b.image = m.impostor_image.get();
        b.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, layer, 1};
        b.oldLayout = VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL;
        b.newLayout = VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
        b.srcAccessMask = VK_ACCESS_SHADER_READ_BIT;
        b.dstAccessMask = VK_ACCESS_TRANSFER_READ_BIT;
        vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_FRAGMENT_SHADER_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT, 0, 0, nullptr, 0, nullptr, 1, &b);
        VkBufferImageCopy r{};
        r.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, layer, 1};
        r.imageExtent = {size, size, 1};
        vkCmdCopyImageToBuffer(cmd, m.impostor_image.get(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, read.get(), 1, &r);
        std::swap(b.oldLayout, b.newLayout);
        b.srcAccessMask = VK_ACCESS_TRANSFER_READ_BIT;
        b.dstAccessMask = VK_ACCESS_SHADER_READ_BIT;
        vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_FRAGMENT_SHADER_BIT, 0, 0, nullptr, 0, nullptr, 1, &b);
    });
    std::vector<std::uint16_t> out(std::size_t(size) * size * 4);
    std::memcpy(out.data(), read.mapped(), out.size() * 2);
    return out;
}

void ForestRenderer::prepare_bark() {
    for (std::size_t c = 0; c < impl_->bark_arrays.size(); ++c) impl_->ensure_bark(c);
}

void ForestRenderer::resolve_bark(const scene::SceneSpec::Bark& bark, FrameParams& p) const {
    const Impl& m = *impl_;
    p.bark_config = 0;
    p.bark_exemplar = -1;
    if (!bark.exemplar.empty()) {
        const auto it = std::find(m.bark_names.begin(), m.bark_names.end(), bark.exemplar);
        if (it == m.bark_names.end()) {
            std::string known;
            for (const auto& n : m.bark_names) known += (known.empty() ? "" : ", ") + n;
            throw scene::SceneError("/bark/exemplar", "unknown bark exemplar '" + bark.exemplar + "' (loaded: " +
                                                          (known.empty() ? "none" : known) + ")");
        }
        p.bark_exemplar = static_cast<int>(it - m.bark_names.begin());
    }
    if (bark.tile_size == 0 && bark.edge_colours == 0) return;
    if (m.bark_configs.empty())
        throw scene::SceneError(bark.tile_size ? "/bark/tile_size" : "/bark/edge_colors", "no bark tiles are loaded");
    const int size = bark.tile_size ? bark.tile_size : m.bark_configs[0].tile_size;
    const int colours = bark.edge_colours ? bark.edge_colours : m.bark_configs[0].colours;
    for (std::size_t i = 0; i < m.bark_configs.size(); ++i)
        if (m.bark_configs[i].tile_size == size && m.bark_configs[i].colours == colours) {
            p.bark_config = static_cast<int>(i);
            return;
        }
    std::string known;
    for (const auto& c : m.bark_configs)
        known += (known.empty() ? "" : ", ") + std::to_string(c.tile_size) + " px × " + std::to_string(c.colours);
    throw scene::SceneError(bark.tile_size ? "/bark/tile_size" : "/bark/edge_colors",
                            "no bark tiles of " + std::to_string(size) + " px with " + std::to_string(colours) +
                                " edge colours are loaded (loaded: " + known + ")");
}

RenderedImage ForestRenderer::render(const model::FrameInstances& frame, const FrameParams& p, FrameStats& stats) {
    Impl& m = *impl_;
    if (p.width == 0 || p.height == 0 || p.width > kMaxImageSide || p.height > kMaxImageSide)
        throw std::invalid_argument("image size must be 1 to " + std::to_string(kMaxImageSide) + " pixels a side");
    if (p.msaa != 1 && p.msaa != 4) throw std::invalid_argument("msaa must be 1 or 4");
    if (p.bark_config < 0 || std::size_t(p.bark_config) >= m.bark_arrays.size())
        throw std::invalid_argument("bark configuration " + std::to_string(p.bark_config) + " is not loaded");
    const auto& inst = frame.instances();
    const auto& pal = frame.palette();
    if (inst.size() > kMaxInstancesPerFrame || pal.size() > kMaxJointsPerFrame)
        throw std::invalid_argument("the frame has " + std::to_string(inst.size()) + " element instances and " +
                                    std::to_string(pal.size()) + " joints, more than the " + std::to_string(kMaxInstancesPerFrame) +
                                    " and " + std::to_string(kMaxJointsPerFrame) + " one frame can hold");
    const Config config{p.msaa, p.aux && p.msaa == 1};
    Pipelines& pipes = m.pipelines_for(config);
    m.ensure_targets(p.width, p.height, config, pipes.pass.get());

    auto t0 = Clock::now();
    m.ensure_buffers(inst.size(), pal.size(), frame.foliage().size());
    if (!inst.empty()) std::memcpy(m.instances.mapped(), inst.data(), inst.size() * sizeof(model::InstanceData));
    if (!pal.empty()) std::memcpy(m.palette.mapped(), pal.data(), pal.size() * sizeof(model::JointPose));
    const auto& clouds = frame.foliage();
    const bool leaves = !clouds.empty() && m.leaf_index_count > 0 && p.foliage != scene::FoliageMode::None;
    if (leaves) std::memcpy(m.clouds.mapped(), clouds.data(), clouds.size() * sizeof(model::FoliageData));
    const bool impostors = leaves && p.foliage != scene::FoliageMode::Geometry;
    bool bake = false;
    const std::uint32_t bake_layers = (p.impostor_directions == 1 ? 1u : kMaxImpostorDirections) * model::kFoliageYawVariants;
    if (impostors) {
        if (p.impostor_size < 16 || p.impostor_size > 1024) throw std::invalid_argument("impostor size must be 16 to 1024 texels");
        m.ensure_impostors(p.impostor_size, bake_layers);
    }
    m.write_uniforms(p);
    if (impostors) {
        bake = !(m.bake_valid && m.bake_key == m.last_bake);
        m.last_bake = m.bake_key;
        m.bake_valid = true;
    }
    stats.upload_ms = ms_since(t0);

    const scene::Batching batching = p.batching;
    const bool tessellate = p.tessellate && pipes.branch_tess && p.tess.max_level > 1.0f;
    stats.device = ctx_.info().name;
    stats.driver = ctx_.info().driver;
    stats.batching = batching == scene::Batching::Instanced ? "instanced" : "per_element";
    stats.instances = inst.size();
    stats.mesh_bytes = m.mesh_bytes;
    stats.triangles = 1 + 2;
    stats.tessellated_instances = 0;
    stats.patches = 0;
    stats.foliage_clouds = leaves ? clouds.size() : 0;
    stats.impostor_layers = bake ? bake_layers : 0;
    stats.foliage_triangles = !leaves ? 0 : impostors ? 2 * std::uint64_t(clouds.size()) : std::uint64_t(clouds.size()) * (m.leaf_index_count / 3);
    // Every record is in exactly one of near / far / coarse / culled (FrameInstances::cull;
    // pose() alone puts all in far). Without tessellation the near ones draw plain.
    enum class Lod { Full, Patches, Coarse };
    const auto& far = frame.far_ranges();
    const auto& near = frame.near_ranges();
    const auto& coarse = frame.coarse_ranges();
    std::uint64_t plain_triangles = 0;
    stats.coarse_instances = 0;
    stats.culled_instances = frame.culled();
    auto count_draws = [&](const std::vector<model::ElementRange>& ranges, Lod lod) {
        for (std::size_t e = 0; e < ranges.size() && e < m.meshes.size(); ++e) {
            const std::uint32_t n = ranges[e].count;
            if (!n) continue;
            const auto& mesh = m.meshes[e];
            if (lod == Lod::Patches) {
                stats.tessellated_instances += n;
                stats.patches += std::uint64_t(mesh.quads) * n;
            } else {
                plain_triangles += std::uint64_t((lod == Lod::Coarse ? mesh.coarse_index_count : mesh.index_count) / 3) * n;
                if (lod == Lod::Coarse) stats.coarse_instances += n;
            }
        }
    };
    count_draws(far, Lod::Full);
    count_draws(near, tessellate ? Lod::Patches : Lod::Full);
    count_draws(coarse, Lod::Coarse);
    const TessellationConstants tc{p.tess.max_level, p.tess.alpha, p.tess.full_detail_distance, p.tess.half_distance,
                                   p.tess.lod_distance};
    const bool query = static_cast<bool>(m.stats_pool);

    Targets& t = m.targets;
    t0 = Clock::now();
    const bool timed = static_cast<bool>(m.time_pool);
    double record_ms = 0.0;
    // Draw calls as recorded: every vkCmdDraw* of the frame goes through these two.
    std::uint32_t recorded_draws = 0;
    auto cmd_draw = [&](VkCommandBuffer cmd, std::uint32_t vertices, std::uint32_t instances) {
        vkCmdDraw(cmd, vertices, instances, 0, 0);
        ++recorded_draws;
    };
    auto cmd_draw_indexed = [&](VkCommandBuffer cmd, std::uint32_t indices, std::uint32_t instances, std::uint32_t first_index,
                                std::int32_t vertex_offset, std::uint32_t first_instance) {
        vkCmdDrawIndexed(cmd, indices, instances, first_index, vertex_offset, first_instance);
        ++recorded_draws;
    };
    ctx_.submit_and_wait([&](VkCommandBuffer cmd) {
        const auto record_start = Clock::now();
        if (query) vkCmdResetQueryPool(cmd, m.stats_pool.get(), 0, 1);
        if (timed) {
            vkCmdResetQueryPool(cmd, m.time_pool.get(), 0, 3);
            vkCmdWriteTimestamp(cmd, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, m.time_pool.get(), 0);
        }
        const VkDescriptorSet sets[3] = {m.set, m.bark_arrays[std::size_t(p.bark_config)].set, m.foliage_set};
        const std::uint32_t set_count = m.foliage_set ? 3u : 2u;
        if (bake) {
            // Bake (method §6): the leaf cloud at the origin, once a direction and yaw variant.
            VkClearValue bc[2]{};
            bc[0].color = {{0.0f, 0.0f, 0.0f, 4.0f}};
            bc[1].depthStencil = {1.0f, 0};
            const VkViewport bv{0.0f, 0.0f, float(m.impostor_size), float(m.impostor_size), 0.0f, 1.0f};
            const VkRect2D bs{{0, 0}, {m.impostor_size, m.impostor_size}};
            VkDeviceSize zero_offset = 0;
            VkBuffer lvb = m.leaf_vertices.get();
            for (std::uint32_t l = 0; l < bake_layers; ++l) {
                VkRenderPassBeginInfo bb{VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO};
                bb.renderPass = m.bake_pass.get();
                bb.framebuffer = m.impostor_framebuffers[l].get();
                bb.renderArea = bs;
                bb.clearValueCount = 2;
                bb.pClearValues = bc;
                vkCmdBeginRenderPass(cmd, &bb, VK_SUBPASS_CONTENTS_INLINE);
                vkCmdSetViewport(cmd, 0, 1, &bv);
                vkCmdSetScissor(cmd, 0, 1, &bs);
                vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, m.bake_pipeline.get());
                vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, m.layout.get(), 0, set_count, sets, 0, nullptr);
                vkCmdPushConstants(cmd, m.layout.get(), VK_SHADER_STAGE_VERTEX_BIT, 48, 4, &l);
                vkCmdBindVertexBuffers(cmd, 0, 1, &lvb, &zero_offset);
                vkCmdBindIndexBuffer(cmd, m.leaf_indices.get(), 0, VK_INDEX_TYPE_UINT32);
                cmd_draw_indexed(cmd, m.leaf_index_count, 1, 0, 0, 0);
                vkCmdEndRenderPass(cmd);
            }
        }
        if (timed) vkCmdWriteTimestamp(cmd, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, m.time_pool.get(), 1);
        VkClearValue clears[5]{};
        std::uint32_t n = 0;
        clears[n++].color = {{0.0f, 0.0f, 0.0f, 1.0f}};
        if (config.aux) {
            clears[n++].color.float32[0] = std::numeric_limits<float>::infinity();
            clears[n++].color.uint32[0] = 0;
        }
        clears[n++].depthStencil = {1.0f, 0};
        if (config.resolves()) clears[n++].color = {{0.0f, 0.0f, 0.0f, 1.0f}};
        VkRenderPassBeginInfo bi{VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO};
        bi.renderPass = pipes.pass.get();
        bi.framebuffer = t.framebuffer.get();
        bi.renderArea = {{0, 0}, {p.width, p.height}};
        bi.clearValueCount = n;
        bi.pClearValues = clears;
        vkCmdBeginRenderPass(cmd, &bi, VK_SUBPASS_CONTENTS_INLINE);
        VkViewport vp{0.0f, 0.0f, float(p.width), float(p.height), 0.0f, 1.0f};
        VkRect2D sc{{0, 0}, {p.width, p.height}};
        vkCmdSetViewport(cmd, 0, 1, &vp);
        vkCmdSetScissor(cmd, 0, 1, &sc);
        vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, m.layout.get(), 0, set_count, sets, 0, nullptr);
        // The sky last, shaded only where nothing else is (fill is what a frame of few
        // trees costs on lavapipe). The ground stays first: drawn after the trees it
        // crashes lavapipe 22.3's rasterizer thread (reproduced; not understood).
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipes.ground.get());
        cmd_draw(cmd, 6, 1);
        VkDeviceSize zero = 0;
        VkBuffer vb = m.vertices.get();
        vkCmdBindVertexBuffers(cmd, 0, 1, &vb, &zero);
        vkCmdBindIndexBuffer(cmd, m.indices.get(), 0, VK_INDEX_TYPE_UINT32);
        if (query) vkCmdBeginQuery(cmd, m.stats_pool.get(), 0, 0);
        auto draw = [&](const std::vector<model::ElementRange>& ranges, Lod lod) {
            for (std::size_t e = 0; e < ranges.size() && e < m.meshes.size(); ++e) {
                const auto& r = ranges[e];
                const auto& mesh = m.meshes[e];
                if (!r.count) continue;
                const bool patches = lod == Lod::Patches;
                const std::uint32_t count = patches ? mesh.quads * 4 : lod == Lod::Coarse ? mesh.coarse_index_count : mesh.index_count;
                const std::uint32_t first = patches ? mesh.first_patch_index : lod == Lod::Coarse ? mesh.first_coarse_index : mesh.first_index;
                if (!count) continue;
                // Coarse triangles are not quad halves: their bark tile is that of quad
                // id/2, which at a few pixels across shows only the tiles' mean colour.
                const std::uint32_t quad_info[2] = {m.quad_base[e], patches ? 1u : 2u};
                vkCmdPushConstants(cmd, m.layout.get(), VK_SHADER_STAGE_FRAGMENT_BIT, 32, sizeof quad_info, quad_info);
                if (batching == scene::Batching::Instanced) {
                    cmd_draw_indexed(cmd, count, r.count, first, mesh.vertex_offset, r.first);
                } else {
                    for (std::uint32_t i = 0; i < r.count; ++i)
                        cmd_draw_indexed(cmd, count, 1, first, mesh.vertex_offset, r.first + i);
                }
            }
        };
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipes.branch.get());
        draw(far, Lod::Full);
        if (!tessellate) draw(near, Lod::Full);
        draw(coarse, Lod::Coarse);
        if (tessellate) {
            vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipes.branch_tess.get());
            vkCmdPushConstants(cmd, m.layout.get(), VK_SHADER_STAGE_TESSELLATION_CONTROL_BIT | VK_SHADER_STAGE_TESSELLATION_EVALUATION_BIT,
                               0, sizeof tc, &tc);
            draw(near, Lod::Patches);
        }
        if (query) vkCmdEndQuery(cmd, m.stats_pool.get(), 0);
        const auto cloud_count = static_cast<std::uint32_t>(clouds.size());
        if (leaves && !impostors) {
            // The reference: the leaf-cloud mesh at every anchor, one instanced draw.
            VkBuffer lvb = m.leaf_vertices.get();
            vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipes.leaves.get());
            vkCmdBindVertexBuffers(cmd, 0, 1, &lvb, &zero);
            vkCmdBindIndexBuffer(cmd, m.leaf_indices.get(), 0, VK_INDEX_TYPE_UINT32);
            cmd_draw_indexed(cmd, m.leaf_index_count, cloud_count, 0, 0, 0);
        } else if (impostors) {
            // One camera-facing quad a cloud, one draw.
            vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipes.impostor.get());
            cmd_draw(cmd, 6, cloud_count);
        }
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipes.sky.get());
        cmd_draw(cmd, 3, 1);
        vkCmdEndRenderPass(cmd);
        if (p.readback) {
            VkBufferImageCopy region{};
            region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
            region.imageExtent = {p.width, p.height, 1};
            vkCmdCopyImageToBuffer(cmd, config.resolves() ? t.resolve.get() : t.colour.get(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                                   t.colour_read.get(), 1, &region);
            if (config.aux) {
                vkCmdCopyImageToBuffer(cmd, t.distance.get(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, t.distance_read.get(), 1, &region);
                vkCmdCopyImageToBuffer(cmd, t.id.get(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, t.id_read.get(), 1, &region);
            }
            VkMemoryBarrier mb{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
            mb.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
            mb.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
            vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_HOST_BIT, 0, 1, &mb, 0, nullptr, 0, nullptr);
        }
        if (timed) vkCmdWriteTimestamp(cmd, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, m.time_pool.get(), 2);
        record_ms = ms_since(record_start);
    });
    stats.gpu_ms = ms_since(t0);
    stats.record_ms = record_ms;
    stats.draw_calls = recorded_draws;
    stats.wait_ms = stats.gpu_ms - record_ms;
    stats.device_ms = stats.bake_device_ms = -1.0;
    if (timed) {
        std::uint64_t ts[3] = {0, 0, 0};
        if (vkGetQueryPoolResults(ctx_.device(), m.time_pool.get(), 0, 3, sizeof ts, ts, sizeof(std::uint64_t),
                                  VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT) == VK_SUCCESS) {
            const double period_ms = double(ctx_.info().limits.timestampPeriod) * 1e-6;
            stats.device_ms = double(ts[2] - ts[0]) * period_ms;
            stats.bake_device_ms = double(ts[1] - ts[0]) * period_ms;
        }
    }
    if (query) {
        std::uint64_t results[2] = {0, 0};
        const std::uint32_t n = ctx_.info().tessellation ? 2u : 1u;
        vk::check(vkGetQueryPoolResults(ctx_.device(), m.stats_pool.get(), 0, 1, n * sizeof(std::uint64_t), results,
                                        sizeof(std::uint64_t), VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT),
                  "vkGetQueryPoolResults");
        stats.primitives = results[0];  // clipping invocations: every primitive the element draws made
        stats.primitives_measured = true;
        if (n == 2 && results[1] != stats.patches && tessellate) stats.patches = results[1];
    } else {
        // CPU count: plain triangles, and for tessellated quads about 2·L² triangles at the
        // level of the instance's distance (the same formula the shader uses).
        stats.primitives = plain_triangles + (tessellate ? 2 * stats.patches * std::uint64_t(p.tess.max_level * p.tess.max_level) / 4 : 0);
        stats.primitives_measured = false;
    }
    stats.triangles = 3 + (tessellate ? stats.primitives : plain_triangles);

    t0 = Clock::now();
    RenderedImage img;
    if (!p.readback) {
        stats.readback_ms = 0.0;
        return img;
    }
    img.width = p.width;
    img.height = p.height;
    const std::size_t px = std::size_t(p.width) * p.height;
    img.rgba_half.resize(px * 4);
    std::memcpy(img.rgba_half.data(), t.colour_read.mapped(), px * 8);
    img.has_aux = config.aux;
    if (img.has_aux) {
        img.depth.resize(px);
        img.id.resize(px);
        std::memcpy(img.depth.data(), t.distance_read.mapped(), px * 4);
        std::memcpy(img.id.data(), t.id_read.mapped(), px * 4);
    }
    stats.readback_ms = ms_since(t0);
    return img;
}

}  // namespace sylva::render
