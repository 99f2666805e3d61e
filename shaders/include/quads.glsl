// Quads drawn as one plain (non-instanced) draw of six vertices a quad
// (vk::CommandList::draw_quads): vertex i is corner i % 6 of quad i / 6. On lavapipe one
// draw's vertices run through the vertex shader eight at a time, where an instanced draw
// of six-vertex instances runs each instance apart (docs/benchmark.md, "History").
uint quad_index() { return uint(gl_VertexIndex) / 6u; }
vec2 quad_corner() {
    const vec2 corners[6] = vec2[](vec2(-1, -1), vec2(1, -1), vec2(1, 1), vec2(-1, -1), vec2(1, 1), vec2(-1, 1));
    return corners[uint(gl_VertexIndex) % 6u];
}
