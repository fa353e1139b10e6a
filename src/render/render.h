/* Off-screen rendering of a network: a plain draw list in, RGBA pixels out.
 *
 * The renderer knows nothing of the simulation. Links are anti-aliased
 * thick lines (instanced quads, coverage from the distance to the segment in
 * the fragment shader), coloured by category: passive blue, active ON red,
 * active OFF pale red; nodes optionally as discs. Under the links, the
 * sheet's triangles may be shaded by per-node values through a colour map
 * (a heat map on the deformed network), or drawn flat in colours of their
 * own, overlaps darkened (the links' level of detail, render/lod.h). The
 * view maps a world
 * rectangle onto the image keeping the aspect ratio (the rectangle is
 * centred, the shorter side padded). Multisample anti-aliasing, white
 * background by default. GL context creation sits behind a backend table
 * (render/glctx.h: OSMesa and EGL surfaceless).
 */
#ifndef ANET_RENDER_H
#define ANET_RENDER_H

#include "core/error.h"

typedef enum {
    ANET_LINK_PASSIVE = 0,
    ANET_LINK_ACTIVE_ON = 1,
    ANET_LINK_ACTIVE_OFF = 2
} anet_link_category;

/* What to draw: world coordinates (b), links as node index pairs. */
typedef struct {
    int n_nodes;
    const double *x, *y;
    int n_links;
    const int *a, *b;              /* link ends */
    const unsigned char *category; /* anet_link_category per link */
    /* optional: triangles shaded by node values, drawn under the links */
    int n_faces;
    const int *faces;         /* 3 node indices per triangle */
    const double *node_value; /* per node (finite); needed when n_faces > 0 */
    double value_range;       /* r > 0: values span the map over [-r, r] */
    /* optional: a value per link (finite); when given, each link has the
     * colour map's colour of its value over [-value_range, value_range]
     * instead of its category's colour */
    const double *link_value;
    /* optional: a colour per triangle of faces, RGBA8 (4 bytes a triangle,
     * the alpha its coverage; render/lod.h makes them from the links): the
     * triangles drawn flat in these colours, blended over, after the
     * value-shaded ones (when node_value is given) and before the links;
     * node_value may then be NULL */
    const unsigned char *face_rgba;
    /* with face_rgba, in [0, 1): where k of those triangles overlap a pixel
     * (the sheet folded over itself k times), its colour is multiplied by
     * (1 - face_overlap_shade)^(k - 1), k counted up to
     * ANET_RENDER_MAX_LAYERS; 0: overlaps are not darkened */
    double face_overlap_shade;
} anet_draw_list;

/* The most overlapping layers of coloured triangles told apart (the
 * darkest pixels have (1 - face_overlap_shade)^(ANET_RENDER_MAX_LAYERS - 1)). */
#define ANET_RENDER_MAX_LAYERS 4

typedef struct {
    int width, height; /* pixels, >= 1 */
    int samples;       /* MSAA samples; 0: 4; 1: none (the shaders' coverage still
                          anti-aliases links and discs, docs/rendering.md) */
    float link_width;  /* pixels; 0: 2.0 */
    float node_radius; /* pixels; 0: no nodes drawn */
    /* RGB in [0,1], required (the defaults are the scene's: run/images.h,
       anet_images_colors) */
    float passive[3], active_on[3], active_off[3], node[3], background[3];
    double view[4];       /* world rectangle xmin, xmax, ymin, ymax to show */
    const char *backend;  /* "osmesa", "egl" (render/glctx.h); NULL: the build's default */
    const char *colormap; /* map of the shaded triangles (render/colormap.h); NULL: coolwarm */
} anet_render_desc;

typedef struct anet_renderer anet_renderer;

/* Creates a GL context and the renderer's programs and buffers. NULL with
 * err set (ANET_EIO "no GL context: ..." when no context can be made,
 * ANET_EINPUT for bad sizes). Several renderers may exist one after another
 * in one process. */
anet_renderer *anet_renderer_alloc(const anet_render_desc *desc, anet_error *err);

/* Frees the renderer and destroys its context; NULL is a no-op. */
void anet_renderer_free(anet_renderer *r);

/* Draws dl and reads the image back into rgba (width*height*4 bytes, top
 * row first). ANET_OK or ANET_EIO with err set. */
int anet_renderer_draw(anet_renderer *r, const anet_draw_list *dl, unsigned char *rgba,
                       anet_error *err);

/* Changes the world rectangle shown from the next draw on (as desc->view;
 * all zeros: fit the nodes). ANET_OK or ANET_EINPUT for an empty or
 * non-finite rectangle. */
int anet_renderer_set_view(anet_renderer *r, const double view[4], anet_error *err);

/* "GL_RENDERER; GL_VERSION" of the context (a fingerprint for baselines). */
const char *anet_renderer_info(const anet_renderer *r);

#endif
