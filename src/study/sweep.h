/* Sweeps: one scene run at many points (anet sweep).
 *
 * A sweep varies keys of a scene over values (each axis a key and its
 * values; several axes give their product, or with zip their values taken
 * together) and runs every point `samples` times, sample s with the seed
 * key (activity.seed unless told) set to the scene's seed + s, so sample 0
 * is the scene as written. Each run is an ordinary run of the scene with
 * its keys set (the user's --set first, then the point's, then the seed),
 * in its own folder DIR/runs/pPPPP-sSSS with its resolved.scene, outputs
 * and log, so any run can be repeated alone, bit for bit.
 *
 * Runs go to `jobs` worker processes (fork: each run has the process to
 * itself, and dies with the sweep), the costliest first (steps times
 * nodes). Started by mpirun (and built with MPI), rank 0 plans and
 * schedules, runs `jobs` of its own and hands runs to every other rank as
 * it asks for one (each rank runs one at a time, in a child process); the
 * folder must be shared by the ranks' machines. A run is done when it ended well and its record
 * DIR/runs/X/done is written (atomically, after its outputs are complete); a sweep started again
 * into the same DIR skips done runs, runs the others again from the start, and refuses a DIR whose
 * sweep (DIR/sweep.manifest: the resolved scene, the axes, the samples, the seed key) is not this
 * one. A run that fails is recorded (DIR/runs/X/failed, its log) and the others go on.
 *
 * At the end, from the done runs in their order: DIR/sweep.csv, a row per
 * run and stage (point, sample, the varied keys, the seed, then every
 * column of the run's summary.csv), and DIR/ensemble.csv, a row per point
 * and stage: the number of samples, then for each summary column its mean,
 * standard deviation and the half-width of its 95 % interval (Student's t,
 * GSL's quantile). With a state output, the ensemble shape: each point's
 * mean shape over its samples (the last state each run wrote) into
 * DIR/shapes/pPPPP.csv, and each run's deviation O = sqrt(mean over nodes
 * of |r - r_mean|^2) from its point's mean shape (or, with shape_from,
 * another point's) into DIR/shape.csv, O's mean, sd and half-width on the
 * point's last row of ensemble.csv. Results do not depend on the number
 * of jobs.
 */
#ifndef ANET_STUDY_SWEEP_H
#define ANET_STUDY_SWEEP_H

#include "study/study.h"

#define ANET_SWEEP_MAX_AXES   8
#define ANET_SWEEP_MAX_VALUES 1000
#define ANET_SWEEP_MAX_RUNS   100000

/* One varied key and its values (scene-file syntax, or bare words for
 * string keys, as --set takes them). */
typedef struct {
    char key[128];
    int n;
    char **values; /* n strings (owned: anet_sweep_axis_free) */
} anet_sweep_axis;

/* Parses "KEY=V1,V2,..." (a list) or "KEY=FROM:TO:STEP" (a range of
 * numbers, both ends included, each value printed to 12 significant
 * digits) into ax. ANET_OK, or ANET_EUSAGE with err naming spec and the
 * fault (no '=', an empty value, an empty or endless range, too many
 * values), or ANET_ENOMEM. */
int anet_sweep_axis_parse(const char *spec, anet_sweep_axis *ax, anet_error *err);

/* Frees ax's values; ax may be zeroed or half-parsed. */
void anet_sweep_axis_free(anet_sweep_axis *ax);

typedef struct {
    const char *scene_path;  /* NULL: the built-in scene */
    const char *const *sets; /* the user's --set, applied first */
    int n_sets;
    const anet_sweep_axis *axes;
    int n_axes;
    int zip;                /* 1: the axes' values taken together (equal lengths) */
    int samples;            /* >= 1 */
    const char *seed_key;   /* NULL: "activity.seed" */
    int jobs;               /* worker processes, >= 1 (under MPI: rank 0's own) */
    const char *outdir;     /* made if missing */
    int *rank;              /* if not NULL: set to this process's MPI rank (0 without MPI);
                               only rank 0 calls the observer and reports */
    const char *shape_from; /* "KEY=VALUE": measure O from the mean shape of the point with
                               that axis at that value; NULL: each point's own */
    /* Stopping (may be NULL): whether a stop was asked for (a signal), and
     * what a run's process does first (the caller's signal handling: a
     * run's own process stops at its next progress update, writing its
     * checkpoint, when stop() says so) */
    int (*stop)(void);
    void (*run_setup)(void);
} anet_sweep_desc;

