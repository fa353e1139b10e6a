#version 330 core
// A node as an instanced quad (triangle strip of 4 vertices, corners from
// gl_VertexID): a square of half side radius + margin around the centre,
// so the disc and its soft edge (coverage 0 from radius + 1/2) lie inside
// it, and with MSAA (margin 1) every sample of a pixel with coverage.

layout(location = 0) in vec2 a_center; // world coordinates relative to the view centre
layout(location = 1) in vec3 a_color;  // RGB in [0, 1]

uniform vec2 u_scale;    // pixels per world unit, x and y
uniform vec2 u_center;   // pixel position of the view centre
uniform vec2 u_viewport; // image size in pixels
uniform float u_radius;  // disc radius, pixels
uniform float u_margin;  // reach beyond the radius: 1 pixel with MSAA, 1/2 without

out vec2 v_local; // pixels from the disc centre
flat out vec3 v_color;

void main()
{
    float e = u_radius + u_margin;
    vec2 corner = vec2((gl_VertexID & 1) == 0 ? -e : e, (gl_VertexID & 2) == 0 ? -e : e);
    vec2 p = u_center + a_center * u_scale + corner;
    v_local = corner;
    v_color = a_color;
    gl_Position = vec4(p / u_viewport * 2.0 - 1.0, 0.0, 1.0);
}
