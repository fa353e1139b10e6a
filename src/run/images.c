#include "run/images.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "io/movie.h"
#include "io/png.h"
#include "render/lod.h"
#include "render/raster.h"
#include "render/render.h"
#include "scene/overlay.h"
#include "sim/lattice.h"

/* The label of the stress colour bars: sigma_mean (K b^2). */
#define ANET_IMAGES_STRESS_UNITS "\xcf\x83_mean (K b\xc2\xb2)"

/* What a picture of the sheet (a snapshot, the movie's frames, a network
 * heat map) draws, resolved from its keys once. */
typedef struct {
    const anet_scene_picture *pic;
    int links, faces;        /* draws the links; the triangles shaded by sigma_mean */
    int samples;             /* MSAA samples given to the renderer */
    int colorbar;            /* a colour bar over the frame (snapshot, movie) */
    unsigned legend;         /* the legend's entries (ANET_LEGEND_*); 0: none */
    int scale_bar;           /* a scale bar over the frame */
    const anet_colormap *cm; /* the stress colours */
    anet_text *font;         /* NULL: the picture has no text */
    char what[64];           /* "outputs.movie", "outputs.snapshot.[2]": for messages */
} picture;

struct anet_images {
    const anet_scene *scene;
    const anet_sim *sim;
    const char *outdir;
    const char *gl_backend; /* NULL: the default */
    unsigned needs;         /* of the snapshots and the movie (the heat maps ask for the stress) */
    /* the draw list's links and triangles, fixed for the run; categories per image */
    int n_links;
    int *a, *b, *link_of; /* link ends, and the active-link index of each (-1: passive) */
    unsigned char *category;
    int n_faces;
    int *faces;               /* the sheet's triangles (sim/lattice.h), when a picture shades them
                                 or draws the links as them */
    int *face_links;          /* the links on each triangle's edges (render/lod.h), made at the
                                 first picture that draws the links as the triangles */
    unsigned char *face_rgba; /* their colours, per picture */
    anet_lod_coarse *coarse;  /* the coarse mesh of the last step k > 1 drawn */
    int faces_made;           /* faces (and n_faces) are made */
    const char *lod;          /* how the last picture drew its links: "links", "faces", or
                                 NULL (none drawn) */
    unsigned char *rgba;      /* the largest image */
    char *scene_text;         /* the resolved scene, for the PNG text chunks */
    /* snapshots */
    int n_snap;
    int64_t snap_step[ANET_MAX_SNAPSHOTS];
    int snap_done[ANET_MAX_SNAPSHOTS];
    picture snap_pic[ANET_MAX_SNAPSHOTS];
    /* heat maps */
    int n_heat;
    int64_t heat_step[ANET_MAX_HEATMAPS];
    int heat_done[ANET_MAX_HEATMAPS];
    picture heat_pic[ANET_MAX_HEATMAPS];
    /* movie: frame k at step movie_step(k) for k < n_frames */
    int64_t n_frames, next_frame;
    picture movie_pic;
    double movie_range; /* its fixed stress range */
    double movie_view[4];
    int movie_view_set; /* movie_view is fixed (at the first frame) */
    anet_movie *movie;
    double seconds; /* wall clock spent drawing, encoding and writing the pictures */
    anet_renderer *movie_r;
    /* with checkpoints, the movie is written in parts, one between each
     * two checkpoints, joined at the end (anet_images_use_parts) */
    char part_dir[1100]; /* "": one file, no parts */
    int n_parts;         /* parts closed */
};

void anet_images_colors(const anet_scene_picture *pic, anet_render_desc *desc)
{
    static const char *const defaults[5] = {ANET_SCENE_PASSIVE_COLOR, ANET_SCENE_ON_COLOR,
                                            ANET_SCENE_OFF_COLOR, ANET_SCENE_NODE_COLOR,
                                            ANET_SCENE_BACKGROUND_COLOR};
    const char *hex[5] = {pic->passive_color, pic->on_color, pic->off_color, pic->node_color,
                          pic->background};
    float *rgb[5] = {desc->passive, desc->active_on, desc->active_off, desc->node,
                     desc->background};
    for (int k = 0; k < 5; k++) {
        const char *h = hex[k][0] == '#' ? hex[k] : defaults[k];
        for (int c = 0; c < 3; c++) {
            char byte[3] = {h[1 + 2 * c], h[2 + 2 * c], '\0'};
            rgb[k][c] = (float)strtol(byte, NULL, 16) / 255.0f;
        }
    }
}

static void out_path(char *buf, size_t cap, const char *dir, const char *file)
{
    if (file[0] == '/')
        snprintf(buf, cap, "%s", file);
    else
        snprintf(buf, cap, "%s/%s", dir, file);
}

int64_t anet_images_movie_frames(const anet_scene *scene, const anet_sim *sim)
{
    const anet_scene_movie *mv = &scene->outputs.movie;
    if (!mv->enabled)
        return 0;
    double t_end = sim->total_steps * sim->dt, to = mv->to < 0 ? t_end : fmin(mv->to, t_end);
    /* frames at from, from + every, ... up to `to` (rounding-tolerant) */
    return mv->from <= to ? (int64_t)floor((to - mv->from) / mv->every + 1e-9) + 1 : 0;
}

int anet_images_movie_note(const anet_scene *scene, char *buf, size_t n)
{
    const anet_scene_movie *mv = &scene->outputs.movie;
    int w = mv->pic.width & ~1, h = mv->pic.height & ~1;
    if (!mv->enabled || (w == mv->pic.width && h == mv->pic.height))
        return 0;
    snprintf(buf, n,
             "outputs.movie: %d x %d rounded down to %d x %d (H.264 in yuv420p needs "
             "even sizes)",
             mv->pic.width, mv->pic.height, w, h);
    return 1;
}

static int64_t movie_step(const anet_images *im, int64_t k)
{
    const anet_scene_movie *mv = &im->scene->outputs.movie;
    return anet_sim_time_to_step(im->sim, mv->from + k * mv->every);
}

void anet_images_free(anet_images *im)
{
    if (im == NULL)
        return;
    anet_movie_abort(im->movie);
    anet_renderer_free(im->movie_r);
    anet_text_free(im->movie_pic.font);
    for (int i = 0; i < im->n_snap; i++)
        anet_text_free(im->snap_pic[i].font);
    for (int i = 0; i < im->n_heat; i++)
        anet_text_free(im->heat_pic[i].font);
    free(im->a);
    free(im->b);
    free(im->link_of);
    free(im->category);
    free(im->faces);
    free(im->face_links);
    free(im->face_rgba);
    anet_lod_coarse_free(im->coarse);
    free(im->rgba);
    free(im->scene_text);
    free(im);
}

