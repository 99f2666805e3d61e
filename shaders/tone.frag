#version 450
// The tone map pass: the forest pass's linear colour (resolved) through exposure, the
// filmic tone curve into the 8-bit sRGB target PNG, JPEG, WebP and GIF are encoded from
// (its store applies the transfer function). The same arithmetic as image::to_srgb8 on the
// host (which tone-maps a linear readback): codes agree to within one step.
#extension GL_GOOGLE_include_directive : require
#include "include/shared.h"
#include "include/tone.glsl"

layout(set = SYLVA_SET_TONE, binding = SYLVA_BINDING_TONE_INPUT) uniform sampler2D hdr;
layout(push_constant) uniform Tone {
    layout(offset = SYLVA_PUSH_TONE_OFFSET) float exposure;
} tone;

layout(location = 0) out vec4 out_colour;

void main() {
    vec3 v = texelFetch(hdr, ivec2(gl_FragCoord.xy), 0).rgb;
    out_colour = vec4(tone_display(v.r, tone.exposure), tone_display(v.g, tone.exposure), tone_display(v.b, tone.exposure), 1.0);
}
