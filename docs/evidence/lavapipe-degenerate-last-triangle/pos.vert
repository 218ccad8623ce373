#version 450
// Position from the vertex buffer, no other output.
layout(location = 0) in vec4 a_position;
void main() { gl_Position = a_position; }