/* The movie's stress range when the scene leaves it "auto": the largest |f|
 * of the protocol times 1 b (an ON link of length b pulling with f adds
 * f b / 2 to sigma_mean at each end; the sheet's response is of that
 * order), or 1 when every f is 0. Fixed for the whole movie. */
static double movie_default_range(const anet_scene *scene)
{
    double *forces = NULL, r = 0.0;
    int *stage_of = NULL, n = 0;
    if (anet_scene_forces(scene, &forces, &stage_of, &n) == ANET_OK)
        for (int i = 0; i < n; i++)
            r = fmax(r, fabs(forces[i]));
    free(forces);
    free(stage_of);
    return r > 0.0 ? r : 1.0;
}

/* The legend's entries for the network's links: passive if it has
 * passive links, active ON and OFF if it has active ones. */
static unsigned legend_kinds(const anet_images *im)
{
    unsigned kinds = 0;
    for (int l = 0; l < im->n_links; l++)
        kinds |= im->link_of[l] < 0 ? ANET_LEGEND_PASSIVE : ANET_LEGEND_ACTIVE;
    return kinds;
}

/* How a picture is resolved from its keys (picture_setup). */
enum {
    PIC_MOVIE = 1, /* the movie: samples "auto" is 1 for links only; a scale bar
                      only where the view is fixed */
    PIC_TEXT = 2,  /* needs its font whatever its keys say (a heat map's title) */
    PIC_MARKS = 4  /* has the legend and scale bar keys (snapshots, the movie) */
};

/* Resolves picture p of keys pic: what it draws, its samples, colour map,
 * legend and scale bar, and its font (opened now, so a missing font fails
 * before the run, naming the key). */
static int picture_setup(const anet_images *im, picture *p, const anet_scene_picture *pic,
                         int color, unsigned how, int line, const char *what, anet_error *err)
{
    int movie = (how & PIC_MOVIE) != 0, marks = (how & PIC_MARKS) != 0;
    p->pic = pic;
    p->links = color != ANET_COLOR_STRESS;
    p->faces = color != ANET_COLOR_LINKS;
    /* "auto": one sample for a movie of the links; else the renderer's default (4,
     * or fewer where GL offers fewer, e.g. softpipe) */
    p->samples = pic->samples > 0 ? pic->samples : movie && !p->faces ? 1 : 0;
    p->colorbar = p->faces && pic->colorbar;
    p->legend = marks && pic->legend && p->links ? legend_kinds(im) : 0;
    /* a movie that re-frames every frame has no one scale */
    p->scale_bar = marks && pic->scale_bar && !(movie && pic->view != ANET_VIEW_SHEET);
    snprintf(p->what, sizeof p->what, "%s", what);
    p->font = NULL;
    p->cm = anet_colormap_lookup(anet_scene_colormap(pic->colormap));
    if (p->cm == NULL) /* the scene's names are the render layer's (tests/test_scene.c) */
        return anet_error_set(err, ANET_EINPUT, "%s: %s.colormap: no such colour map",
                              im->scene->source, what);
    if (!((how & PIC_TEXT) || pic->overlay[0] != '\0' || p->colorbar || p->legend || p->scale_bar))
        return ANET_OK;
    anet_error e;
    anet_error_reset(&e);
    p->font = anet_text_alloc(pic->font, pic->font_size, &e);
    if (p->font == NULL) {
        char at[64] = "";
        if (line > 0)
            snprintf(at, sizeof at, "%d:", line);
        return anet_error_set(err, e.status, "%s:%s %s.font: %s", im->scene->source, at, what,
                              e.text);
    }
    return ANET_OK;
}

/* The sheet's triangles, once. */
static int make_faces(anet_images *im, anet_error *err)
{
    if (im->faces_made)
        return ANET_OK;
    im->n_faces = anet_lattice_faces(im->sim->lat, &im->faces, err);
    if (im->n_faces < 0) {
        im->n_faces = 0;
        return err->status;
    }
    im->faces_made = 1;
    return ANET_OK;
}

/* The links on the triangles' edges and room for their colours, once:
 * the level of detail's (render/lod.h). */
static int make_lod(anet_images *im, anet_error *err)
{
    int rc = make_faces(im, err);
    if (rc != ANET_OK || im->face_rgba != NULL)
        return rc;
    rc = anet_lod_face_links(im->sim->lat->n_nodes, im->n_links, im->a, im->b, im->n_faces,
                             im->faces, &im->face_links, err);
    if (rc != ANET_OK)
        return rc;
    im->face_rgba = malloc(4 * (size_t)(im->n_faces > 0 ? im->n_faces : 1));
    if (im->face_rgba == NULL)
        return anet_error_set(err, ANET_ENOMEM, "images: out of memory for %d triangles' colours",
                              im->n_faces);
    return ANET_OK;
}

/* The coarse mesh of step k (render/lod.h), made when the step differs
 * from the last one's. */
static int make_coarse(anet_images *im, int k, anet_error *err)
{
    if (im->coarse != NULL && im->coarse->k == k)
        return ANET_OK;
    anet_lod_coarse_free(im->coarse);
    const anet_lattice *lat = im->sim->lat;
    im->coarse = anet_lod_coarse_alloc(lat->rows, lat->cols, k, im->n_faces, im->faces, err);
    return im->coarse != NULL ? ANET_OK : err->status;
}

int anet_images_lod_faces(const anet_scene_picture *pic, double px_per_b)
{
    if (pic->lod == ANET_LOD_LINKS)
        return 0;
    return pic->lod == ANET_LOD_FACES || px_per_b <= anet_lod_threshold(pic->link_width);
}

