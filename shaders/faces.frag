#version 330 core
// The colour map at position t (clamped to [0, 1]) from a texture of its n
// entries (one row, linear filtering): entry k at t = k / (n - 1) sits at
// the centre of texel k, so the filter interpolates linearly between
// neighbouring entries, as render/colormap.h's anet_colormap_eval does.

uniform sampler2D u_cmap;
uniform float u_entries; // n

in float v_t;

out vec4 frag_color;

void main()
{
    float t = clamp(v_t, 0.0, 1.0);
    float s = (t * (u_entries - 1.0) + 0.5) / u_entries;
    frag_color = vec4(texture(u_cmap, vec2(s, 0.5)).rgb, 1.0);
}
