/* anet accuracy [SCENE] [-o DIR] [--set KEY=VALUE]... [--time T] [--frozen]
 *               [--budget N]
 * anet accuracy [SCENE] --steady [--seeds N] [--time T] [--average-from T0]
 *               [--forces F1,F2,...] [-o DIR] [--set KEY=VALUE]... [--budget N]
 *
 * The options and the tables; the studies themselves are src/study
 * (accuracy.h: work-precision of the methods; steady.h: their steady-state
 * error).
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cli/cli.h"
#include "study/accuracy.h"
#include "study/steady.h"

#define MAX_FORCES 32

typedef struct {
    int frozen, steady;
    double t_end, avg_from, seeds;
    double forces[MAX_FORCES];
    int n_forces;
    long budget;
    char *rest[ANET_MAX_SETS * 2 + 8]; /* the scene options */
    int n_rest;
    anet_cli_scene_opts scene;
} options;

/* ---- the trajectory mode's table ----------------------------------------- */

static int acc_begin(void *ctx, const anet_accuracy_info *info, anet_error *err)
{
    (void)ctx;
    (void)err;
    printf("reference: adaptive at tolerance 1e-11 onto every switching time: %ld force "
           "evaluations, %.3g s\n",
           info->ref_evals, info->ref_seconds);
    printf("lambda_max (worst case at the start): %.6g; explicit limit 2 / lambda_max = %.4g\n",
           info->lambda, 2.0 / info->lambda);
    printf("%-15s %11s %11s %12s %12s %9s %9s\n", "method", "dt", "tolerance", "error",
           "force_evals", "cpu_s", "wall_s");
    fflush(stdout);
    return ANET_OK;
}

static int acc_point(void *ctx, const anet_accuracy_curve *c, int k, anet_error *err)
{
    (void)ctx;
    (void)err;
    char tol[32] = "-";
    if (c->adaptive)
        snprintf(tol, sizeof tol, "%.0e", c->h[k]);
    printf("%-15s %11.4g %11s %12.4g %12ld %9.3g %9.3g%s\n", c->method, c->dt[k], tol, c->err[k],
           c->evals[k], c->seconds[k], c->wall[k],
           isfinite(c->err[k]) ? "" : "  (gave up: over the budget, or unstable)");
    fflush(stdout);
    return ANET_OK;
}

static int acc_end(void *ctx, const anet_accuracy_curve *cv, int n, anet_error *err)
{
    (void)ctx;
    (void)err;
    printf("fitted orders (error against dt):");
    for (int c = 0, first = 1; c < n; c++)
        if (!cv[c].adaptive) {
            printf("%s %s %.2f", first ? "" : ",", cv[c].method, cv[c].order);
            first = 0;
        }
    printf("\n");
    return ANET_OK;
}

/* ---- the steady mode's tables -------------------------------------------- */

static int steady_begin(void *ctx, const anet_steady_info *info, anet_error *err)
{
    (void)ctx;
    (void)err;
    printf("steady state: %s; seeds 1..%d (events switching: one realisation per seed, shared "
           "by every method)\n",
           info->title, info->seeds);
    if (info->agreement)
        printf("%8s %10s %9s %11s %10s %7s %13s %10s %7s %18s %11s\n", "f", "Rg", "+-95%",
               "mean-field", "diff", "agrees", "quasi-static", "diff", "agrees", "drift +-95%",
               "drift_mf");
    fflush(stdout);
    return ANET_OK;
}

/* A row of the table of cases; ref NULL for the reference itself, which
 * comes first with its drift and the table's header. */
