#version 450
// The tone map pass: the forest pass's linear colour (resolved) through exposure, the
// filmic tone curve and the sRGB transfer function into the 8-bit target PNG, JPEG, WebP
// and GIF are encoded from. The same arithmetic as image::to_srgb8 on the host (which
// tone-maps a linear readback): codes agree to within one step where pow() rounds apart.
#extension GL_GOOGLE_include_directive : require
#include "include/shared.h"

layout(set = SYLVA_SET_TONE, binding = SYLVA_BINDING_TONE_INPUT) uniform sampler2D hdr;
layout(push_constant) uniform Tone {
    layout(offset = SYLVA_PUSH_TONE_OFFSET) float exposure;
} tone;

layout(location = 0) out vec4 out_colour;

// Narkowicz's fit of ACES.
float filmic(float x) { return x * (2.51 * x + 0.03) / (x * (2.43 * x + 0.59) + 0.14); }

float encode(float linear) {
    if (isnan(linear)) return 0.0;
    if (isinf(linear)) return linear > 0.0 ? 1.0 : 0.0;
    float c = clamp(filmic(max(linear * tone.exposure, 0.0)), 0.0, 1.0);
    float s = c <= 0.0031308 ? 12.92 * c : 1.055 * pow(c, 1.0 / 2.4) - 0.055;
    return round(s * 255.0) / 255.0;  // the code itself: the UNORM store keeps it exactly
}

void main() {
    vec3 v = texelFetch(hdr, ivec2(gl_FragCoord.xy), 0).rgb;
    out_colour = vec4(encode(v.r), encode(v.g), encode(v.b), 1.0);
}
