#version 450
// No vertex input: the split square's first triangle from gl_VertexIndex, position only.
const vec2 p[3] = vec2[3](vec2(-0.734375, -0.734375), vec2(0.765625, -0.734375), vec2(0.765625, 0.765625));
void main() { gl_Position = vec4(p[gl_VertexIndex % 3], 0.5, 1.0); }