/* The pictures' settings, and what the images observer needs computed. */
static int pictures_setup(anet_images *im, anet_error *err)
{
    const anet_scene *scene = im->scene;
    char what[64];
    int rc = ANET_OK, shades = 0, uses_rg = 0;
    for (int i = 0; i < im->n_snap && rc == ANET_OK; i++) {
        const anet_scene_snapshot *sn = &scene->snapshots[i];
        snprintf(what, sizeof what, "outputs.snapshot.[%d]", i);
        rc = picture_setup(im, &im->snap_pic[i], &sn->pic, sn->color, PIC_MARKS, sn->line, what,
                           err);
        shades |= im->snap_pic[i].faces;
        int rg = 0;
        anet_overlay_check(sn->pic.overlay, &rg, what, sizeof what);
        uses_rg |= rg;
    }
    for (int i = 0; i < im->n_heat && rc == ANET_OK; i++) {
        const anet_scene_heatmap *hm = &scene->heatmaps[i];
        snprintf(what, sizeof what, "outputs.heatmap.[%d]", i);
        int net = hm->layout == ANET_LAYOUT_NETWORK;
        /* the network map is a still picture of the sheet: its scale bar */
        rc = picture_setup(im, &im->heat_pic[i], &hm->pic,
                           net ? ANET_COLOR_STRESS : ANET_COLOR_LINKS,
                           (hm->title || hm->pic.colorbar ? PIC_TEXT : 0) | (net ? PIC_MARKS : 0),
                           hm->line, what, err);
        im->heat_pic[i].colorbar = 0; /* the composed image carries it (render/raster.h) */
        shades |= net;
    }
    const anet_scene_movie *mv = &scene->outputs.movie;
    if (rc == ANET_OK && mv->enabled) {
        rc = picture_setup(im, &im->movie_pic, &mv->pic, mv->color, PIC_MOVIE | PIC_MARKS, 0,
                           "outputs.movie", err);
        shades |= im->movie_pic.faces;
        int rg = 0;
        anet_overlay_check(mv->pic.overlay, &rg, what, sizeof what);
        uses_rg |= rg;
        im->movie_range = mv->pic.range > 0.0 ? mv->pic.range : movie_default_range(scene);
        if (im->movie_pic.faces)
            im->needs |= ANET_NEED_STRESS;
    }
    for (int i = 0; i < im->n_snap; i++)
        if (im->snap_pic[i].faces)
            im->needs |= ANET_NEED_STRESS;
    if (uses_rg)
        im->needs |= ANET_NEED_RG;
    if (rc == ANET_OK && shades)
        rc = make_faces(im, err);
    return rc;
}

static double wall_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

double anet_images_seconds(const anet_images *im)
{
    return im != NULL ? im->seconds : 0.0;
}

anet_images *anet_images_alloc(const anet_scene *scene, const anet_sim *sim, const char *outdir,
                               const char *gl_backend, anet_error *err)
{
    const double t0 = wall_now();
    const anet_lattice *lat = sim->lat;
    const anet_scene_movie *mv = &scene->outputs.movie;
    anet_images *im = calloc(1, sizeof *im);
    if (im == NULL)
        goto nomem;
    im->scene = scene;
    im->sim = sim;
    im->outdir = outdir;
    im->gl_backend = gl_backend;
    im->n_snap = scene->n_snapshots;
    size_t pixels = 0;
    for (int i = 0; i < im->n_snap; i++) {
        const anet_scene_snapshot *sn = &scene->snapshots[i];
        im->snap_step[i] = sn->at < 0 ? sim->total_steps : anet_sim_time_to_step(sim, sn->at);
        if ((size_t)sn->pic.width * sn->pic.height > pixels)
            pixels = (size_t)sn->pic.width * sn->pic.height;
    }
    im->n_heat = scene->n_heatmaps;
    for (int i = 0; i < im->n_heat; i++) {
        const anet_scene_heatmap *hm = &scene->heatmaps[i];
        im->heat_step[i] = hm->at < 0 ? sim->total_steps : anet_sim_time_to_step(sim, hm->at);
        if (hm->layout == ANET_LAYOUT_NETWORK && (size_t)hm->pic.width * hm->pic.height > pixels)
            pixels = (size_t)hm->pic.width * hm->pic.height;
    }
    if (mv->enabled) {
        im->n_frames = anet_images_movie_frames(scene, sim);
        if ((size_t)mv->pic.width * mv->pic.height > pixels)
            pixels = (size_t)mv->pic.width * mv->pic.height;
    }
    size_t m = (size_t)(lat->n_bonds > 0 ? lat->n_bonds : 1);
    im->a = malloc(m * sizeof *im->a);
    im->b = malloc(m * sizeof *im->b);
    im->link_of = malloc(m * sizeof *im->link_of);
    im->category = malloc(m);
    im->rgba = malloc(pixels * 4 > 0 ? pixels * 4 : 4);
    im->scene_text = anet_scene_text(scene);
    if (!im->a || !im->b || !im->link_of || !im->category || !im->rgba || !im->scene_text)
        goto nomem;
    for (int sl = 0, link = 0; sl < lat->n_slots; sl++) {
        if (!lat->slot_kept[sl])
            continue;
        im->a[im->n_links] = lat->slot_a[sl];
        im->b[im->n_links] = lat->slot_b[sl];
        im->link_of[im->n_links] = sim->slot_active[sl] ? link++ : -1;
        im->n_links++;
    }
    if (pictures_setup(im, err) != ANET_OK) {
        anet_images_free(im);
        return NULL;
    }
    im->seconds = wall_now() - t0;
    return im;
nomem:
    anet_images_free(im);
    anet_error_set(err, ANET_ENOMEM, "images: out of memory");
    return NULL;
}

static int64_t images_next(void *ctx, const anet_segment *seg, int64_t from)
{
    (void)seg;
    anet_images *im = ctx;
    int64_t best = INT64_MAX;
    for (int i = 0; i < im->n_snap; i++)
        if (!im->snap_done[i] && im->snap_step[i] >= from && im->snap_step[i] < best)
            best = im->snap_step[i];
    /* frames falling on the same step (every < dt) are each encoded */
    if (im->next_frame < im->n_frames) {
        int64_t s = movie_step(im, im->next_frame);
        if (s < from)
            s = from;
        if (s < best)
            best = s;
    }
    return best;
}

/* The world rectangle an image shows: the undeformed sheet's bounding box
 * ("sheet") or the current one ("fit"), with the margin (a fraction of the
 * larger side, at least 1 b) on every side. */
static void view_box(const anet_scene_picture *p, const anet_lattice *lat, const double *x,
                     const double *y, double view[4], double *pad_out)
{
    const double *px = p->view == ANET_VIEW_SHEET ? lat->x0 : x;
    const double *py = p->view == ANET_VIEW_SHEET ? lat->y0 : y;
    double x0 = px[0], x1 = px[0], y0 = py[0], y1 = py[0];
    for (int i = 1; i < lat->n_nodes; i++) {
        x0 = fmin(x0, px[i]);
        x1 = fmax(x1, px[i]);
        y0 = fmin(y0, py[i]);
        y1 = fmax(y1, py[i]);
    }
    double pad = p->margin * fmax(fmax(x1 - x0, y1 - y0), 1.0);
    if (pad_out != NULL)
        *pad_out = pad;
    view[0] = x0 - pad;
    view[1] = x1 + pad;
    view[2] = y0 - pad;
    view[3] = y1 + pad;
}

