#pragma once
// Descriptor set layouts, pipeline layouts, descriptor pools and set updates, from small
// descriptions: a binding is its number, descriptor type and stages.
#include <cstdint>
#include <vector>

#include <vulkan/vulkan.h>

#include "sylva/vk/context.h"
#include "sylva/vk/resources.h"

namespace sylva::vk {

struct Binding {
    std::uint32_t binding = 0;
    VkDescriptorType type = VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER;
    VkShaderStageFlags stages = 0;
};

Unique<VkDescriptorSetLayout> create_set_layout(const Context& ctx, const std::vector<Binding>& bindings, const char* name);

Unique<VkPipelineLayout> create_pipeline_layout(const Context& ctx, const std::vector<VkDescriptorSetLayout>& sets,
                                                const std::vector<VkPushConstantRange>& push, const char* name);

// A pool for `max_sets` sets of the given descriptor counts; sets are freed with the pool.
class DescriptorPool {
public:
    DescriptorPool() = default;
    DescriptorPool(const Context& ctx, std::uint32_t max_sets, const std::vector<VkDescriptorPoolSize>& sizes, const char* name);
    VkDescriptorSet allocate(VkDescriptorSetLayout layout, const char* name);
    explicit operator bool() const { return static_cast<bool>(pool_); }

private:
    const Context* ctx_ = nullptr;
    Unique<VkDescriptorPool> pool_;
};

// A buffer (uniform or storage) at `binding` of `set`.
struct BufferWrite {
    std::uint32_t binding = 0;
    VkDescriptorType type = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
    VkBuffer buffer = VK_NULL_HANDLE;
    VkDeviceSize range = VK_WHOLE_SIZE;
};
void write_buffers(const Context& ctx, VkDescriptorSet set, const std::vector<BufferWrite>& writes);

// A combined image sampler (the view in SHADER_READ_ONLY_OPTIMAL) at `binding` of `set`.
struct ImageWrite {
    std::uint32_t binding = 0;
    VkSampler sampler = VK_NULL_HANDLE;
    VkImageView view = VK_NULL_HANDLE;
};
void write_images(const Context& ctx, VkDescriptorSet set, const std::vector<ImageWrite>& writes);

}  // namespace sylva::vk
