#pragma once
// The sRGB transfer function, once for the whole project (PNG/GIF encoding, the bark
// texture array, exemplar files).
#include <algorithm>
#include <cmath>
#include <cstdint>

namespace sylva::texture {

// Linear [0, 1] (clamped) to an 8-bit sRGB code.
inline std::uint8_t linear_to_srgb8(float linear) {
    const float c = std::clamp(linear, 0.0f, 1.0f);
    const float s = c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
    return static_cast<std::uint8_t>(std::lround(s * 255.0f));
}

// An sRGB-encoded value in [0, 1] to linear.
inline float srgb_to_linear(float v) { return v <= 0.04045f ? v / 12.92f : std::pow((v + 0.055f) / 1.055f, 2.4f); }

}  // namespace sylva::texture