/* The renderer of picture p; NULL with err set, naming the picture. */
static anet_renderer *picture_renderer(const anet_images *im, const picture *p,
                                       const double view[4], anet_error *err)
{
    anet_render_desc desc = {0};
    desc.width = p->pic->width;
    desc.height = p->pic->height;
    desc.samples = p->samples;
    desc.backend = im->gl_backend;
    desc.link_width = (float)p->pic->link_width;
    desc.node_radius = (float)p->pic->node_radius;
    desc.colormap = p->cm->name;
    const anet_scene_picture *pic = p->pic;
    anet_images_colors(pic, &desc);
    memcpy(desc.view, view, sizeof desc.view);
    anet_error e;
    anet_error_reset(&e);
    anet_renderer *r = anet_renderer_alloc(&desc, &e);
    if (r == NULL)
        anet_error_set(err, e.status, "%s: %s", p->what, e.text);
    return r;
}

/* Pixels per b of a w x h image showing the world rectangle view (the
 * renderer's scale: one for both axes, the rectangle fitted whole). */
static double view_scale(const double view[4], int w, int h)
{
    return fmin(w / (view[1] - view[0]), h / (view[3] - view[2]));
}

/* The thickness of the legend's swatches and of the scale bar: a fifth of
 * the text size, at least 2 pixels. */
static int mark_thickness(const anet_text *font)
{
    int t = (int)lround(anet_text_pixel_size(font) / 5.0);
    return t < 2 ? 2 : t;
}

/* The colour bar of a w x h frame: its description (ink: room for 3). */
static void frame_colorbar(const anet_scene_picture *pic, int h, unsigned char ink[3],
                           anet_colorbar_desc *cb)
{
    memset(cb, 0, sizeof *cb);
    anet_images_ink(pic, ink); /* readable on a dark background too */
    cb->bar_height = h / 2 > 2 ? h / 2 : 2;
    cb->units = ANET_IMAGES_STRESS_UNITS;
    cb->ink = ink;
}

/* The legend's entries, top to bottom: the kind that lists each, its label. */
static const struct {
    unsigned kind;
    const char *label;
} legend_entries[3] = {{ANET_LEGEND_PASSIVE, "passive"},
                       {ANET_LEGEND_ACTIVE, "active ON"},
                       {ANET_LEGEND_ACTIVE, "active OFF"}};

/* The legend's swatch length at em pixels to the em (1.5 em), and the
 * column its labels start at (0.4 em beyond the swatch, 16 from the left). */
static int legend_swatch(int em)
{
    return (int)lround(1.5 * em);
}

static int legend_label_x(int em)
{
    return 16 + legend_swatch(em) + (int)lround(0.4 * em);
}

/* The sides of the image a mark sits on, which it takes from the sheet
 * when it would cover it. */
enum { SIDE_TOP, SIDE_BOTTOM, SIDE_RIGHT };

/* A mark's box, pixels [x0, x1) x [y0, y1), and its side. */
typedef struct {
    int x0, y0, x1, y1, side;
} mark_box;

/* The box of picture p's scale bar on a w x h image at px_per_b (its bar
 * or its label, the wider). */
static int scale_bar_box(const picture *p, double px_per_b, int w, int h, mark_box *b,
                         anet_error *err)
{
    double len_b = anet_images_scale_bar_length(px_per_b, w);
    int len = (int)lround(len_b * px_per_b);
    char label[48];
    snprintf(label, sizeof label, "%g b", len_b);
    anet_text_extent e;
    int rc = anet_text_measure(p->font, label, &e, err);
    if (rc != ANET_OK)
        return rc;
    int wide = len > e.width ? len : e.width, th = mark_thickness(p->font);
    *b = (mark_box){w - 16 - wide,
                    h - 12 - th - (int)lround(anet_text_pixel_size(p->font) / 5.0) - e.height,
                    w - 16, h - 12, SIDE_BOTTOM};
    return ANET_OK;
}

/* The boxes of picture p's marks on a w x h frame fr (as draw places
 * them; the overlay's 2 em wider than its text, so that a movie's later
 * times fit; the scale bar's at px_per_b, placed last): up to 4 into b. */
static int mark_boxes(const picture *p, double range, const anet_frame *fr, int w, int h,
                      double px_per_b, mark_box b[4], int *n, anet_error *err)
{
    *n = 0;
    if (p->font == NULL)
        return ANET_OK;
    const anet_scene_picture *pic = p->pic;
    int asc, desc, em = anet_text_pixel_size(p->font), rc = ANET_OK;
    anet_text_line(p->font, &asc, &desc);
    int line = asc + desc;
    anet_text_extent e;
    if (pic->overlay[0] != '\0') {
        char text[4 * ANET_OVERLAY_MAX];
        anet_overlay_values v = {fr->t, fr->segment->force, fr->rg, fr->step, fr->n_on};
        anet_overlay_format(pic->overlay, &v, text, sizeof text);
        if ((rc = anet_text_measure(p->font, text, &e, err)) != ANET_OK)
            return rc;
        b[(*n)++] = (mark_box){16, 12, 16 + e.width + 2 * em, 12 + e.height, SIDE_TOP};
    }
    if (p->legend) {
        int rows = 0, wide = 0;
        for (int k = 0; k < 3; k++) {
            if (!(p->legend & legend_entries[k].kind))
                continue;
            if ((rc = anet_text_measure(p->font, legend_entries[k].label, &e, err)) != ANET_OK)
                return rc;
            wide = e.width > wide ? e.width : wide;
            rows++;
        }
        b[(*n)++] =
            (mark_box){16, h - 12 - rows * line, legend_label_x(em) + wide, h - 12, SIDE_BOTTOM};
    }
    if (p->colorbar) {
        anet_colorbar_desc cb;
        unsigned char ink[3];
        frame_colorbar(pic, h, ink, &cb);
        anet_colorbar_layout lay;
        if ((rc = anet_raster_colorbar_layout(&cb, range, p->font, &lay, err)) != ANET_OK)
            return rc;
        int y0 = (h - lay.height) / 2;
        b[(*n)++] = (mark_box){w - lay.width - 16, y0, w - 16, y0 + lay.height, SIDE_RIGHT};
    }
    if (p->scale_bar)
        rc = scale_bar_box(p, px_per_b, w, h, &b[(*n)++], err);
    return rc;
}

