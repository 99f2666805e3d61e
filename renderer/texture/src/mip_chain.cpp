// CPU mip chains of sRGB textures, filtered in linear light (see mip_chain.h).
#include "sylva/texture/mip_chain.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include <glm/glm.hpp>

#include "sylva/texture/colour.h"

namespace sylva::texture {

std::uint32_t mip_levels(std::uint32_t size) {
    std::uint32_t mips = 1;
    while ((size >> mips) > 0) ++mips;
    return mips;
}

std::vector<std::uint8_t> srgb_mip_chain(const std::uint8_t* texels, std::uint32_t size, std::uint32_t layers) {
    static const Srgb8Encoder srgb;
    const std::uint32_t mips = mip_levels(size);
    std::vector<std::size_t> offsets;
    std::size_t total = 0;
    for (std::uint32_t m = 0; m < mips; ++m) {
        offsets.push_back(total);
        total += std::size_t(std::max(1u, size >> m)) * std::max(1u, size >> m) * 4 * layers;
    }
    std::vector<std::uint8_t> out(total);
    std::uint8_t* dst = out.data();
    std::memcpy(dst, texels, std::size_t(size) * size * 4 * layers);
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
            std::uint8_t* o = dst + offsets[m] + std::size_t(l) * h * h * 4;
            for (std::size_t i = 0; i < level.size(); ++i) {
                o[4 * i] = srgb(level[i].x);
                o[4 * i + 1] = srgb(level[i].y);
                o[4 * i + 2] = srgb(level[i].z);
                o[4 * i + 3] = static_cast<std::uint8_t>(std::lround(std::clamp(level[i].w, 0.0f, 1.0f) * 255.0f));
            }
        }
    }
    return out;
}

}  // namespace sylva::texture
