// Bark tile arrays per configuration, uploaded with their mip chains (see bark_textures.h).
#include "bark_textures.h"

#include <algorithm>

#include "gpu_types.h"
#include "sylva/texture/mip_chain.h"
#include "sylva/vk/upload.h"

namespace sylva::render {

BarkTextures::BarkTextures(vk::Context& ctx, vk::SamplerCache& samplers, VkDescriptorSetLayout layout,
                           const texture::BarkLibrary* lib, const model::SpeciesLibrary& species)
    : ctx_(ctx), layout_(layout) {
    const bool have = lib && !lib->empty();
    const std::size_t count = have ? lib->configs.size() : 1;
    // Anisotropic filtering where the device has it (branches are seen at grazing angles);
    // not on CPU devices, where it measured 3.6× the bark's cost.
    vk::SamplerDesc sd;
    if (ctx.info().anisotropy && !ctx.info().is_cpu) sd.max_anisotropy = std::min(8.0f, ctx.info().limits.maxSamplerAnisotropy);
    sampler_ = samplers.request(sd, "bark sampler");
    pool_ = vk::DescriptorPool(ctx, static_cast<std::uint32_t>(count),
                               {{VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, static_cast<std::uint32_t>(count)}}, "bark sets");
    arrays_.resize(count);
    library_ = have ? lib : nullptr;
    if (have) {
        catalogue_.exemplars = lib->names;
        for (const auto& c : lib->configs) catalogue_.configs.push_back(c.params);
    }
    for (const auto& sp : species.species()) {
        int exemplar = 0;
        if (have) {
            exemplar = lib->find(sp.bark_exemplar);
            if (exemplar < 0)
                throw std::invalid_argument("species '" + sp.name + "' names bark exemplar '" + sp.bark_exemplar + "', which is not loaded");
        }
        species_exemplar_.push_back(exemplar);
    }
    ensure(0);
}

const BarkTextures::Array& BarkTextures::ensure(std::size_t c) {
    Array& a = arrays_[c];
    if (a.image.get()) return a;
    const texture::BarkConfig* config = library_ ? &library_->configs[c] : nullptr;
    const std::uint8_t white[4] = {255, 255, 255, 255};
    std::uint32_t size = 1, layers = 1;
    if (config) {
        size = static_cast<std::uint32_t>(config->params.tile_size);
        a.layers_per_set = static_cast<std::uint32_t>(config->layers_per_set);
        layers = static_cast<std::uint32_t>(config->texels.size() / config->tile_bytes());
        a.params = glm::uvec4(config->params.colours, config->params.variants, 1, 0);
    }
    const auto chain = texture::srgb_mip_chain(config ? config->texels.data() : white, size, layers);
    a.image = vk::Image(ctx_, {VK_FORMAT_R8G8B8A8_SRGB, size, size, VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT,
                               VK_SAMPLE_COUNT_1_BIT, VK_IMAGE_ASPECT_COLOR_BIT, texture::mip_levels(size), layers, true, "bark tiles"});
    vk::upload_image(ctx_, a.image, chain.data(), chain.size(), 4);
    a.set = pool_.allocate(layout_, "bark set");
    vk::write_images(ctx_, a.set, {{SYLVA_BINDING_BARK_TILES, sampler_, a.image.view()}});
    return a;
}

void BarkTextures::prepare_all() {
    for (std::size_t c = 0; c < arrays_.size(); ++c) ensure(c);
}

}  // namespace sylva::render
