/* The study's figures (anet figure): each one command, from its scenes to
 * its picture, its data and its claims checked.
 *
 * A figure is made of parts. A part is a sweep (sweep.h) of one scene file
 * (scenes/NAME.scene or scenes/study/NAME.scene, embedded into the binary,
 * or read from a folder the user gives) with the part's keys set and its
 * axes varied, run into OUT/parts/PART. Parts are shared: Fig. 3a and 3d
 * read the same four sweeps, which run once. Every part is resumable as a
 * sweep is: a figure stopped and started again into the same OUT goes on.
 *
 * Once its parts are done, the figure is drawn from their tables: OUT/ID.csv
 * (the numbers behind the picture), OUT/ID.png and .svg (gnuplot, through
 * the studies' charts), OUT/ID.gp, and OUT/ID_claims.csv: each of the
 * study's quantitative statements the figure tests, the study's value
 * beside anet's measurement with its 95 % interval, and a verdict.
 *
 * The quick version of a figure (quick = 1) runs each part on a small
 * sheet for short times with few samples: the same files, for tests and a
 * first look; its claims are not tested (verdict "quick").
 */
#ifndef ANET_STUDY_FIGURE_H
#define ANET_STUDY_FIGURE_H

#include "study/sweep.h"

/* A text file built into the binary (cmake/embed_text.cmake). */
typedef struct {
    const char *path; /* relative to scenes/ */
    const char *text;
} anet_embedded_text;

/* The scene files, ended by {NULL, NULL}. */
extern const anet_embedded_text anet_study_scene_files[];

/* The figures anet knows, in the study's order. */
int anet_figure_count(void);
const char *anet_figure_id(int i);    /* "1", "3a", ..., "mov1" */
const char *anet_figure_title(int i); /* a line saying what it shows */
/* The index of figure id (case as listed), or -1. */
int anet_figure_find(const char *id);

typedef struct {
    int figure;              /* anet_figure_find's index */
    const char *scenes_dir;  /* NULL: the embedded scene files; else read from here */
    const char *const *sets; /* the user's --set, on every part's runs */
    int n_sets;
    int quick;          /* 1: the quick version */
    int jobs;           /* worker processes of each part's sweep */
    const char *outdir; /* made if missing */
    int (*stop)(void);  /* as anet_sweep_desc's */
    void (*run_setup)(void);
    int *rank; /* if not NULL: this process's MPI rank (0 without MPI); only rank 0 draws */
} anet_figure_desc;

/* One claim as checked. */
typedef struct {
    char statement[200];   /* the study's words */
    char study[80];        /* the study's number, as it states it */
    double measured, ci95; /* anet's measurement and its 95 % half-width (NAN: none) */
    const char *unit;      /* of measured */
    const char *verdict;   /* "agrees", "disagrees", "cannot tell", "quick" */
    char note[300];        /* how it was measured; by how much it disagrees */
} anet_figure_claim;

typedef struct {
    void *ctx;
    /* a part's sweep begins (index i of n); its plan as the sweep's begin */
    int (*part)(void *ctx, const char *name, int i, int n, anet_error *err);
    anet_sweep_observer sweep; /* passed to every part's sweep */
    /* a claim checked, once the figure is drawn */
    int (*claim)(void *ctx, const anet_figure_claim *c, anet_error *err);
} anet_figure_observer;

/* Runs the figure's parts (those done before are skipped by their sweeps)
 * and draws it. ANET_OK; ANET_EINTR when stopped (run it again to go on);
 * ANET_EUSAGE for a bad description; ANET_EINPUT for a scene or a part's
 * folder that is not right (named); ANET_ENUMERIC when runs failed (the
 * figure is not drawn); ANET_EIO; err set. */
int anet_figure_run(const anet_figure_desc *d, const anet_figure_observer *obs, anet_error *err);

/* The parts' plans without running anything: the runs, those done in
 * d->outdir before, and the node-steps left, summed over the parts, into
 * *plan. ANET_OK or the error anet_figure_run would give first. */
int anet_figure_estimate(const anet_figure_desc *d, anet_sweep_plan *plan, anet_error *err);

#endif
