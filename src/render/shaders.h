/* The GLSL 330 core sources of the shaders in shaders/ (.vert, .frag), embedded at
 * build time by cmake/embed_text.cmake (the generated .c lives in the
 * build directory), so the program never reads shader files at run time.
 * Each is one NUL-terminated string.
 */
#ifndef ANET_SHADERS_H
#define ANET_SHADERS_H

extern const char anet_shader_links_vert[];
extern const char anet_shader_links_frag[];
extern const char anet_shader_nodes_vert[];
extern const char anet_shader_nodes_frag[];
extern const char anet_shader_faces_vert[];
extern const char anet_shader_faces_frag[];
extern const char anet_shader_tris_vert[];
extern const char anet_shader_tris_frag[];
extern const char anet_shader_shade_vert[];
extern const char anet_shader_shade_frag[];

#endif
