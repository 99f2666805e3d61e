#version 450
// One triangle covering the frame, for the tone map pass (the fragment stage fetches by
// gl_FragCoord: no outputs to interpolate).
void main() {
    vec2 p = vec2(float((gl_VertexIndex << 1) & 2), float(gl_VertexIndex & 2)) * 2.0 - 1.0;
    gl_Position = vec4(p, 0.0, 1.0);
}
