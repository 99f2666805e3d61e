#version 450
#extension GL_GOOGLE_include_directive : require
// A ground quad at y = 0 around the camera, reaching toward the horizon.
#include "include/frame.glsl"

layout(location = 0) out vec3 v_world;

void main() {
    const vec2 corners[6] = vec2[](vec2(-1, -1), vec2(1, -1), vec2(1, 1), vec2(-1, -1), vec2(1, 1), vec2(-1, 1));
    vec2 c = corners[gl_VertexIndex] * frame.ground.w + frame.camera_pos.xz;
    v_world = vec3(c.x, 0.0, c.y);
    gl_Position = frame.view_proj * vec4(v_world, 1.0);
}
