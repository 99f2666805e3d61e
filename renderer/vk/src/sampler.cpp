// Samplers cached by description (see sampler.h).
#include "sylva/vk/sampler.h"

namespace sylva::vk {

VkSampler SamplerCache::request(const SamplerDesc& d, const char* name) {
    auto it = samplers_.find(d);
    if (it != samplers_.end()) return it->second.get();
    VkSamplerCreateInfo si{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
    si.magFilter = si.minFilter = d.linear ? VK_FILTER_LINEAR : VK_FILTER_NEAREST;
    si.mipmapMode = d.linear ? VK_SAMPLER_MIPMAP_MODE_LINEAR : VK_SAMPLER_MIPMAP_MODE_NEAREST;
    si.addressModeU = si.addressModeV = si.addressModeW = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
    si.maxLod = d.mipmapped ? VK_LOD_CLAMP_NONE : 0.0f;
    si.anisotropyEnable = d.max_anisotropy > 1.0f ? VK_TRUE : VK_FALSE;
    si.maxAnisotropy = d.max_anisotropy > 1.0f ? d.max_anisotropy : 1.0f;
    si.compareEnable = d.compare ? VK_TRUE : VK_FALSE;
    si.compareOp = VK_COMPARE_OP_LESS_OR_EQUAL;
    VkSampler sampler;
    check(vkCreateSampler(ctx_.device(), &si, nullptr, &sampler), "vkCreateSampler");
    ctx_.set_name(VK_OBJECT_TYPE_SAMPLER, sampler, name);
    return samplers_.emplace(d, Unique<VkSampler>(ctx_.device(), sampler, vkDestroySampler)).first->second.get();
}

}  // namespace sylva::vk
