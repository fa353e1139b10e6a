#version 330 core
// One triangle covering the whole image (vertices 0, 1, 2 from
// gl_VertexID: (-1, -1), (3, -1), (-1, 3) in clip space), for a pass that
// touches every pixel the stencil test lets through.

void main()
{
    vec2 p = vec2((gl_VertexID & 1) == 0 ? -1.0 : 3.0, (gl_VertexID & 2) == 0 ? -1.0 : 3.0);
    gl_Position = vec4(p, 0.0, 1.0);
}
