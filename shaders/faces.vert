#version 330 core
// A triangle of the sheet, shaded by per-node values: each vertex carries
// its node's value, mapped to the colour-map position t = (v + r) / (2 r)
// of the symmetric range [-r, r]; t is interpolated across the triangle and
// looked up per pixel in faces.frag (values, not colours, are interpolated).

layout(location = 0) in vec2 a_pos;    // world coordinates relative to the view centre
layout(location = 1) in float a_value; // the node's value

uniform vec2 u_scale;    // pixels per world unit, x and y
uniform vec2 u_center;   // pixel position of the view centre
uniform vec2 u_viewport; // image size in pixels
uniform float u_range;   // r > 0

out float v_t;

void main()
{
    vec2 p = u_center + a_pos * u_scale;
    v_t = 0.5 + 0.5 * a_value / u_range;
    gl_Position = vec4(p / u_viewport * 2.0 - 1.0, 0.0, 1.0);
}
