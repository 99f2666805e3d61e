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

// linear_to_srgb8 by binary search over the 255 code boundaries: no pow() a texel, for
// the bark tiles' millions of texels. Agrees with linear_to_srgb8 except within float
// rounding of a boundary, and exactly on values decoded from 8-bit sRGB.
class Srgb8Encoder {
public:
    Srgb8Encoder() {
        for (int k = 0; k < 255; ++k) bounds_[k] = srgb_to_linear((float(k) + 0.5f) / 255.0f);
        for (int k = 0; k < 256; ++k) decode_[k] = srgb_to_linear(float(k) / 255.0f);
    }
    std::uint8_t operator()(float linear) const {
        return static_cast<std::uint8_t>(std::upper_bound(bounds_, bounds_ + 255, linear) - bounds_);
    }
    float decode(std::uint8_t code) const { return decode_[code]; }

private:
    float bounds_[255];
    float decode_[256];
};

}  // namespace sylva::texture