/* The view of picture p for frame fr (docs/rendering.md "Legend, scale bar
 * and text"): view_box's, unless a mark would cover the sheet (its box
 * meets the sheet's bounding box as drawn, grown by the line's half width
 * and the node radius and a pixel); then the box with its margin is fitted
 * into the image less the sides those marks take (each up to its box and 4
 * pixels more), again until no mark left covers it. */
static int picture_view(const anet_images *im, const picture *p, double range, const anet_frame *fr,
                        double view[4], anet_error *err)
{
    const anet_scene_picture *pic = p->pic;
    double pad; /* the view less pad on every side is the sheet's box */
    view_box(pic, im->sim->lat, fr->x, fr->y, view, &pad);
    mark_box b[4];
    int n = 0, w = pic->width, h = pic->height;
    double vw = view[1] - view[0], vh = view[3] - view[2];
    int rc = mark_boxes(p, range, fr, w, h, view_scale(view, w, h), b, &n, err);
    if (rc != ANET_OK || n == 0)
        return rc;
    double cx = 0.5 * (view[0] + view[1]), cy = 0.5 * (view[2] + view[3]);
    double grow = 0.5 * pic->link_width + pic->node_radius + 1.0;
    int side[3] = {0, 0, 0}, reserved[4] = {0, 0, 0, 0}, moved = 0;
    double s = 0.0, px = 0.0, py = 0.0; /* scale and the view centre's pixel */
    for (int pass = 0; pass <= n; pass++) {
        double iw = w - side[SIDE_RIGHT], ih = h - side[SIDE_TOP] - side[SIDE_BOTTOM];
        if (iw < 16 || ih < 16)
            return ANET_OK; /* no room: the marks cover the sheet */
        s = fmin(iw / vw, ih / vh);
        px = 0.5 * iw;
        py = side[SIDE_TOP] + 0.5 * ih;
        /* the scale bar's length follows the scale (it is the last box) */
        if (p->scale_bar && !reserved[n - 1] &&
            (rc = scale_bar_box(p, s, w, h, &b[n - 1], err)) != ANET_OK)
            return rc;
        double x0 = px + s * (view[0] + pad - cx) - grow, x1 = px + s * (view[1] - pad - cx) + grow;
        double y0 = py - s * (view[3] - pad - cy) - grow, y1 = py - s * (view[2] + pad - cy) + grow;
        int more = 0;
        for (int k = 0; k < n; k++) {
            if (reserved[k] || b[k].x1 <= x0 || b[k].x0 >= x1 || b[k].y1 <= y0 || b[k].y0 >= y1)
                continue;
            int need = b[k].side == SIDE_TOP      ? b[k].y1 + 4
                       : b[k].side == SIDE_BOTTOM ? h - b[k].y0 + 4
                                                  : w - b[k].x0 + 4;
            side[b[k].side] = need > side[b[k].side] ? need : side[b[k].side];
            reserved[k] = more = moved = 1;
        }
        if (!more)
            break;
    }
    if (!moved)
        return ANET_OK;
    /* the world rectangle of the whole image at scale s, the view's centre
     * at pixel (px, py) */
    double wx = w / s, wy = h / s;
    double left = cx - px / s, top = cy + py / s;
    view[0] = left;
    view[1] = left + wx;
    view[2] = top - wy;
    view[3] = top;
    return ANET_OK;
}

/* Draws the frame as picture p with renderer r into im->rgba: the shaded
 * triangles (stress over [-range, range]), the links, then on the CPU the
 * colour bar, the legend, the scale bar and the overlay text. fixed: the
 * view to show (a movie's, fixed at its first frame), or NULL for the
 * frame's own (picture_view). */
static int draw(anet_images *im, anet_renderer *r, const picture *p, double range,
                const anet_frame *fr, const double *fixed, anet_error *err)
{
    const anet_scene_picture *pic = p->pic;
    const unsigned char *on = anet_switching_states(im->sim->sw);
    for (int l = 0; l < im->n_links; l++)
        im->category[l] = im->link_of[l] < 0   ? ANET_LINK_PASSIVE
                          : on[im->link_of[l]] ? ANET_LINK_ACTIVE_ON
                                               : ANET_LINK_ACTIVE_OFF;
    double view[4];
    int rc = ANET_OK;
    if (fixed != NULL)
        memcpy(view, fixed, sizeof view);
    else
        rc = picture_view(im, p, range, fr, view, err);
    if (rc == ANET_OK)
        rc = anet_renderer_set_view(r, view, err);
    if (rc != ANET_OK)
        return rc;
    int w = pic->width, h = pic->height, stride = 4 * w;
    /* the links one by one, or as the sheet's triangles (render/lod.h) */
    double px_per_b = view_scale(view, w, h);
    int lod_faces = p->links && anet_images_lod_faces(pic, px_per_b);
    if (lod_faces && (rc = make_lod(im, err)) != ANET_OK)
        return rc;
    im->lod = !p->links ? NULL : lod_faces ? "faces" : "links";
    anet_draw_list dl = {0};
    dl.n_nodes = im->sim->lat->n_nodes;
    dl.x = fr->x;
    dl.y = fr->y;
    dl.category = im->category;
    if (p->links && !lod_faces) {
        dl.n_links = im->n_links;
        dl.a = im->a;
        dl.b = im->b;
    }
    if (p->faces || lod_faces) {
        dl.n_faces = im->n_faces;
        dl.faces = im->faces;
    }
    if (p->faces) {
        dl.node_value = fr->sigma_mean;
        dl.value_range = range;
    }
    if (lod_faces) {
        anet_render_desc colors = {0};
        anet_images_colors(pic, &colors);
        colors.link_width = (float)pic->link_width;
        anet_lod_face_colors(&dl, im->face_links, &colors, px_per_b, im->face_rgba);
        dl.face_rgba = im->face_rgba;
        dl.face_overlap_shade = ANET_LOD_OVERLAP_SHADE;
        /* triangles far under a pixel: every k-th node's where the sheet
         * does not fold (not under the stress's triangles, which need the
         * fine ones) */
        int k = p->faces || im->n_faces == 0 ? 1 : anet_lod_step(px_per_b, pic->link_width);
        if (k > 1) {
            if ((rc = make_coarse(im, k, err)) != ANET_OK)
                return rc;
            if ((dl.n_faces = anet_lod_coarse_mesh(im->coarse, &dl, im->face_rgba, err)) < 0)
                return err->status;
            dl.faces = im->coarse->faces;
            dl.face_rgba = im->coarse->rgba;
        }
    }
    if ((rc = anet_renderer_draw(r, &dl, im->rgba, err)) != ANET_OK)
        return rc;
    if (p->colorbar) {
        anet_colorbar_desc cb;
        unsigned char ink[3];
        frame_colorbar(pic, h, ink, &cb);
        anet_colorbar_layout lay;
        rc = anet_raster_colorbar_layout(&cb, range, p->font, &lay, err);
        if (rc == ANET_OK)
            rc = anet_raster_colorbar(im->rgba, w, h, stride, w - lay.width - 16,
                                      (h - lay.height) / 2, &cb, range, p->cm, p->font, NULL, err);
        if (rc != ANET_OK)
            return rc;
    }
    anet_images_marks m = {p->legend, p->scale_bar ? view_scale(view, w, h) : 0.0};
    anet_overlay_values v = {fr->t, fr->segment->force, fr->rg, fr->step, fr->n_on};
    return anet_images_annotate(p->font, pic, &m, &v, im->rgba, w, h, err);
}