/* What the sweep is, known before its first run. */
typedef struct {
    int points, samples, runs; /* runs = points x samples */
    int done_before;           /* runs done by an earlier start, skipped */
    int to_resume;             /* runs an earlier start stopped, to go on from their checkpoints */
    double steps;              /* node-steps of the runs to do (sum of steps x nodes) */
    int ranks;                 /* MPI ranks (1: none); rank 0 schedules and runs its own jobs,
                                  every other rank one run at a time */
} anet_sweep_plan;

/* One run as the observer sees it. */
typedef struct {
    int index; /* run index: point * samples + sample */
    int point, sample;
    const char *name; /* its folder's name, "pPPPP-sSSS" */
    int ok;           /* at run_end: 1 done, 0 failed */
    const char *why;  /* at run_end when failed: the run's error */
    double wall;      /* at run_end: wall-clock seconds */
} anet_sweep_item;

typedef struct {
    void *ctx;
    int (*begin)(void *ctx, const anet_sweep_plan *plan, anet_error *err);
    int (*run_start)(void *ctx, const anet_sweep_item *r, int running, anet_error *err);
    int (*run_end)(void *ctx, const anet_sweep_item *r, int done, int failed, int running,
                   anet_error *err);
} anet_sweep_observer;

/* The scene's sweep group (scene.h, anet_scene_sweep) into axes[0..*n-1]
 * (capacity ANET_SWEEP_MAX_AXES; free each with anet_sweep_axis_free).
 * ANET_OK (*n = 0 without the group), or ANET_EINPUT naming the item's
 * file and line and the fault of its values. */
int anet_sweep_axes_of_scene(const anet_scene *scene, anet_sweep_axis *axes, int *n,
                             anet_error *err);

/* What anet_sweep_run would do, without running or writing anything: the
 * points, the runs, the runs already done in d->outdir (none if it is
 * NULL) and the node-steps
 * of the others (every point's scene checked as anet_sweep_run checks
 * them). ANET_OK, or the error anet_sweep_run would give before its first
 * run. */
int anet_sweep_estimate(const anet_sweep_desc *d, anet_sweep_plan *plan, anet_error *err);

/* The number of MPI ranks this process was started with by mpirun (1:
 * none), from the launcher's environment (OMPI_COMM_WORLD_SIZE, PMI_SIZE,
 * PMIX_SIZE). */
int anet_sweep_launched_ranks(void);

/* This process's rank as mpirun's environment gives it (OMPI_COMM_WORLD_RANK,
 * PMI_RANK, PMIX_RANK); 0 without one. */
int anet_sweep_launched_rank(void);

/* Runs the sweep. A run not done before is started anew, or, when its
 * folder holds a checkpoint (run/run.h: an earlier sweep was stopped),
 * resumed from it. When d->stop() says so, no run is started any more,
 * the runs going are asked to stop (SIGTERM), each writing its checkpoint,
 * and the sweep returns ANET_EINTR once they have (run it again to go on;
 * runs that ended before are recorded). ANET_OK when every run is done; ANET_EUSAGE for a bad
 * description (an axis key the scene does not have, a seed key that is not
 * a seed, zip axes of unequal lengths) before anything is written;
 * ANET_EINPUT for a point whose scene is invalid (named), or a DIR holding
 * another sweep; ANET_ENUMERIC when some runs failed (the others done,
 * sweep.csv and ensemble.csv written from them); ANET_EIO; err set. */
int anet_sweep_run(const anet_sweep_desc *d, const anet_sweep_observer *obs, anet_error *err);

#endif
