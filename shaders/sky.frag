#version 450
#extension GL_GOOGLE_include_directive : require
#include "include/frame.glsl"
#include "include/projection.glsl"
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
    // The view ray through the pixel (projection.glsl's inverse); beyond a fisheye's image
    // circle nothing: transparent, no depth, no ids.
    vec3 dir;
    if (!view_ray(v_ndc, dir)) {
        out_colour = frame_colour(vec4(0.0));
#ifdef SYLVA_AUX
        out_depth = uintBitsToFloat(0x7f800000u);
        out_id = 0u;
#ifdef SYLVA_GT
        out_normal = vec4(0.0);
        out_motion = vec2(0.0);
#endif
#endif
        return;
    }
    // Below the horizon, where nothing was drawn (past the ground quad or the far plane): the
    // land going on to the horizon, the ground's mean colour lit without shadow, in the haze
    // of its distance (a background: no depth, no id).
    float t = -frame.camera_pos.y / min(dir.y, -1e-6);
    vec3 land_albedo = mix(frame.ground.rgb * 0.75, mix(frame.ground.rgb * 1.25, vec3(0.16, 0.12, 0.07), 0.35), 0.5);
    vec3 land = apply_haze(shade(land_albedo, vec3(0.0, 1.0, 0.0), 1.0, 1.0), frame.camera_pos.xyz + dir * t);
    out_colour = frame_colour(vec4(mix(sky_radiance(dir), land, float(dir.y < 0.0 && frame.camera_pos.y > 0.0)), 1.0));
#ifdef SYLVA_AUX
    out_depth = uintBitsToFloat(0x7f800000u);  // +infinity: nothing there
    out_id = 0u;
#ifdef SYLVA_GT
    out_normal = vec4(0.0);
    // A direction: only the camera's turning moves it.
    // (An orthographic view has no point for a direction: its sky does not move.)
    vec4 c = frame.prev_view_proj * vec4(dir, 0.0), n = frame.view_proj * vec4(dir, 0.0);
    out_motion = mix((clip_ndc(n, frame.projection) - clip_ndc(c, frame.prev_projection)) * 0.5 * frame.viewport.xy, vec2(0.0),
                     bvec2(any(bvec2(is_orthographic(frame.projection), is_orthographic(frame.prev_projection)))));
#endif
#endif
}
