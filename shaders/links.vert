#version 330 core
// A link as an instanced quad (triangle strip of 4 vertices, corners from
// gl_VertexID): the segment p0-p1 in pixels, widened to half_width + margin
// on every side. Coverage falls to 0 at half_width + 1/2, so margin = 1/2
// holds every pixel centre with coverage, and margin = 1 also every MSAA
// sample of such a pixel. links.frag turns the distance into coverage.

layout(location = 0) in vec2 a_p0;    // end points: world coordinates relative
layout(location = 1) in vec2 a_p1;    // to the centre of the view
layout(location = 2) in vec3 a_color; // RGB in [0, 1]

uniform vec2 u_scale;       // pixels per world unit, x and y
uniform vec2 u_center;      // pixel position of the view centre
uniform vec2 u_viewport;    // image size in pixels
uniform float u_half_width; // half the drawn line width, pixels
uniform float u_margin;     // reach beyond half_width: 1 pixel with MSAA, 1/2 without

out vec2 v_local;         // pixels from p0: x along the segment, y across
flat out float v_length;  // segment length, pixels
flat out vec3 v_color;

void main()
{
    vec2 q0 = u_center + a_p0 * u_scale;
    vec2 q1 = u_center + a_p1 * u_scale;
    vec2 d = q1 - q0;
    float len = length(d);
    // A link of zero length still draws as a dot of the line width.
    vec2 along = len > 1e-6 ? d / len : vec2(1.0, 0.0);
    vec2 across = vec2(-along.y, along.x);
    float e = u_half_width + u_margin;
    float u = (gl_VertexID & 1) == 0 ? -e : len + e;
    float v = (gl_VertexID & 2) == 0 ? -e : e;
    vec2 p = q0 + along * u + across * v;
    v_local = vec2(u, v);
    v_length = len;
    v_color = a_color;
    gl_Position = vec4(p / u_viewport * 2.0 - 1.0, 0.0, 1.0);
}
