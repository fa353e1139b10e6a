/* `anet render`: the scene's pictures (snapshots, heat maps, the movie)
 * drawn again from a trajectory a run wrote (outputs.trajectory), without
 * simulating.
 *
 * The network is built from the scene as the run built it (anet_sim_alloc)
 * and checked against the trajectory's (an extended XYZ file's bonds file
 * beside it; an H5MD file's connectivity, read in SWMR mode, so a run's
 * trajectory can be drawn while the run goes on); each picture then takes
 * the trajectory's frame nearest its time: the positions, the active
 * links' states and the force of that frame (the stress, when a picture
 * shows it, computed from them as the run computes it).
 */
#ifndef ANET_RUN_RERENDER_H
#define ANET_RUN_RERENDER_H

#include "core/error.h"
#include "scene/scene.h"
#include "sim/sim.h"

typedef struct {
    const char *trajectory; /* extended XYZ (its bonds file beside it) or H5MD */
    const char *outdir;     /* created if missing */
    const char *gl_backend; /* NULL: the default */
    /* out: the pictures' times no frame fell on, and the largest distance
     * in time from one to the frame it took */
    int inexact;
    double worst_gap;
    int frames_read;
} anet_rerender_desc;

/* Draws the scene's pictures from desc->trajectory into desc->outdir.
 * ANET_OK; ANET_EINPUT (the trajectory is not one of this scene's network,
 * or is bad: named with its line; the scene asks for no picture); or the
 * failure of drawing or writing. */
int anet_rerender(const anet_scene *scene, anet_sim *sim, anet_rerender_desc *desc,
                  anet_error *err);

#endif
