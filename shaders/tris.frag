#version 330 core
// A triangle flat in its own colour: texel gl_PrimitiveID (the triangle's
// place in the index buffer) of a buffer texture of one RGBA8 colour per
// triangle, its alpha the triangle's coverage (blended over what is
// there). A triangle of alpha 0 is not drawn, nor counted as a layer in
// the stencil buffer.

uniform samplerBuffer u_colors;

out vec4 frag_color;

void main()
{
    vec4 c = texelFetch(u_colors, gl_PrimitiveID);
    if (c.a <= 0.0)
        discard;
    frag_color = c;
}
