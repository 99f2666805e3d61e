// The terrain's surface (model::Terrain): its heights on the ground's lattice, one texel a
// lattice point, clamped at the grid's edge as Terrain::height clamps.
layout(set = SYLVA_SET_FRAME, binding = SYLVA_BINDING_TERRAIN_HEIGHTS) uniform sampler2D terrain_heights;

float terrain_height_at(ivec2 g) { return texelFetch(terrain_heights, clamp(g, ivec2(0), frame.terrain_grid.xy - 1), 0).r; }
vec3 terrain_point(ivec2 g) {
    vec2 xz = frame.terrain_lattice.xy + vec2(g) * frame.terrain_lattice.z;
    return vec3(xz.x, terrain_height_at(g), xz.y);
}
// The upward normal by central differences `step` lattice cells either side.
vec3 terrain_normal_at(ivec2 g, int step) {
    float dx = terrain_height_at(g - ivec2(step, 0)) - terrain_height_at(g + ivec2(step, 0));
    float dz = terrain_height_at(g - ivec2(0, step)) - terrain_height_at(g + ivec2(0, step));
    return normalize(vec3(dx, 2.0 * float(step) * frame.terrain_lattice.z, dz));
}
