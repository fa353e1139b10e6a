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

/* Writes the overlay template tmpl (scene/overlay.h) with v's values into
 * the w x h RGBA8 image (top row first) in font: dark grey, the text box's
 * top-left corner 16 pixels from the left and 12 from the top, as every
 * snapshot and movie frame carries it. "" draws nothing. */
int anet_images_overlay(anet_text *font, const char *tmpl, const anet_overlay_values *v,
                        unsigned char *rgba, int w, int h, anet_error *err);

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

/* The picture's colours ("#rrggbb") into desc as RGB in [0, 1]; where the
 * picture has none (a network heat map's picture has no colour keys) the
 * scene's defaults (ANET_SCENE_*_COLOR). */
void anet_images_colors(const anet_scene_picture *pic, anet_render_desc *desc);

#endif
