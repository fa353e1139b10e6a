/* anet sweep [SCENE] [-o DIR] [--set KEY=VALUE]... [--vary KEY=VALUES]...
 *            [--samples N] [--seed-key KEY] [--zip] [--jobs N] [--quiet]
 *
 * The options and the progress line; the sweep itself is
 * src/study/sweep.h.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli/cli.h"
#include "study/sweep.h"

typedef struct {
    anet_sweep_axis axes[ANET_SWEEP_MAX_AXES];
    int n_axes, zip, quiet;
    long samples, jobs;
    const char *seed_key, *shape_from;
    char scene_seed_key[ANET_NAME_MAX], scene_shape_from[ANET_DESC_MAX];
    char *rest[ANET_MAX_SETS * 2 + 8]; /* the scene options */
    int n_rest;
    anet_cli_scene_opts scene;
} options;

/* One of our options at argv[*i] into o (*used = 1), or not ours. */
static int own_option(int argc, char **argv, int *i, options *o, int *used, anet_error *err)
{
    const char *v;
    int missing = 0;
    *used = 1;
    if (strcmp(argv[*i], "--zip") == 0) {
        o->zip = 1;
    } else if ((v = anet_cli_option_value(argc, argv, i, "--vary", &missing)) != NULL) {
        if (o->n_axes == ANET_SWEEP_MAX_AXES)
            return anet_error_set(err, ANET_EUSAGE, "at most %d --vary keys", ANET_SWEEP_MAX_AXES);
        return anet_sweep_axis_parse(v, &o->axes[o->n_axes++], err);
    } else if ((v = anet_cli_option_value(argc, argv, i, "--samples", &missing)) != NULL) {
        if (anet_cli_whole(v, 1, 100000, &o->samples) != 0)
            return anet_error_set(err, ANET_EUSAGE, "--samples '%s': a whole number, 1 to 100000",
                                  v);
    } else if ((v = anet_cli_option_value(argc, argv, i, "--jobs", &missing)) != NULL) {
        if (anet_cli_whole(v, 1, 4096, &o->jobs) != 0)
            return anet_error_set(err, ANET_EUSAGE, "--jobs '%s': a whole number, 1 to 4096", v);
    } else if ((v = anet_cli_option_value(argc, argv, i, "--seed-key", &missing)) != NULL) {
        o->seed_key = v;
    } else if ((v = anet_cli_option_value(argc, argv, i, "--shape-from", &missing)) != NULL) {
        o->shape_from = v;
    } else if (missing) {
        return anet_error_set(err, ANET_EUSAGE, "%s needs a value", argv[*i]);
    } else {
        *used = 0;
        if (strcmp(argv[*i], "--quiet") == 0)
            o->quiet = 1; /* also a scene option */
    }
    return ANET_OK;
}

int anet_cmd_sweep(int argc, char **argv)
{
    anet_error err;
    anet_error_reset(&err);
    static options o; /* its axes own their values until the end */
    memset(&o, 0, sizeof o);
    /* every core; under mpirun one run per rank, rank 0's included */
    long cores = sysconf(_SC_NPROCESSORS_ONLN);
    o.jobs = anet_sweep_launched_ranks() > 1 ? 1 : cores > 0 ? cores : 1;
    int rc = ANET_OK;
    for (int i = 2; i < argc && rc == ANET_OK; i++) {
        int used;
        if ((rc = own_option(argc, argv, &i, &o, &used, &err)) == ANET_OK && !used &&
            o.n_rest < (int)(sizeof o.rest / sizeof o.rest[0]))
            o.rest[o.n_rest++] = argv[i];
    }
    anet_scene *scene = NULL;
    if (rc == ANET_OK &&
        (scene = anet_cli_study_scene(o.n_rest, o.rest, "sweep", &o.scene, &err)) == NULL)
        rc = err.status;
    /* the scene's sweep group where the command line says nothing */
    if (rc == ANET_OK && scene->sweep.enabled) {
        if (o.n_axes == 0 &&
            (rc = anet_sweep_axes_of_scene(scene, o.axes, &o.n_axes, &err)) == ANET_OK)
            o.zip |= scene->sweep.zip;
        if (o.samples == 0)
            o.samples = scene->sweep.samples;
        if (o.seed_key == NULL) {
            snprintf(o.scene_seed_key, sizeof o.scene_seed_key, "%s", scene->sweep.seed_key);
            o.seed_key = o.scene_seed_key;
        }
        if (o.shape_from == NULL && scene->sweep.shape_from[0] != '\0') {
            snprintf(o.scene_shape_from, sizeof o.scene_shape_from, "%s", scene->sweep.shape_from);
            o.shape_from = o.scene_shape_from;
        }
    }
    if (o.samples == 0)
        o.samples = 1;
    anet_scene_free(scene); /* checked here; each run loads its own */
    if (rc == ANET_OK) {
        anet_cli_sweep_progress p = {o.quiet, isatty(2), 0, 0.0, 0.0, (int)o.jobs};
        int rank = 0;
        anet_sweep_desc d = {.scene_path = o.scene.scene_path,
                             .sets = o.scene.sets,
                             .n_sets = o.scene.n_sets,
                             .axes = o.axes,
                             .n_axes = o.n_axes,
                             .zip = o.zip,
                             .samples = (int)o.samples,
                             .seed_key = o.seed_key,
                             .jobs = (int)o.jobs,
                             .outdir = o.scene.outdir,
                             .rank = &rank,
                             .shape_from = o.shape_from,
                             .stop = anet_cli_stop_requested,
                             .run_setup = anet_cli_catch_signals_patient};
        anet_cli_catch_signals();
        anet_sweep_observer obs = anet_cli_sweep_observer(&p);
        rc = anet_sweep_run(&d, &obs, &err);
        if (rank > 0) /* rank 0 reports */
            return 0;
        if (rc == ANET_OK && !o.quiet) {
            const double wall = anet_cli_now() - p.t0;
            fprintf(stderr, "anet: sweep: wrote %s/sweep.csv and %s/ensemble.csv\n", o.scene.outdir,
                    o.scene.outdir);
            if (p.total > 0)
                fprintf(stderr,
                        "anet: sweep: %d runs in %.3f s, %.3f s in the runs themselves (fork to "
                        "exit); the sweep's own part: %.2f ms a run (at %d job%s)\n",
                        p.total, wall, p.run_wall, 1e3 * (wall - p.run_wall / p.jobs) / p.total,
                        p.jobs, p.jobs == 1 ? "" : "s");
        }
    }
    for (int a = 0; a < o.n_axes; a++)
        anet_sweep_axis_free(&o.axes[a]);
    return anet_cli_sweep_exit(rc, &err);
}
