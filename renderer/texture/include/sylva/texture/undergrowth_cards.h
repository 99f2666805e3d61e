#pragma once
// The undergrowth's card art (model::UndergrowthKind order): a grass tuft, a fern, a bramble
// and a seedling, drawn procedurally as alpha-cut sRGB RGBA8 layers, the plant standing on
// the bottom edge (v = 1) and reaching toward the top.
#include <cstdint>
#include <vector>

namespace sylva::texture {

// `size`² texels a layer, the layers one after another (level 0; see srgb_mip_chain).
std::vector<std::uint8_t> undergrowth_cards(std::uint32_t size);

}  // namespace sylva::texture
