#version 450
#extension GL_GOOGLE_include_directive : require
// The sky a ground point still sees beside one tree (multiplied into the map, which starts
// at 1): less under its crown (most at the crown's centre, falling to none a fifth past its
// rim; more for a crown near the ground) and much less at its trunk base (contact, within
// a few trunk radii). In g or b (by the tree's litter: needles, leaves) what of the ground
// its litter leaves uncovered, for the forest floor (ground.frag).
#include "include/frame.glsl"

layout(location = 0) in vec2 v_xz;
layout(location = 1) flat in vec4 v_crown;
layout(location = 2) flat in vec4 v_base;
layout(location = 3) flat in uint v_needles;
layout(location = 4) flat in float v_litter;

layout(location = 0) out vec4 out_visibility;

void main() {
    float dc = length(v_xz - v_crown.xz) / v_crown.w;
    float height = max(v_crown.y - v_base.y, v_crown.w);
    float depth = 0.5 * clamp(1.6 * v_crown.w / height, 0.4, 1.0);
    float crown = 1.0 - depth * (1.0 - smoothstep(0.1, 1.2, dc));
    float r = max(v_base.w, 0.01);
    float dt = max(length(v_xz - v_base.xz) - r, 0.0) / r;
    float contact = 1.0 - 0.6 * exp(-dt * dt / 8.0);
    // The litter about the trunk base, as far as the crown reaches at rest: it does not sway.
    // Its texel's own point, not the interpolated one (the square's size follows the posed
    // crown, and its interpolation would move the floor by a rounding from frame to frame).
    vec2 texel_xz = frame.ground_ao.xy + gl_FragCoord.xy * (1.0 / float(SYLVA_GROUND_OCCLUSION_SIZE)) * frame.ground_ao.zw;
    float cover = 0.6 * (1.0 - smoothstep(0.4, 1.15, length(texel_xz - v_base.xz) / v_litter));
    float needles = float(v_needles);
    out_visibility = vec4(crown * contact, 1.0 - cover * needles, 1.0 - cover * (1.0 - needles), 1.0);
}
