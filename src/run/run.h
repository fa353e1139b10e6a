/* Running a scene: wires the scene's outputs (observables, summary and state
 * CSVs) to observers of the simulation and writes, before anything else, the
 * resolved scene beside them (every default filled in, with the anet version,
 * the command line and the seeds as comments), so any output can be
 * reproduced.
 */
#ifndef ANET_RUN_H
#define ANET_RUN_H

#include <stdint.h>

#include "core/error.h"
#include "scene/scene.h"
#include "sim/sim.h"

typedef struct {
    const char *outdir;        /* created if missing */
    const char *command_line;  /* recorded in resolved.scene */
    anet_progress_fn progress; /* may be NULL */
    void *progress_ctx;
    const char *gl_backend; /* GL context backend of the images ("osmesa", "egl"); NULL: the
                               default (render/glctx.h) */
    int resume;             /* go on from the checkpoint in outdir (a run stopped before its first
                               starts over) */
    int restart;            /* start over in a folder whose run could go on */
    int64_t *resumed_at;    /* when not NULL: the step resumed at, or -1 */
    double *images_seconds; /* when not NULL: the wall clock the pictures took (drawing,
                               encoding, writing; run/images.h) */
} anet_run_desc;

/* Checks the outputs against the protocol (e.g. a state time after the end
 * of the run): ANET_OK or ANET_EINPUT naming the key. */
int anet_run_validate(const anet_scene *scene, const anet_sim *sim, anet_error *err);

/* Refuses (ANET_EINPUT, naming the limit) a dt beyond the method's
 * predicted stability limit c / lambda_max, lambda_max at the start with
 * every active link ON at the protocol's largest force, unless
 * dynamics.allow_unstable; methods without a limit (rkc) pass. anet_run_scene
 * calls it after anet_run_validate. */
int anet_run_check_stability(const anet_scene *scene, const anet_sim *sim, anet_error *err);

/* Runs the scene's protocol on sim writing its outputs under desc->outdir,
 * with DIR/run.status saying what they are: "running" (and the pid) from
 * the start, then "complete", "interrupted: WHY" or "failed: WHY" (a run
 * killed outright leaves "running"). Temporaries that dead runs left in
 * DIR are removed first. A folder another live anet is writing is refused
 * (ANET_EINPUT).
 *
 * Checkpoints (outputs.checkpoint): DIR/checkpoint/state.anet (io/ckpt.h)
 * holds everything the run needs to go on exactly (the simulation's
 * state, every observer's, every CSV's place, the movie's parts there,
 * DIR/checkpoint/movie-NNNN.mp4), written at every stage's end, every
 * `every` time units and when the progress callback stops the run, and
 * removed when the run completes or fails in its numbers or input. A new
 * run into a folder with a checkpoint is refused unless desc->restart;
 * with desc->resume the run goes on from it: the scene must resolve to
 * the text the run began with (and this anet be the one that wrote it),
 * every CSV is cut back to its place and checked unchanged, and the run
 * ends with every output as an uninterrupted run's (CSVs byte for byte;
 * the movie joined from its parts, every frame once).
 *
 * Returns ANET_OK or the failure (ANET_EIO, ANET_ENUMERIC, ANET_EINTR, ...)
 * with err set; streamed outputs keep the rows written before a failure. */
int anet_run_scene(const anet_scene *scene, anet_sim *sim, const anet_run_desc *desc,
                   anet_error *err);

/* Whether outdir holds a checkpoint a run can go on from (desc->resume). */
int anet_run_can_resume(const char *outdir);

/* Standard error of the mean of n correlated samples by Flyvbjerg-Petersen
 * blocking: the largest estimate over blocking levels with at least 16
 * blocks (level 0 alone when n < 32). NaN for n < 2. */
double anet_block_sem(const double *v, int n);

#endif
