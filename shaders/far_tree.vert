#version 450
#extension GL_GOOGLE_include_directive : require
// Trees drawn whole: one quad a tree, all in one draw (six vertices a quad: quads.glsl). Each tree
// takes the bake direction nearest to the eye's (relative to its yaw) and its quad lies
// across that direction, scaled to the tree's height; its top sways with the wind (the
// quad's corners pushed by the square of their height). SYLVA_SHADOW: the quad across the
// direction nearest to the sun's, into the cascade's clip space, for the trees that cast.
#include "include/frame.glsl"
#include "include/quads.glsl"
#include "include/projection.glsl"
#include "include/lighting.glsl"
#include "include/far_tree.glsl"
#include "include/foliage.glsl"
#ifdef SYLVA_SHADOW
#include "include/shadow_caster.glsl"
#endif

layout(location = 0) out vec3 v_world;       // on the quad
layout(location = 1) out vec2 v_uv;          // within the atlas layer
layout(location = 2) flat out uvec4 v_meta;  // tree | species << 24, atlas layer, seed
layout(location = 3) flat out vec4 v_dir;    // xyz bake direction, w metres of depth per unit of the stored offset
layout(location = 4) flat out vec4 v_crown;  // the crown's centre and radius (world)
layout(location = 5) flat out float v_fade;

void main() {
    FarTree t = far_trees[quad_index()];
    FarBake b = far_bakes[t.meta.y];
    float s = t.size.x / b.size.w;  // world metres per bake metre
    vec3 base = t.base_yaw.xyz;
    vec3 centre = base + vec3(0.0, b.size.z * s, 0.0);
#ifdef SYLVA_SHADOW
    if (t.meta.w == 0u) {
        gl_Position = vec4(0.0, 0.0, -2.0, 1.0);  // outside the clip volume: not a caster
        return;
    }
    vec3 view = -frame.sun_dir.xyz;
#else
    vec3 view = normalize(centre - frame.camera_pos.xyz);
#endif
    uvec2 cell;
    vec3 d = far_bake_direction(view, t.base_yaw.w, cell);
    vec3 right, up;
    impostor_basis(d, right, up);
    vec2 k = quad_corner();
    // The quad stands across the tree's centre (where the bake's cells were), so its
    // silhouette is the bake's in perspective too; the fragment stage moves depth off it.
    // It covers only the part of the cell the tree does.
    vec4 r = b.rect[cell.x + cell.y * uint(SYLVA_FAR_AZIMUTHS)];
    vec2 c = vec2(mix(r.x, r.z, k.x * 0.5 + 0.5), mix(r.w, r.y, k.y * 0.5 + 0.5));  // texture row 0 at the top
    vec2 q = vec2(c.x * 2.0 - 1.0, 1.0 - c.y * 2.0);
    vec3 p = centre + (q.x * b.size.x * right + q.y * b.size.y * up) * s;
    float h = clamp((p.y - base.y) / max(t.size.x, 1e-3), 0.0, 1.5);
    p.xz += t.size.zw * (h * h);
    v_world = p;
    v_uv = (vec2(cell) + c) / vec2(SYLVA_FAR_AZIMUTHS, SYLVA_FAR_ELEVATIONS);
    v_meta = uvec4(t.meta.x, uint(b.depth.w), t.meta.z, 0u);
    v_dir = vec4(d, b.depth.x * s);
    v_crown = vec4(base + vec3(0.0, b.depth.y * s, 0.0) + vec3(t.size.z, 0.0, t.size.w) * 0.36, b.depth.z * s);
    v_fade = t.size.y;
#ifdef SYLVA_SHADOW
    gl_Position = frame.shadow_vp[shadow.cascade] * vec4(p, 1.0);
#else
    gl_Position = project_clip(p);
    gl_ClipDistance[0] = view_clip_distance(p);
#endif
}
