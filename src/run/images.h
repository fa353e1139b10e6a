/* Image outputs: PNG snapshots at the times a scene's outputs.snapshot list
 * asks for, PNG heat maps of the per-node stress sigma_mean on the lattice
 * (outputs.heatmap, through render/raster.h), and the MP4 movie of
 * outputs.movie (a frame every `every` time
 * units). One observer of the simulation builds a plain draw list from it
 * (links coloured by kind: passive, active ON, active OFF) and hands it to
 * the renderer; renderer and encoder are created only when a first image is
 * due (no GL context or encoder otherwise).
 */
#ifndef ANET_IMAGES_H
#define ANET_IMAGES_H

#include "core/blob.h"
#include "core/error.h"
#include "render/render.h"
#include "render/text.h"
#include "scene/scene.h"
#include "sim/sim.h"

typedef struct anet_images anet_images;

/* The image observer of the scene's snapshots, heat maps and movie, writing
 * under outdir, drawing through the GL backend gl_backend (NULL: the
 * default). NULL with err set (out of memory, a font that cannot be opened,
 * an unknown backend). */
anet_images *anet_images_alloc(const anet_scene *scene, const anet_sim *sim, const char *outdir,
                               const char *gl_backend, anet_error *err);

/* Number of frames the scene's movie gets on sim's protocol (0 without a
 * movie): t = from + k every for every such t <= to and <= the end. */
int64_t anet_images_movie_frames(const anet_scene *scene, const anet_sim *sim);

/* The legend's entries (docs/scenes.md "Legend and scale bar"). */
enum {
    ANET_LEGEND_PASSIVE = 1, /* "passive" */
    ANET_LEGEND_ACTIVE = 2   /* "active ON" and "active OFF" */
};

/* What a picture of the sheet carries over its frame besides the text. */
typedef struct {
    unsigned legend; /* ANET_LEGEND_* entries; 0: no legend */
    double px_per_b; /* the image's scale, for the scale bar; 0: no scale bar */
} anet_images_marks;

/* Draws over the w x h RGBA8 image (top row first), in font, as every
 * snapshot and movie frame carries them (docs/scenes.md): the legend of
 * m->legend at the bottom left in pic's link colours, the scale bar of
 * m->px_per_b at the bottom right, and pic's overlay template
 * (scene/overlay.h) with v's values, its box's top-left corner 16 pixels
 * from the left and 12 from the top; text and scale bar in
 * anet_images_ink. An empty overlay draws no text; font NULL draws
 * nothing. */
int anet_images_annotate(anet_text *font, const anet_scene_picture *pic, const anet_images_marks *m,
                         const anet_overlay_values *v, unsigned char *rgba, int w, int h,
                         anet_error *err);

/* The ink of a picture's text, legend labels and scale bar: dark grey
 * (34, 34, 34) on a light background, light grey (221, 221, 221) on a dark
 * one (relative luminance of its sRGB values below 0.5). */
void anet_images_ink(const anet_scene_picture *pic, unsigned char ink[3]);

/* The scale bar's length in b on an image w pixels wide at px_per_b
 * pixels per b: the largest 1, 2 or 5 times a power of ten whose bar is at
 * most w / 5 pixels long; 0 if px_per_b is not > 0. */
double anet_images_scale_bar_length(double px_per_b, int w);

/* 1 with a note in buf (size n) when the scene's movie has an odd width or
 * height, which the encoder rounds down to even (H.264 in yuv420p); else 0. */
int anet_images_movie_note(const anet_scene *scene, char *buf, size_t n);

/* Finishes the movie (encoder flushed, trailer written, file renamed into
 * place; with parts, the parts joined into it): after the run, or when it
 * stops, so the movie so far plays. ANET_OK or the failure. */
int anet_images_finish(anet_images *im, anet_error *err);

/* Checkpoints: the movie is written in parts in dir (movie-NNNN.mp4), a
 * part ending at each checkpoint, and anet_images_finish joins them
 * (without re-encoding) into the movie's file. Call before the run. */
void anet_images_use_parts(anet_images *im, const char *dir);

/* At a checkpoint: ends the movie's part being written, so every frame so
 * far is in a finished file. ANET_OK or the failure. */
int anet_images_checkpoint(anet_images *im, anet_error *err);

/* What the images carry to go on from a checkpoint (the snapshots and heat
 * maps written, the movie's next frame, parts and view) into b, and back
 * (ANET_EINPUT naming `name` when it does not fit the scene, or a part it
 * counts is missing; parts after them, of a run killed later, are
 * removed). */
void anet_images_save(const anet_images *im, anet_blob *b);
int anet_images_restore(anet_images *im, anet_blob_in *r, const char *name, anet_error *err);

/* Frees; an unfinished movie is discarded (its temporary removed). NULL is
 * a no-op. */
void anet_images_free(anet_images *im);

/* The wall-clock seconds im has spent on the pictures so far: setting up
 * (fonts, buffers), drawing, waiting for and closing the encoder, writing
 * the PNGs, joining the movie's parts. 0 for NULL. */
double anet_images_seconds(const anet_images *im);

/* The observer of the snapshots and the movie to pass to anet_sim_run
 * (valid while im lives); it needs no observables. */
anet_observer anet_images_observer(anet_images *im);

/* The observer of the heat maps (per-node sigma_mean, so it asks for the
 * stress, at its own times only). */
anet_observer anet_images_heat_observer(anet_images *im);

/* Whether a picture of keys pic that draws the links (color = links or
 * both) draws them as the sheet's triangles (render/lod.h) at px_per_b
 * pixels per b, its view's scale: lod = "faces", or "auto" at or below
 * anet_lod_threshold of its link_width (docs/rendering.md "Level of
 * detail"). */
int anet_images_lod_faces(const anet_scene_picture *pic, double px_per_b);

/* The picture's colours ("#rrggbb") into desc as RGB in [0, 1]; where the
 * picture has none (a network heat map's picture has no colour keys) the
 * scene's defaults (ANET_SCENE_*_COLOR). */
void anet_images_colors(const anet_scene_picture *pic, anet_render_desc *desc);

#endif
