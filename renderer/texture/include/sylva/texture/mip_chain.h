#pragma once
// The mip chain of a square sRGB RGBA8 texture (array), on the CPU so every device gets the
// same texels: level 0 as given, each further level the 2×2 box filter of the one above in
// linear light (decoded, averaged, encoded again); alpha averaged as is.
#include <cstdint>
#include <vector>

namespace sylva::texture {

// Levels down to 1×1 of a `size`² texture of `layers` layers.
std::uint32_t mip_levels(std::uint32_t size);

// Every level after level, each holding all layers, tightly packed (the layout
// vk::upload_image takes). `texels`: level 0, `layers` × size² × 4 bytes.
std::vector<std::uint8_t> srgb_mip_chain(const std::uint8_t* texels, std::uint32_t size, std::uint32_t layers);

}  // namespace sylva::texture
