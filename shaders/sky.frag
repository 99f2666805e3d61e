#version 450
#extension GL_GOOGLE_include_directive : require
#include "include/frame.glsl"
#ifdef SYLVA_GT
#include "include/motion.glsl"
#endif
#include "include/lighting.glsl"

layout(location = 0) in vec2 v_ndc;

layout(location = 0) out vec4 out_colour;
#ifdef SYLVA_AUX
layout(location = 1) out float out_depth;
layout(location = 2) out uint out_id;
#ifdef SYLVA_GT
layout(location = 3) out vec4 out_normal;  // world normal of the surface seen (ground truth)
layout(location = 4) out vec2 out_motion;  // pixels moved since the previous frame (ground truth)
#endif
#endif

void main() {
    vec4 far_point = frame.inv_view_proj * vec4(v_ndc, 1.0, 1.0);
    vec3 dir = normalize(far_point.xyz / far_point.w - frame.camera_pos.xyz);
    out_colour = vec4(sky_radiance(dir), 1.0);
#ifdef SYLVA_AUX
    out_depth = uintBitsToFloat(0x7f800000u);  // +infinity: nothing there
    out_id = 0u;
#ifdef SYLVA_GT
    out_normal = vec4(0.0);
    // A direction: only the camera's turning moves it.
    vec4 c = frame.prev_view_proj * vec4(dir, 0.0), n = frame.view_proj * vec4(dir, 0.0);
    out_motion = (n.xy / n.w - c.xy / c.w) * 0.5 * frame.viewport.xy;
#endif
#endif
}