void anet_images_ink(const anet_scene_picture *pic, unsigned char ink[3])
{
    anet_render_desc d = {0};
    anet_images_colors(pic, &d);
    /* relative luminance of the background, on its sRGB values */
    double y = 0.2126 * d.background[0] + 0.7152 * d.background[1] + 0.0722 * d.background[2];
    unsigned char v = y < 0.5 ? 221 : 34;
    ink[0] = ink[1] = ink[2] = v;
}

/* Fills the rectangle [x0, x0 + w) x [y0, y0 + h) of the image, clipped. */
static void fill_rect(unsigned char *rgba, int iw, int ih, int x0, int y0, int w, int h,
                      const unsigned char rgb[3])
{
    for (int y = y0 < 0 ? 0 : y0; y < y0 + h && y < ih; y++)
        for (int x = x0 < 0 ? 0 : x0; x < x0 + w && x < iw; x++) {
            unsigned char *q = rgba + 4 * ((size_t)y * iw + x);
            q[0] = rgb[0];
            q[1] = rgb[1];
            q[2] = rgb[2];
            q[3] = 255;
        }
}

/* The legend (docs/scenes.md "Legend and scale bar"): one entry a line of
 * the font, the last line's bottom 12 pixels above the image's bottom; each
 * a swatch (1.5 em x mark_thickness, centred on its line, 16 pixels from
 * the left) in the link kind's colour, its label 0.4 em to the right. */
static int draw_legend(anet_text *font, const anet_scene_picture *pic, unsigned kinds,
                       const unsigned char ink[3], unsigned char *rgba, int w, int h,
                       anet_error *err)
{
    anet_render_desc d = {0};
    anet_images_colors(pic, &d);
    const float *rgb[3] = {d.passive, d.active_on, d.active_off}; /* legend_entries' */
    int n = 0, asc, desc, em = anet_text_pixel_size(font);
    for (int k = 0; k < 3; k++)
        n += (kinds & legend_entries[k].kind) != 0;
    anet_text_line(font, &asc, &desc);
    int line = asc + desc, th = mark_thickness(font);
    int y = h - 12 - n * line;
    for (int k = 0; k < 3; k++) {
        if (!(kinds & legend_entries[k].kind))
            continue;
        unsigned char c[3];
        for (int ch = 0; ch < 3; ch++)
            c[ch] = (unsigned char)lround(255.0 * rgb[k][ch]);
        fill_rect(rgba, w, h, 16, y + (line - th) / 2, legend_swatch(em), th, c);
        int rc = anet_text_draw(font, rgba, w, h, 4 * w, legend_label_x(em), y, ANET_TEXT_TOP_LEFT,
                                ink, legend_entries[k].label, NULL, err);
        if (rc != ANET_OK)
            return rc;
        y += line;
    }
    return ANET_OK;
}

double anet_images_scale_bar_length(double px_per_b, int w)
{
    if (!(px_per_b > 0.0) || !isfinite(px_per_b) || w < 1)
        return 0.0;
    double most = w / 5.0 / px_per_b; /* b */
    double p = pow(10.0, floor(log10(most)));
    /* the largest of 5, 2, 1 times p that fits (p itself always does, up
     * to rounding) */
    static const double m[3] = {5.0, 2.0, 1.0};
    for (int k = 0; k < 3; k++)
        if (m[k] * p <= most * (1.0 + 1e-12))
            return m[k] * p;
    return p / 2.0; /* log10 rounded up: the next smaller step fits */
}

/* The scale bar (docs/scenes.md "Legend and scale bar"): L b long
 * (anet_images_scale_bar_length), mark_thickness thick, its right end 16
 * pixels from the image's right edge and its bottom 12 above the bottom;
 * its label "L b" centred over it, a fifth of the text size above. */
static int draw_scale_bar(anet_text *font, double px_per_b, const unsigned char ink[3],
                          unsigned char *rgba, int w, int h, anet_error *err)
{
    double len_b = anet_images_scale_bar_length(px_per_b, w);
    if (len_b <= 0.0)
        return ANET_OK;
    int len = (int)lround(len_b * px_per_b), th = mark_thickness(font);
    if (len < 1)
        len = 1;
    int x = w - 16 - len, y = h - 12 - th;
    fill_rect(rgba, w, h, x, y, len, th, ink);
    char label[48];
    snprintf(label, sizeof label, "%g b", len_b);
    anet_text_extent ext;
    int rc = anet_text_measure(font, label, &ext, err);
    if (rc != ANET_OK)
        return rc;
    int gap = (int)lround(anet_text_pixel_size(font) / 5.0);
    return anet_text_draw(font, rgba, w, h, 4 * w, x + len / 2 - ext.width / 2,
                          y - gap - ext.height, ANET_TEXT_TOP_LEFT, ink, label, NULL, err);
}

int anet_images_annotate(anet_text *font, const anet_scene_picture *pic, const anet_images_marks *m,
                         const anet_overlay_values *v, unsigned char *rgba, int w, int h,
                         anet_error *err)
{
    if (font == NULL)
        return ANET_OK;
    unsigned char ink[3];
    anet_images_ink(pic, ink);
    int rc = ANET_OK;
    if (m->legend)
        rc = draw_legend(font, pic, m->legend, ink, rgba, w, h, err);
    if (rc == ANET_OK && m->px_per_b > 0.0)
        rc = draw_scale_bar(font, m->px_per_b, ink, rgba, w, h, err);
    if (rc != ANET_OK || pic->overlay[0] == '\0')
        return rc;
    char text[4 * ANET_OVERLAY_MAX];
    anet_overlay_format(pic->overlay, v, text, sizeof text);
    return anet_text_draw(font, rgba, w, h, 4 * w, 16, 12, ANET_TEXT_TOP_LEFT, ink, text, NULL,
                          err);
}