static int steady_case(void *ctx, const anet_steady_case *c, const anet_steady_case *ref,
                       anet_error *err)
{
    (void)ctx;
    (void)err;
    char label[64];
    anet_steady_case_label(c->def, label, sizeof label);
    if (ref == NULL) {
        printf("reference: heun dt = 0.01: Rg = %.5f +- %.2g (95%%, %d seeds); drift "
               "(the window's second half minus its first): %.3g +- %.2g\n",
               c->mean, c->ci, c->n, c->drift, c->drift_ci);
        printf("%-24s %10s %9s %11s %9s %12s %9s %8s %8s %s\n", "case", "Rg", "+-95%", "dRg",
               "+-95%pair", "force_evals", "cpu_s", "x_evals", "x_cpu", "flags");
    }
    if (c->status != ANET_STUDY_DONE) {
        printf("%-24s failed at seed %d: %s (%ld force evaluations, %.3g s); the rest "
               "skipped\n",
               label, c->n + 1,
               c->status == ANET_STUDY_UNSTABLE ? "unstable" : "over the --budget of a run",
               c->evals, c->seconds);
        fflush(stdout);
        return ANET_OK;
    }
    const anet_steady_case *r = ref != NULL ? ref : c;
    char flags[64] = "", ci[16] = "-"; /* no interval for the deterministic models */
    if (ref != NULL && isfinite(c->diff))
        snprintf(flags, sizeof flags, "%s%s", fabs(c->diff) <= ref->ci ? "within-ref-CI " : "",
                 c->def->kind == ANET_STEADY_STOCHASTIC && fabs(c->diff) <= c->diff_ci
                     ? "paired-CI-has-0"
                     : "");
    if (isfinite(c->ci))
        snprintf(ci, sizeof ci, "%.2g", c->ci);
    printf("%-24s %10.5f %9s %11.3g %9.2g %12ld %9.3g %8.3g %8.3g %s\n", label, c->mean, ci,
           c->diff, c->diff_ci, c->evals, c->seconds, (double)r->evals / (double)c->evals,
           r->seconds / c->seconds, flags);
    fflush(stdout);
    return ANET_OK;
}

/* The answer to the question the chart asks. */
static int steady_end(void *ctx, const anet_steady_case *res, int n, anet_error *err)
{
    (void)ctx;
    (void)err;
    const anet_steady_case *ref = &res[0];
    int any = 0;
    printf("as accurate as the reference can tell (|dRg| <= %.2g) at >= 20x fewer force "
           "evaluations:",
           ref->ci);
    for (int k = 1; k < n; k++) {
        const anet_steady_case *c = &res[k];
        if (c->status == ANET_STUDY_DONE && fabs(c->diff) <= ref->ci &&
            (double)ref->evals >= 20.0 * (double)c->evals) {
            char label[64];
            anet_steady_case_label(c->def, label, sizeof label);
            printf("%s %s (x%.3g evaluations, x%.3g CPU)", any ? "," : "", label,
                   (double)ref->evals / (double)c->evals, ref->seconds / c->seconds);
            any = 1;
        }
    }
    printf("%s\n", any ? "" : " none");
    return ANET_OK;
}

static int steady_force(void *ctx, double f, const anet_steady_case *ref,
                        const anet_steady_case *mf, const anet_steady_case *qs, anet_error *err)
{
    (void)ctx;
    (void)err;
    printf("%8g %10.5f %9.2g %11.5f %10.3g %7s %13.5f %10.3g %7s %9.2g +- %-6.2g %11.2g\n", f,
           ref->mean, ref->ci, mf->mean, mf->diff, anet_steady_agrees(mf, ref), qs->mean, qs->diff,
           anet_steady_agrees(qs, ref), ref->drift, ref->drift_ci, mf->drift);
    if (ref->status != ANET_STUDY_DONE)
        printf("%8s the stochastic reference failed: %s\n", "",
               anet_study_status_name(ref->status));
    fflush(stdout);
    return ANET_OK;
}

/* ---- the command ---------------------------------------------------------- */

/* One of our options at argv[*i] into o (*used = 1), or not one of ours
 * (*used = 0). ANET_OK, or ANET_EUSAGE with err set for a bad value.
 * *steady_only names an option that needs --steady. */
