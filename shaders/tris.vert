#version 330 core
// A triangle of the sheet in a colour of its own (tris.frag): one vertex
// per node, the triangles an index buffer, positions only.

layout(location = 0) in vec2 a_pos; // world coordinates relative to the view centre

uniform vec2 u_scale;    // pixels per world unit, x and y
uniform vec2 u_center;   // pixel position of the view centre
uniform vec2 u_viewport; // image size in pixels

void main()
{
    vec2 p = u_center + a_pos * u_scale;
    gl_Position = vec4(p / u_viewport * 2.0 - 1.0, 0.0, 1.0);
}