/* The stress range of a still image: the scene's, else from the data. */
static double still_range(const anet_images *im, const anet_scene_picture *pic,
                          const anet_frame *fr)
{
    return pic->range > 0.0
               ? pic->range
               : anet_raster_symmetric_range(fr->sigma_mean, (size_t)im->sim->lat->n_nodes);
}

static int write_png(anet_images *im, const char *file, const unsigned char *rgba, int w, int h,
                     const anet_frame *fr, char *renderer, double range, const char *lod,
                     anet_error *err)
{
    char path[1100], t[64], r[64];
    out_path(path, sizeof path, im->outdir, file);
    snprintf(t, sizeof t, "%.10g", fr->t);
    snprintf(r, sizeof r, "%.10g", range);
    anet_png_text text[6] = {
        {"Software", "anet " ANET_VERSION}, {"anet:time", t}, {"anet:scene", im->scene_text}};
    int n = 3;
    if (renderer != NULL)
        text[n++] = (anet_png_text){"anet:renderer", renderer};
    if (range > 0.0)
        text[n++] = (anet_png_text){"anet:range", r};
    char how[8];
    if (lod != NULL) { /* how the links were drawn (docs/rendering.md "Level of detail") */
        snprintf(how, sizeof how, "%s", lod);
        text[n++] = (anet_png_text){"anet:lod", how};
    }
    return anet_png_write(path, rgba, w, h, 4 * w, 4, text, n, err);
}

static int write_snapshot(anet_images *im, int i, const anet_frame *fr, anet_error *err)
{
    const anet_scene_snapshot *sn = &im->scene->snapshots[i];
    const picture *p = &im->snap_pic[i];
    double range = p->faces ? still_range(im, &sn->pic, fr) : 0.0;
    double view[4];
    if (picture_view(im, p, range, fr, view, err) != ANET_OK)
        return err->status;
    anet_renderer *r = picture_renderer(im, p, view, err);
    int rc = r ? draw(im, r, p, range, fr, view, err) : err->status;
    if (rc == ANET_OK) {
        char gl[512];
        snprintf(gl, sizeof gl, "%s", anet_renderer_info(r));
        rc = write_png(im, sn->file, im->rgba, sn->pic.width, sn->pic.height, fr, gl, range,
                       im->lod, err);
    }
    anet_renderer_free(r);
    return rc;
}

/* The file of movie part k. */
static void part_path(const anet_images *im, int k, char *buf, size_t n)
{
    snprintf(buf, n, "%s/movie-%04d.mp4", im->part_dir, k);
}

static int movie_frame(anet_images *im, const anet_frame *fr, anet_error *err)
{
    const anet_scene_movie *mv = &im->scene->outputs.movie;
    if (!im->movie_view_set) { /* the view is fixed at the first frame */
        if (picture_view(im, &im->movie_pic, im->movie_range, fr, im->movie_view, err) != ANET_OK)
            return err->status;
        im->movie_view_set = 1;
    }
    if (im->movie_r == NULL &&
        (im->movie_r = picture_renderer(im, &im->movie_pic, im->movie_view, err)) == NULL)
        return err->status;
    if (im->movie == NULL) {
        char path[1200];
        if (im->part_dir[0] != '\0')
            part_path(im, im->n_parts, path, sizeof path);
        else
            out_path(path, sizeof path, im->outdir, mv->file);
        anet_movie_desc md = {mv->pic.width, mv->pic.height, mv->fps, mv->crf, mv->preset, 0};
        im->movie = anet_movie_open(path, &md, err);
        if (im->movie == NULL)
            return err->status;
    }
    /* view "sheet" shows the first frame's view throughout; "fit" its own */
    const double *fixed = mv->pic.view == ANET_VIEW_SHEET ? im->movie_view : NULL;
    int rc = draw(im, im->movie_r, &im->movie_pic, im->movie_range, fr, fixed, err);
    return rc == ANET_OK ? anet_movie_frame(im->movie, im->rgba, err) : rc;
}

static int images_observe(void *ctx, const anet_frame *fr, anet_error *err)
{
    anet_images *im = ctx;
    const double t0 = wall_now();
    int rc = ANET_OK;
    for (int i = 0; i < im->n_snap && rc == ANET_OK; i++)
        if (!im->snap_done[i] && im->snap_step[i] == fr->step) {
            im->snap_done[i] = 1;
            rc = write_snapshot(im, i, fr, err);
        }
    while (rc == ANET_OK && im->next_frame < im->n_frames &&
           movie_step(im, im->next_frame) <= fr->step) {
        rc = movie_frame(im, fr, err);
        im->next_frame++;
    }
    im->seconds += wall_now() - t0;
    return rc;
}

/* Closes the movie file (or part) being written. */
static int close_movie(anet_images *im, anet_error *err)
{
    if (im->movie == NULL)
        return ANET_OK;
    anet_movie *m = im->movie;
    im->movie = NULL;
    int rc = anet_movie_close(m, err);
    if (rc == ANET_OK && im->part_dir[0] != '\0')
        im->n_parts++;
    return rc;
}

static int join_parts(anet_images *im, anet_error *err);

int anet_images_finish(anet_images *im, anet_error *err)
{
    if (im == NULL)
        return ANET_OK;
    const double t0 = wall_now();
    int rc = join_parts(im, err);
    im->seconds += wall_now() - t0;
    return rc;
}

/* Closes the movie and joins its parts into the movie's file. */
static int join_parts(anet_images *im, anet_error *err)
{
    int rc = close_movie(im, err);
    if (rc != ANET_OK || im->part_dir[0] == '\0' || im->n_parts == 0)
        return rc;
    char path[1100];
    out_path(path, sizeof path, im->outdir, im->scene->outputs.movie.file);
    char(*names)[1200] = malloc((size_t)im->n_parts * sizeof *names);
    const char **parts = malloc((size_t)im->n_parts * sizeof *parts);
    if (names == NULL || parts == NULL)
        rc = anet_error_set(err, ANET_ENOMEM, "%s: out of memory", path);
    for (int k = 0; rc == ANET_OK && k < im->n_parts; k++) {
        part_path(im, k, names[k], sizeof names[k]);
        parts[k] = names[k];
    }
    if (rc == ANET_OK)
        rc = anet_movie_join(path, parts, im->n_parts, err);
    free(names);
    free(parts);
    return rc;
}