static int own_option(int argc, char **argv, int *i, options *o, int *used,
                      const char **steady_only, anet_error *err)
{
    static const anet_cli_list_rule forces = {MAX_FORCES, 0, 0.0, 0};
    const char *v;
    int missing = 0;
    *used = 1;
    if (strcmp(argv[*i], "--frozen") == 0) {
        o->frozen = 1;
    } else if (strcmp(argv[*i], "--steady") == 0) {
        o->steady = 1;
    } else if ((v = anet_cli_option_value(argc, argv, i, "--budget", &missing)) != NULL) {
        double b = anet_cli_number(v);
        if (!(b >= 1000.0 && b <= 1e12))
            return anet_error_set(err, ANET_EUSAGE, "--budget '%s': force evaluations, >= 1000", v);
        o->budget = (long)b;
    } else if ((v = anet_cli_option_value(argc, argv, i, "--time", &missing)) != NULL) {
        if (!((o->t_end = anet_cli_number(v)) > 0.0))
            return anet_error_set(err, ANET_EUSAGE, "--time '%s': must be a time > 0", v);
    } else if ((v = anet_cli_option_value(argc, argv, i, "--seeds", &missing)) != NULL) {
        *steady_only = "--seeds";
        o->seeds = anet_cli_number(v);
        if (!(o->seeds >= 2.0 && o->seeds <= ANET_STEADY_MAX_SEEDS && o->seeds == floor(o->seeds)))
            return anet_error_set(err, ANET_EUSAGE,
                                  "--seeds '%s': a whole number of seeds, 2 to %d (the runs take "
                                  "activity.seed = 1 .. N; a confidence interval needs N >= 2)",
                                  v, ANET_STEADY_MAX_SEEDS);
    } else if ((v = anet_cli_option_value(argc, argv, i, "--average-from", &missing)) != NULL) {
        *steady_only = "--average-from";
        if (!((o->avg_from = anet_cli_number(v)) >= 0.0))
            return anet_error_set(err, ANET_EUSAGE, "--average-from '%s': must be a time >= 0", v);
    } else if ((v = anet_cli_option_value(argc, argv, i, "--forces", &missing)) != NULL) {
        *steady_only = "--forces";
        return anet_cli_number_list("--forces", v, &forces, o->forces, &o->n_forces, err);
    } else if (missing) {
        return anet_error_set(err, ANET_EUSAGE, "%s needs a value", argv[*i]);
    } else {
        *used = 0;
    }
    return ANET_OK;
}

/* Our options; the rest are the scene options. */
static int parse(int argc, char **argv, options *o, anet_error *err)
{
    const char *steady_only = NULL;
    *o = (options){.avg_from = -1.0, .seeds = 5.0};
    for (int i = 2; i < argc; i++) {
        int used;
        if (own_option(argc, argv, &i, o, &used, &steady_only, err) != ANET_OK)
            return err->status;
        if (!used && o->n_rest < (int)(sizeof o->rest / sizeof o->rest[0]))
            o->rest[o->n_rest++] = argv[i];
    }
    if (o->steady && o->frozen)
        return anet_error_set(err, ANET_EUSAGE,
                              "--frozen and --steady exclude each other (a steady state needs "
                              "the switching)");
    if (!o->steady && steady_only != NULL)
        return anet_error_set(err, ANET_EUSAGE, "%s needs --steady", steady_only);
    return ANET_OK;
}

int anet_cmd_accuracy(int argc, char **argv)
{
    anet_error err;
    anet_error_reset(&err);
    options o;
    anet_scene *scene = NULL;
    if (parse(argc, argv, &o, &err) != ANET_OK ||
        (scene = anet_cli_study_scene(o.n_rest, o.rest, "accuracy", &o.scene, &err)) == NULL)
        return anet_cli_fail(&err);
    /* the runs' force: activity.force when the user set it, else the protocol's */
    const double force =
        anet_cli_sets_key(&o.scene, "activity.force") ? scene->activity.force : NAN;
    const char *dir = o.scene.outdir;
    int rc;
    if (o.steady) {
        anet_steady_desc d = {(int)o.seeds, o.t_end,    o.avg_from, force,
                              o.forces,     o.n_forces, o.budget,   dir};
        anet_steady_observer obs = {NULL, steady_begin, steady_case, steady_end, steady_force};
        rc = anet_steady_run(scene, &d, &obs, &err);
        if (rc == ANET_OK && o.n_forces > 0)
            printf("wrote %s/agreement.csv, agreement_runs.csv, agreement.png/.svg, "
                   "agreement.gp\n",
                   dir);
        else if (rc == ANET_OK)
            printf("wrote %s/steady.csv, steady_runs.csv, steady_work_precision.png/.svg, "
                   "steady.gp\n",
                   dir);
    } else {
        anet_accuracy_desc d = {o.t_end, o.frozen, force, o.budget, dir};
        anet_accuracy_observer obs = {NULL, acc_begin, acc_point, acc_end};
        rc = anet_accuracy_run(scene, &d, &obs, &err);
        if (rc == ANET_OK)
            printf("wrote %s/accuracy.csv, work_precision.png/.svg, convergence.png/.svg, "
                   "accuracy.gp\n",
                   dir);
    }
    anet_scene_free(scene);
    return rc == ANET_OK ? 0 : anet_cli_fail(&err);
}
