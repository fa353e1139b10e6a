#version 330 core
// Black with opacity u_alpha, blended over: the pixel's colour times
// (1 - u_alpha), its alpha kept. Darkens the pixels where triangles
// overlap (the stencil buffer counts the layers).

uniform float u_alpha;

out vec4 frag_color;

void main()
{
    frag_color = vec4(0.0, 0.0, 0.0, u_alpha);
}
