#ifndef SYLVA_PROJECTION_GLSL
#define SYLVA_PROJECTION_GLSL
// The camera's projection (frame.projection; its CPU twin is renderer/scene/src/camera.cpp):
// perspective and orthographic views through frame.view_proj; an equidistant fisheye (a
// point θ off the view axis lands f·θ pixels from the image's centre), whose view_proj is
// its view matrix, with w = 1 and depth (distance − near) / (far − near) so the depth test
// orders by distance. Needs frame.glsl. Triangles stay straight on screen: a fisheye bends
// their vertices only.
// The frame's own lens is a specialization constant (gpu::Config::fisheye: a forest pipeline
// is made for either), so a perspective or orthographic frame's vertices do not pay the
// fisheye's arctangent (10 of 135 ms of the 100-tree forest pass on lavapipe). Every other
// choice between projections is a select (mix with a bool; any() for an or, which would
// short-circuit into a branch), never a branch on a uniform: lavapipe inlines the uniforms
// that branches test into variants of a shader, and branches on the projection had the
// server's resident memory grow 100-190 MiB over the load test's soak (selects: flat).
layout(constant_id = SYLVA_SPEC_FISHEYE) const bool kFisheyeLens = false;

bool is_fisheye(vec4 p) { return p.x == 1.0; }
bool is_orthographic(vec4 p) { return p.x == 2.0; }

// NDC of a view-space point (or direction) through a fisheye of parameters `p`
// (frame.projection's layout): unit(xy) · θ · p.yz.
vec2 fisheye_ndc(vec3 v, vec4 p) {
    float rho = length(v.xy);
    vec2 d = mix(vec2(0.0), v.xy / rho, bvec2(rho > 0.0));
    return d * atan(rho, -v.z) * p.yz;
}

// Clip position of a world point in this frame's view.
vec4 project_clip(vec3 world) {
    vec4 c = frame.view_proj * vec4(world, 1.0);
    if (!kFisheyeLens) return c;
    return vec4(fisheye_ndc(c.xyz, frame.projection), (length(c.xyz) - frame.projection_depth.x) * frame.projection_depth.y, 1.0);
}

// Depth (0 … 1) of a world point in this frame's view, as the depth test compares it.
float project_depth(vec3 world) {
    vec4 c = project_clip(world);
    return c.z / c.w;
}

// The Z channel's distance of a world point: from the eye (perspective, fisheye), from the
// image plane along the parallel rays (orthographic).
float view_distance(vec3 world) {
    vec3 d = world - frame.camera_pos.xyz;
    return mix(length(d), dot(d, frame.view_axis.xyz), is_orthographic(frame.projection));
}

// NDC of a clip-space vector `c` (view_proj or prev_view_proj times a point) of a camera
// of projection parameters `p`.
vec2 clip_ndc(vec4 c, vec4 p) { return mix(c.xy / c.w, fisheye_ndc(c.xyz, p), bvec2(is_fisheye(p))); }

// gl_ClipDistance[0] of a world point: a fisheye keeps what lies less than its clip angle
// off the axis (its back hemisphere is cut away); other views clip nothing.
float view_clip_distance(vec3 world) {
    if (!kFisheyeLens) return 1.0;
    vec3 v = (frame.view_proj * vec4(world, 1.0)).xyz;
    return -v.z / max(length(v), 1e-30) - frame.projection.w;
}

// The world-space direction of the view ray through NDC `ndc` (the sky), and false where a
// fisheye's image circle does not reach.
bool view_ray(vec2 ndc, out vec3 dir) {
    vec4 far_point = frame.inv_view_proj * vec4(ndc, 1.0, 1.0);
    if (kFisheyeLens) {
        vec2 t = ndc / frame.projection.yz;  // θ · unit(xy) in view space
        float theta = length(t);
        vec2 d = mix(vec2(0.0), t / theta, bvec2(theta > 0.0));
        dir = normalize(mat3(frame.inv_view_proj) * vec3(d * sin(theta), -cos(theta)));
        return theta <= frame.projection_depth.z;
    }
    vec4 near_point = frame.inv_view_proj * vec4(ndc, 0.0, 1.0);
    vec3 perspective = normalize(far_point.xyz / far_point.w - frame.camera_pos.xyz);
    vec3 parallel = normalize(far_point.xyz / far_point.w - near_point.xyz / near_point.w);  // orthographic: far minus near
    dir = mix(perspective, parallel, bvec3(is_orthographic(frame.projection)));
    return true;
}
#endif