void anet_images_use_parts(anet_images *im, const char *dir)
{
    snprintf(im->part_dir, sizeof im->part_dir, "%s", dir);
}

int anet_images_checkpoint(anet_images *im, anet_error *err)
{
    const double t0 = wall_now();
    int rc = close_movie(im, err);
    im->seconds += wall_now() - t0;
    return rc;
}

void anet_images_save(const anet_images *im, anet_blob *b)
{
    anet_blob_u32(b, (uint32_t)im->n_snap);
    for (int i = 0; i < im->n_snap; i++)
        anet_blob_u8(b, (unsigned)im->snap_done[i]);
    anet_blob_u32(b, (uint32_t)im->n_heat);
    for (int i = 0; i < im->n_heat; i++)
        anet_blob_u8(b, (unsigned)im->heat_done[i]);
    anet_blob_i64(b, im->next_frame);
    anet_blob_u32(b, (uint32_t)im->n_parts);
    anet_blob_u8(b, (unsigned)im->movie_view_set);
    anet_blob_f64s(b, im->movie_view, 4);
}

int anet_images_restore(anet_images *im, anet_blob_in *r, const char *name, anet_error *err)
{
    int bad = anet_blob_get_u32(r) != (uint32_t)im->n_snap;
    for (int i = 0; i < im->n_snap && !bad; i++)
        bad = (im->snap_done[i] = (int)anet_blob_get_u8(r)) > 1;
    bad |= anet_blob_get_u32(r) != (uint32_t)im->n_heat;
    for (int i = 0; i < im->n_heat && !bad; i++)
        bad = (im->heat_done[i] = (int)anet_blob_get_u8(r)) > 1;
    int64_t next = anet_blob_get_i64(r);
    uint32_t parts = anet_blob_get_u32(r);
    unsigned view_set = anet_blob_get_u8(r);
    anet_blob_get_f64s(r, im->movie_view, 4);
    bad |= r->failed || anet_blob_left(r) != 0 || next < 0 || next > im->n_frames || view_set > 1 ||
           parts > (uint32_t)next;
    for (int i = 0; i < 4 && !bad; i++)
        bad = !isfinite(im->movie_view[i]);
    if (bad)
        return anet_error_set(err, ANET_EINPUT,
                              "%s: checkpoint section 'IMGS' does not fit the scene's images",
                              name);
    im->next_frame = next;
    im->movie_view_set = (int)view_set;
    im->n_parts = (int)parts;
    /* the parts written by then are there; later ones (of a run killed
     * after the checkpoint) are written again */
    char path[1200];
    for (int k = 0; k < im->n_parts; k++) {
        part_path(im, k, path, sizeof path);
        if (access(path, R_OK) != 0)
            return anet_error_set(err, ANET_EINPUT,
                                  "%s: the movie's part %s that the checkpoint counts is missing",
                                  name, path);
    }
    for (int k = im->n_parts;; k++) {
        part_path(im, k, path, sizeof path);
        if (remove(path) != 0)
            break;
    }
    return ANET_OK;
}

anet_observer anet_images_observer(anet_images *im)
{
    return (anet_observer){im, im->needs, images_next, images_observe, NULL, 0, NULL};
}

/* ---- heat maps of sigma_mean: a separate observer, as only they need the
 * stress ---- */

static int64_t heat_next(void *ctx, const anet_segment *seg, int64_t from)
{
    (void)seg;
    anet_images *im = ctx;
    int64_t best = INT64_MAX;
    for (int i = 0; i < im->n_heat; i++)
        if (!im->heat_done[i] && im->heat_step[i] >= from && im->heat_step[i] < best)
            best = im->heat_step[i];
    return best;
}

static int write_heatmap(anet_images *im, int i, const anet_frame *fr, anet_error *err)
{
    const anet_scene_heatmap *hm = &im->scene->heatmaps[i];
    const anet_lattice *lat = im->sim->lat;
    char title[128];
    snprintf(title, sizeof title, "t = %.6g, f = %.6g", fr->t, fr->segment->force);
    anet_heatmap_desc d = {0};
    d.rows = lat->rows;
    d.cols = lat->cols;
    d.values = fr->sigma_mean;
    d.scale = hm->scale > 0 ? hm->scale : anet_raster_lattice_scale(lat->rows, lat->cols);
    d.axes = hm->axes;
    d.range = hm->pic.range; /* 0: symmetric range from the data */
    d.colormap = im->heat_pic[i].cm->name;
    d.title = hm->title ? title : NULL;
    d.units = ANET_IMAGES_STRESS_UNITS;
    d.font = hm->pic.font;
    d.font_size = hm->pic.font_size;
    d.no_colorbar = !hm->pic.colorbar;
    char gl[512] = "";
    int rc = ANET_OK;
    if (hm->layout == ANET_LAYOUT_NETWORK) {
        /* the triangles drawn by the renderer, composed like the lattice map */
        const picture *p = &im->heat_pic[i];
        d.range = still_range(im, &hm->pic, fr);
        double view[4];
        rc = picture_view(im, p, d.range, fr, view, err);
        anet_renderer *r = rc == ANET_OK ? picture_renderer(im, p, view, err) : NULL;
        rc = r ? draw(im, r, p, d.range, fr, view, err) : err->status;
        if (r != NULL)
            snprintf(gl, sizeof gl, "%s", anet_renderer_info(r));
        anet_renderer_free(r);
        d.map = im->rgba;
        d.map_w = hm->pic.width;
        d.map_h = hm->pic.height;
    }
    int w, h;
    anet_heatmap_layout lay;
    unsigned char *rgba = rc == ANET_OK ? anet_raster_heatmap_image(&d, &w, &h, &lay, err) : NULL;
    if (rgba == NULL)
        return err->status;
    rc = write_png(im, hm->file, rgba, w, h, fr, gl[0] ? gl : NULL, lay.range, NULL, err);
    free(rgba);
    return rc;
}

static int heat_observe(void *ctx, const anet_frame *fr, anet_error *err)
{
    anet_images *im = ctx;
    const double t0 = wall_now();
    int rc = ANET_OK;
    for (int i = 0; i < im->n_heat && rc == ANET_OK; i++)
        if (!im->heat_done[i] && im->heat_step[i] == fr->step) {
            im->heat_done[i] = 1;
            rc = write_heatmap(im, i, fr, err);
        }
    im->seconds += wall_now() - t0;
    return rc;
}

anet_observer anet_images_heat_observer(anet_images *im)
{
    return (anet_observer){im, ANET_NEED_STRESS, heat_next, heat_observe, NULL, 0, NULL};
}
