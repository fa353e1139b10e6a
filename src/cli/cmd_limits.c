/* anet limits [SCENE] [-o DIR] [--set KEY=VALUE]... [--forces F,...] [--times T,...]
 *             [--steps N]
 *
 * The options and the table; the study itself is src/study/limits.h
 * (measured against predicted stability limits).
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cli/cli.h"
#include "study/limits.h"

#define MAX_VALUES 32

typedef struct {
    double forces[MAX_VALUES], times[MAX_VALUES];
    int n_forces, n_times, steps;
    char *rest[ANET_MAX_SETS * 2 + 8]; /* the scene options */
    int n_rest;
    anet_cli_scene_opts scene;
} options;

static int lim_begin(void *ctx, const char *title, anet_error *err)
{
    (void)ctx;
    (void)err;
    printf("%s; telegraph switching; lambda_max by Lanczos to 1e-10\n", title);
    printf("%5s %6s %5s %10s %-9s %10s %10s %6s %-14s %-14s %10s %6s\n", "f", "T", "n_on",
           "lambda_max", "method", "predicted", "measured", "ratio", "at 0.95x", "at 1.05x",
           "lam_probe", "ratio_p");
    fflush(stdout);
    return ANET_OK;
}

static int lim_row(void *ctx, const anet_limits_row *r, anet_error *err)
{
    (void)ctx;
    (void)err;
    char b95[40], b105[40];
    printf("%5g %6g %5d %10.5g %-9s %10.5g %10.5g %6.3f %-14s %-14s %10.5g %6.3f\n", r->force,
           r->time, r->n_on, r->lambda, r->method, r->predicted, r->measured,
           r->measured / r->predicted, anet_limits_verdict_text(&r->at095, b95, sizeof b95),
           anet_limits_verdict_text(&r->at105, b105, sizeof b105), r->lambda_probe,
           r->measured / (r->c / r->lambda_probe));
    fflush(stdout);
    return ANET_OK;
}

/* --steps N: a whole number of steps. */
static int steps_option(const char *v, int *steps, anet_error *err)
{
    long s = 0;
    if (anet_cli_whole(v, 1, 1000000, &s) != 0)
        return anet_error_set(err, ANET_EUSAGE,
                              "--steps '%s': must be a whole number of steps from 1 to 1000000", v);
    *steps = (int)s;
    return ANET_OK;
}

/* Our options; the rest are the scene options. */
static int parse(int argc, char **argv, options *o, anet_error *err)
{
    static const anet_cli_list_rule forces = {MAX_VALUES, 0, 0.0, 1},
                                    times = {MAX_VALUES, 1, 0.0, 1};
    int rc = ANET_OK;
    *o = (options){.forces = {0.0, 0.5, 1.0, 2.0, 4.0, 6.0},
                   .times = {0.0, 20.0, 200.0},
                   .n_forces = 6,
                   .n_times = 3,
                   .steps = 300};
    for (int i = 2; i < argc && rc == ANET_OK; i++) {
        const char *v;
        int none = 0;
        /* a missing value is "": each option's own message says what it needs */
        if ((v = anet_cli_option_value(argc, argv, &i, "--forces", &none)) != NULL || none)
            rc = anet_cli_number_list("--forces", none ? "" : v, &forces, o->forces, &o->n_forces,
                                      err);
        else if ((v = anet_cli_option_value(argc, argv, &i, "--times", &none)) != NULL || none)
            rc = anet_cli_number_list("--times", none ? "" : v, &times, o->times, &o->n_times, err);
        else if ((v = anet_cli_option_value(argc, argv, &i, "--steps", &none)) != NULL || none)
            rc = steps_option(none ? "" : v, &o->steps, err);
        else if (o->n_rest < (int)(sizeof o->rest / sizeof o->rest[0]))
            o->rest[o->n_rest++] = argv[i];
    }
    return rc;
}

int anet_cmd_limits(int argc, char **argv)
{
    anet_error err;
    anet_error_reset(&err);
    options o;
    anet_scene *scene = NULL;
    if (parse(argc, argv, &o, &err) != ANET_OK ||
        (scene = anet_cli_study_scene(o.n_rest, o.rest, "limits", &o.scene, &err)) == NULL)
        return anet_cli_fail(&err);
    anet_limits_desc d = {o.forces, o.n_forces, o.times, o.n_times, o.steps, o.scene.outdir};
    anet_limits_observer obs = {NULL, lim_begin, lim_row};
    int rc = anet_limits_run(scene, &d, &obs, &err);
    anet_scene_free(scene);
    if (rc != ANET_OK)
        return anet_cli_fail(&err);
    printf("wrote %s/limits.csv, limits.png/.svg, limits_force.png/.svg, limits.gp\n",
           o.scene.outdir);
    return 0;
}
