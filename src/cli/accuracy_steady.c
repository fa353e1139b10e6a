/* anet accuracy --steady: the steady-state error of every method.
 *
 * For seeds s = 1 .. N (activity.seed; the pattern's seed kept) every case
 * runs the scene's sheet from its start to T at one force with events
 * switching, so that for one seed every method sees the same switching
 * realisation, and time-averages Rg over [T0, T]. Per case: the mean over
 * the seeds and its 95 % interval; the difference from the reference (the
 * study's heun at dt = 0.01) taken seed by seed (paired), its mean and
 * interval; the cost summed over the seeds. The mean-field model (heun,
 * one run: nothing is random) and its quasi-static minimum (relax) are
 * compared with the reference's mean, within the reference's interval.
 * --forces: that comparison over several forces instead (agreement.csv).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli/accuracy.h"
#include "core/stats.h"
#include "io/csv.h"
#include "sim/sim.h"

/* The largest step of the cases: T and T0 are rounded to multiples of it,
 * so that every case's steps end on them; also the adaptive method's
 * interval (it steps within it as its tolerance needs). */
#define GRID 0.2
/* The default T: the scene's first stage, at most this. */
#define T_CAP     400.0
#define MAX_SEEDS (ANET_STATS_T_MAX_DOF + 1)

enum { REFERENCE, STOCHASTIC, MEAN_FIELD, QUASI_STATIC };
static const char *const kind_name[] = {"reference", "stochastic", "mean-field", "quasi-static"};
static const char *const status_name[] = {"ok", "unstable", "over-budget"};

typedef struct {
    int kind;
    const char *method;
    double dt, tol;
} case_def;

/* The reference first: the others are differences from it. */
static const case_def cases[] = {
    {REFERENCE, "heun", 0.01, 0.0},
    {STOCHASTIC, "heun", 0.005, 0.0},
    {STOCHASTIC, "heun", 0.02, 0.0},
    {STOCHASTIC, "heun-full", 0.01, 0.0},
    {STOCHASTIC, "rk4", 0.02, 0.0},
    {STOCHASTIC, "rkc", 0.01, 0.0},
    {STOCHASTIC, "rkc", 0.05, 0.0},
    {STOCHASTIC, "rkc", 0.1, 0.0},
    {STOCHASTIC, "rkc", 0.2, 0.0},
    {STOCHASTIC, "backward-euler", 0.05, 0.0},
    {STOCHASTIC, "backward-euler", 0.1, 0.0},
    {STOCHASTIC, "backward-euler", 0.2, 0.0},
    {STOCHASTIC, "adaptive", GRID, 1e-3},
    {STOCHASTIC, "adaptive", GRID, 1e-4},
    {STOCHASTIC, "adaptive", GRID, 1e-5},
    {MEAN_FIELD, "heun", 0.01, 0.0},
    /* dt: FIRE's first step, capped at 1 / sqrt(rho) (stepper.c) */
    {QUASI_STATIC, "relax", 0.1, 0.0},
};
#define N_CASES ((int)(sizeof cases / sizeof *cases))
/* the methods of the chart's point sets */
static const char *const chart_methods[] = {"heun", "heun-full",      "rk4",
                                            "rkc",  "backward-euler", "adaptive"};

typedef struct {
    const case_def *def;
    int status; /* ANET_ACC_DONE if every run was; else how the first failure ended */
    int n;      /* runs done */
    double rg[MAX_SEEDS], first[MAX_SEEDS], second[MAX_SEEDS];
    long evals;
    double seconds;
    double mean, ci, diff, diff_ci; /* NAN where failed */
} case_result;

/* What every run of the mode shares. */
typedef struct {
    const anet_cli_scene_opts *o;
    int seeds;
    double t_end, avg_from;
    anet_csv *runs; /* one row per run */
} mode;

/* The tolerance column: empty for the fixed-step methods. */
static const char *tol_text(const case_def *d, char *s, size_t n)
{
    s[0] = '\0';
    if (d->tol > 0.0)
        snprintf(s, n, "%.10g", d->tol);
    return s;
}

static void label_of(const case_def *d, char *s, size_t n)
{
    if (d->kind == QUASI_STATIC)
        snprintf(s, n, "quasi-static (relax)");
    else if (d->kind == MEAN_FIELD)
        snprintf(s, n, "mean-field (heun %g)", d->dt);
    else if (strcmp(d->method, "adaptive") == 0)
        snprintf(s, n, "adaptive tol %.0e", d->tol);
    else
        snprintf(s, n, "%s %g", d->method, d->dt);
}

/* Runs a case for each seed (once for the deterministic models), writing
 * each run's row; stops at the first run that fails. */
static int run_case(const mode *m, const case_def *d, double force, case_result *c, anet_error *err)
{
    memset(c, 0, sizeof *c);
    c->def = d;
    c->status = ANET_ACC_DONE;
    c->mean = c->ci = c->diff = c->diff_ci = NAN;
    int stochastic = d->kind == REFERENCE || d->kind == STOCHASTIC;
    int n_runs = stochastic ? m->seeds : 1;
    for (int s = 0; s < n_runs; s++) {
        anet_acc_run r = {d->method,
                          d->dt,
                          d->tol > 0.0 ? d->tol : 1e-6,
                          stochastic ? "events" : "mean-field",
                          stochastic ? s + 1 : -1,
                          force,
                          m->t_end,
                          m->avg_from};
        anet_acc_result res;
        int rc = anet_acc_run_one(m->o, &r, NULL, NULL, &res, err);
        if (rc != ANET_OK)
            return rc;
        c->evals += res.evals;
        c->seconds += res.seconds;
        char seed[24] = ""; /* none: the model has no randomness */
        if (stochastic)
            snprintf(seed, sizeof seed, "%ld", r.seed);
        char tol[32];
        rc = anet_csv_row(m->runs, err, "%.10g,%s,%s,%.10g,%s,%s,%.12g,%.12g,%.12g,%ld,%.6g,%s",
                          force, kind_name[d->kind], d->method, d->dt, tol_text(d, tol, sizeof tol),
                          seed, res.rg, res.rg_first, res.rg_second, res.evals, res.seconds,
                          status_name[res.status]);
        if (rc != ANET_OK)
            return rc;
        if (res.status != ANET_ACC_DONE) {
            c->status = res.status;
            return ANET_OK;
        }
        c->rg[c->n] = res.rg;
        c->first[c->n] = res.rg_first;
        c->second[c->n] = res.rg_second;
        c->n++;
    }
    if (stochastic) {
        anet_stats_ci95(c->rg, c->n, &c->mean, &c->ci);
    } else {
        c->mean = c->rg[0];
        c->ci = NAN;
    }
    return ANET_OK;
}

/* The difference from the reference: seed by seed for a stochastic case;
 * for a deterministic one from the reference's mean, within its interval. */
static void compare(case_result *c, const case_result *ref)
{
    if (c->status != ANET_ACC_DONE || ref->status != ANET_ACC_DONE)
        return;
    if (c->def->kind == REFERENCE) {
        c->diff = c->diff_ci = 0.0;
    } else if (c->def->kind == STOCHASTIC) {
        double d[MAX_SEEDS];
        for (int s = 0; s < c->n; s++)
            d[s] = c->rg[s] - ref->rg[s];
        anet_stats_ci95(d, c->n, &c->diff, &c->diff_ci);
    } else {
        c->diff = c->mean - ref->mean;
        c->diff_ci = ref->ci;
    }
}

/* How far a case is from steady: the window's second half's average minus
 * its first's, over the runs (mean, and its 95 % half-width: NAN for one
 * run). */
static void drift_of(const case_result *c, double *mean, double *half)
{
    double d[MAX_SEEDS];
    for (int s = 0; s < c->n; s++)
        d[s] = c->second[s] - c->first[s];
    if (c->status != ANET_ACC_DONE || c->n < 1)
        *mean = *half = NAN;
    else
        anet_stats_ci95(d, c->n, mean, half);
}

/* The probe build: the sheet's size, the force and the default T. */
static int probe(const anet_cli_scene_opts *o, const anet_acc_steady_opts *s, int *rows, int *cols,
                 double *force, double *t_end, double *avg_from, anet_error *err)
{
    anet_scene *scene;
    anet_sim *sim;
    int rc = anet_cli_build(o->scene_path, o->sets, o->n_sets, &scene, &sim, err);
    if (rc != ANET_OK)
        return rc;
    *rows = sim->lat->rows;
    *cols = sim->lat->cols;
    *force = anet_acc_force(o, sim);
    double t = s->t_end;
    if (!(t > 0.0))
        t = sim->n_segments > 0
                ? fmin(T_CAP,
                       (double)(sim->segments[0].step_end - sim->segments[0].step_begin) * sim->dt)
                : T_CAP;
    anet_cli_release(scene, sim);
    *t_end = fmax(GRID, GRID * round(t / GRID));
    double t0 = s->avg_from >= 0.0 ? s->avg_from : 0.9 * *t_end;
    *avg_from = GRID * round(t0 / GRID);
    if (!(*avg_from < *t_end))
        return anet_error_set(err, ANET_EUSAGE,
                              "--average-from %g: the averaging window [T0, T] is empty: T0 must "
                              "be below the end T = %g (--time; both are rounded to multiples "
                              "of %g)",
                              t0, *t_end, GRID);
    return ANET_OK;
}

static anet_csv *open_runs(const char *dir, const char *name, anet_error *err)
{
    char path[1200];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    return anet_csv_open(path,
                         "force,case,method,dt,tolerance,seed,rg_avg,rg_avg_first_half,"
                         "rg_avg_second_half,force_evals,cpu_s,status",
                         err);
}

/* ---- the methods at one force: steady.csv --------------------------------- */

typedef struct {
    const char *title;
    double ref_ci, ymin; /* the reference's half-width; the bottom of the axis */
    double xmin, xmax;   /* the cost axis */
    int seeds;
} steady_chart_ctx;

static void steady_chart(FILE *f, int chart, const void *ctx)
{
    (void)chart;
    const steady_chart_ctx *c = ctx;
    fprintf(f,
            "REF = %.10g\nYMIN = %.10g\n"
            "y(d) = abs(d) > YMIN ? abs(d) : YMIN\n"
            "lo(d, e) = abs(d) - e > YMIN ? abs(d) - e : YMIN\n"
            "set logscale xy\nset format y '10^{%%L}'\nset format x '10^{%%L}'\n"
            "set yrange [YMIN:*]\nset xrange [%.6g:%.6g]\n"
            "set key below horizontal font ',10'\n"
            "set title \"%s: steady-state error against cost\"\n"
            "set xlabel 'force evaluations, summed over the %d seeds (mean-field, "
            "quasi-static: one run)'\n"
            "set ylabel '|Rg - Rg_{ref}| (b), 95%% interval (paired by seed)'\n",
            c->ref_ci, c->ymin, c->xmin, c->xmax, c->title, c->seeds);
    fprintf(f, "plot ");
    for (size_t k = 0; k < sizeof chart_methods / sizeof *chart_methods; k++)
        fprintf(f,
                "'steady.csv' every ::1 using (strcol(12) eq 'ok' && strcol(1) eq "
                "'stochastic' && strcol(2) eq '%s' ? $10 : 1/0):(y($8)):(lo($8, $9)):(abs($8) + "
                "$9) with yerrorlines lw 2 pt %d ps 1.3 title '%s', \\\n     ",
                chart_methods[k], (int)k + 5, chart_methods[k]);
    fprintf(
        f,
        "'steady.csv' every ::1 using (strcol(12) eq 'ok' && strcol(1) eq 'mean-field' ? "
        "$10 : 1/0):(y($8)):(lo($8, $9)):(abs($8) + $9) with yerrorbars lw 2 pt 13 ps 2 "
        "title 'mean-field (heun 0.01)', \\\n     "
        "'steady.csv' every ::1 using (strcol(12) eq 'ok' && strcol(1) eq 'quasi-static' ? "
        "$10 : 1/0):(y($8)):(lo($8, $9)):(abs($8) + $9) with yerrorbars lw 2 pt 15 ps 2 "
        "title 'quasi-static (relax)', \\\n     "
        "'steady.csv' every ::1 using (strcol(12) eq 'ok' && strcol(1) eq 'stochastic' ? "
        "$10 : 1/0):(y($8)):(strcol(2) eq 'adaptive' ? sprintf('%%.0e', $4) : sprintf('%%g', "
        "$3)) with labels offset char 1.2,0.7 font ',8' notitle, \\\n     "
        "REF with lines dt 2 lw 2 lc rgb 'black' title \"reference's 95%% half-width (%d seeds)\", "
        "\\\n     "
        "'steady.csv' every ::1 using (strcol(1) eq 'reference' && strcol(12) eq 'ok' ? "
        "$10 : 1/0):(REF) with points pt 7 ps 2 lc rgb 'black' title 'reference (heun 0.01)'",
        c->seeds);
}

static void print_header(void)
{
    printf("%-24s %10s %9s %11s %9s %12s %9s %8s %8s %s\n", "case", "Rg", "+-95%", "dRg",
           "+-95%pair", "force_evals", "cpu_s", "x_evals", "x_cpu", "flags");
}

/* A row of the table; ref NULL for the reference itself. */
static void print_case(const case_result *c, const case_result *ref)
{
    char label[64];
    label_of(c->def, label, sizeof label);
    if (c->status != ANET_ACC_DONE) {
        printf("%-24s failed at seed %d: %s (%ld force evaluations, %.3g s); the rest "
               "skipped\n",
               label, c->n + 1,
               c->status == ANET_ACC_UNSTABLE ? "unstable" : "over the --budget of a run", c->evals,
               c->seconds);
        fflush(stdout);
        return;
    }
    const case_result *r = ref != NULL ? ref : c;
    char flags[64] = "";
    if (ref != NULL && isfinite(c->diff)) {
        int within = fabs(c->diff) <= ref->ci;
        int paired = c->def->kind == STOCHASTIC && fabs(c->diff) <= c->diff_ci;
        snprintf(flags, sizeof flags, "%s%s", within ? "within-ref-CI " : "",
                 paired ? "paired-CI-has-0" : "");
    }
    char ci[16] = "-"; /* none for the deterministic models */
    if (isfinite(c->ci))
        snprintf(ci, sizeof ci, "%.2g", c->ci);
    printf("%-24s %10.5f %9s %11.3g %9.2g %12ld %9.3g %8.3g %8.3g %s\n", label, c->mean, ci,
           c->diff, c->diff_ci, c->evals, c->seconds, (double)r->evals / (double)c->evals,
           r->seconds / c->seconds, flags);
    fflush(stdout);
}

static int sweep(const mode *m, double force, const char *title, anet_error *err)
{
    const char *dir = m->o->outdir;
    char path[1200];
    snprintf(path, sizeof path, "%s/steady.csv", dir);
    anet_csv *csv = anet_csv_open(path,
                                  "case,method,dt,tolerance,seeds,rg_mean,rg_ci95,rg_diff,"
                                  "rg_diff_ci95,force_evals,cpu_s,status",
                                  err);
    if (csv == NULL)
        return err->status;
    case_result *res = calloc(N_CASES, sizeof *res);
    if (res == NULL) {
        anet_csv_close(csv, err);
        return anet_error_set(err, ANET_ENOMEM, "out of memory");
    }
    int rc = ANET_OK;
    for (int k = 0; k < N_CASES && rc == ANET_OK; k++) {
        case_result *c = &res[k];
        if ((rc = run_case(m, &cases[k], force, c, err)) != ANET_OK)
            break;
        if (k == 0 && c->status != ANET_ACC_DONE) {
            rc = anet_error_set(err, ANET_ENUMERIC,
                                "the reference (heun, dt = 0.01) %s at f = %g, seed %d: nothing "
                                "to compare with; use a smaller force, a shorter --time or a "
                                "larger --budget",
                                c->status == ANET_ACC_UNSTABLE ? "became unstable"
                                                               : "passed the --budget",
                                force, c->n + 1);
            break;
        }
        compare(c, &res[0]);
        if (k == 0) {
            double drift, drift_ci;
            drift_of(c, &drift, &drift_ci);
            printf("reference: heun dt = 0.01: Rg = %.5f +- %.2g (95%%, %d seeds); drift "
                   "(the window's second half minus its first): %.3g +- %.2g\n",
                   c->mean, c->ci, c->n, drift, drift_ci);
            print_header();
        }
        print_case(c, k == 0 ? NULL : &res[0]);
        char tol[32];
        rc = anet_csv_row(csv, err, "%s,%s,%.10g,%s,%d,%.12g,%.6g,%.12g,%.6g,%ld,%.6g,%s",
                          kind_name[c->def->kind], c->def->method, c->def->dt,
                          tol_text(c->def, tol, sizeof tol), c->n, c->mean, c->ci, c->diff,
                          c->diff_ci, c->evals, c->seconds, status_name[c->status]);
    }
    int rc2 = anet_csv_close(csv, err);
    if (rc == ANET_OK)
        rc = rc2;
    if (rc != ANET_OK) {
        free(res);
        return rc;
    }

    /* the answer to the question the chart asks */
    const case_result *ref = &res[0];
    int any = 0;
    printf("as accurate as the reference can tell (|dRg| <= %.2g) at >= 20x fewer force "
           "evaluations:",
           ref->ci);
    for (int k = 1; k < N_CASES; k++) {
        const case_result *c = &res[k];
        if (c->status == ANET_ACC_DONE && fabs(c->diff) <= ref->ci &&
            (double)ref->evals >= 20.0 * (double)c->evals) {
            char label[64];
            label_of(c->def, label, sizeof label);
            printf("%s %s (x%.3g evaluations, x%.3g CPU)", any ? "," : "", label,
                   (double)ref->evals / (double)c->evals, ref->seconds / c->seconds);
            any = 1;
        }
    }
    printf("%s\n", any ? "" : " none");

    steady_chart_ctx cc = {title,   ref->ci, INFINITY, (double)ref->evals, (double)ref->evals,
                           m->seeds};
    for (int k = 1; k < N_CASES; k++) {
        const case_result *c = &res[k];
        if (c->status != ANET_ACC_DONE || !isfinite(c->diff))
            continue;
        cc.xmin = fmin(cc.xmin, (double)c->evals);
        cc.xmax = fmax(cc.xmax, (double)c->evals);
        double lo = fabs(c->diff) - c->diff_ci;
        if (fabs(c->diff) > 0.0)
            cc.ymin = fmin(cc.ymin, fabs(c->diff));
        if (lo > 0.0)
            cc.ymin = fmin(cc.ymin, lo);
    }
    if (ref->ci > 0.0)
        cc.ymin = fmin(cc.ymin, ref->ci);
    cc.ymin = isfinite(cc.ymin) ? 0.3 * cc.ymin : 1e-6;
    cc.xmin *= 0.5;
    cc.xmax *= 2.0;
    free(res);
    static const char *const names[] = {"steady_work_precision"};
    return anet_acc_charts(dir, "steady", names, 1, steady_chart, &cc, err);
}

/* ---- mean field and quasi-static against the stochastic state: agreement.csv */

typedef struct {
    const char *title;
    int seeds;
} agreement_chart_ctx;

static void agreement_chart(FILE *f, int chart, const void *ctx)
{
    (void)chart;
    const agreement_chart_ctx *c = ctx;
    fprintf(f,
            "set title \"%s: steady Rg against f\"\nset xlabel 'f (K b)'\n"
            "set ylabel 'Rg (b), time average'\n"
            "set key inside top right box opaque font ',10'\n"
            "set offsets graph 0.04, graph 0.04, graph 0.06, graph 0.06\n"
            "plot 'agreement.csv' every ::1 using 1:2:3 with yerrorbars lw 2 pt 7 ps 1.3 "
            "title 'stochastic: heun 0.01, events, %d seeds (95%%)', \\\n     "
            "'' every ::1 using 1:4 with linespoints lw 2 pt 5 title 'mean-field (heun 0.01)', "
            "\\\n     "
            "'' every ::1 using 1:5 with points lw 2 pt 6 ps 2.2 title 'quasi-static (relax)'",
            c->title, c->seeds);
}

static const char *agrees(const case_result *c, const case_result *ref)
{
    if (c->status != ANET_ACC_DONE || ref->status != ANET_ACC_DONE)
        return "failed";
    return fabs(c->diff) <= ref->ci ? "yes" : "no";
}

static int agreement(const mode *m, const anet_acc_steady_opts *s, const char *title,
                     anet_error *err)
{
    const char *dir = m->o->outdir;
    char path[1200];
    snprintf(path, sizeof path, "%s/agreement.csv", dir);
    anet_csv *csv = anet_csv_open(path,
                                  "force,rg_stochastic,rg_stochastic_ci95,rg_mean_field,"
                                  "rg_quasi_static,mean_field_minus_stochastic,"
                                  "quasi_static_minus_stochastic,mean_field_agrees,"
                                  "quasi_static_agrees,force_evals_stochastic,"
                                  "force_evals_mean_field,force_evals_quasi_static,"
                                  "drift_stochastic,drift_stochastic_ci95,drift_mean_field",
                                  err);
    if (csv == NULL)
        return err->status;
    const case_def *def_ref = &cases[0], *def_mf = NULL, *def_qs = NULL;
    for (int k = 0; k < N_CASES; k++) {
        if (cases[k].kind == MEAN_FIELD)
            def_mf = &cases[k];
        if (cases[k].kind == QUASI_STATIC)
            def_qs = &cases[k];
    }
    case_result *res = calloc(3, sizeof *res);
    if (res == NULL) {
        anet_csv_close(csv, err);
        return anet_error_set(err, ANET_ENOMEM, "out of memory");
    }
    case_result *ref = &res[0], *mf = &res[1], *qs = &res[2];
    printf("%8s %10s %9s %11s %10s %7s %13s %10s %7s %18s %11s\n", "f", "Rg", "+-95%", "mean-field",
           "diff", "agrees", "quasi-static", "diff", "agrees", "drift +-95%", "drift_mf");
    int rc = ANET_OK;
    for (int k = 0; k < s->n_forces && rc == ANET_OK; k++) {
        double f = s->forces[k];
        if ((rc = run_case(m, def_ref, f, ref, err)) != ANET_OK ||
            (rc = run_case(m, def_mf, f, mf, err)) != ANET_OK ||
            (rc = run_case(m, def_qs, f, qs, err)) != ANET_OK)
            break;
        compare(mf, ref);
        compare(qs, ref);
        double drift, drift_ci, drift_mf, unused;
        drift_of(ref, &drift, &drift_ci);
        drift_of(mf, &drift_mf, &unused);
        printf("%8g %10.5f %9.2g %11.5f %10.3g %7s %13.5f %10.3g %7s %9.2g +- %-6.2g %11.2g\n", f,
               ref->mean, ref->ci, mf->mean, mf->diff, agrees(mf, ref), qs->mean, qs->diff,
               agrees(qs, ref), drift, drift_ci, drift_mf);
        if (ref->status != ANET_ACC_DONE)
            printf("%8s the stochastic reference failed: %s\n", "", status_name[ref->status]);
        fflush(stdout);
        rc = anet_csv_row(
            csv, err, "%.10g,%.12g,%.6g,%.12g,%.12g,%.6g,%.6g,%s,%s,%ld,%ld,%ld,%.6g,%.6g,%.6g", f,
            ref->mean, ref->ci, mf->mean, qs->mean, mf->diff, qs->diff, agrees(mf, ref),
            agrees(qs, ref), ref->evals, mf->evals, qs->evals, drift, drift_ci, drift_mf);
    }
    free(res);
    int rc2 = anet_csv_close(csv, err);
    if (rc == ANET_OK)
        rc = rc2;
    if (rc != ANET_OK)
        return rc;
    agreement_chart_ctx cc = {title, m->seeds};
    static const char *const names[] = {"agreement"};
    return anet_acc_charts(dir, "agreement", names, 1, agreement_chart, &cc, err);
}

int anet_acc_steady(const anet_cli_scene_opts *o, const anet_acc_steady_opts *s)
{
    anet_error err;
    anet_error_reset(&err);
    int rows, cols;
    double force, t_end, avg_from;
    int rc = probe(o, s, &rows, &cols, &force, &t_end, &avg_from, &err);
    if (rc != ANET_OK)
        return anet_cli_fail(&err);
    if ((rc = anet_mkdirs(o->outdir, &err)) != ANET_OK)
        return anet_cli_fail(&err);
    mode m = {o, s->seeds, t_end, avg_from, NULL};
    char title[200];
    if (s->n_forces > 0)
        snprintf(title, sizeof title, "%d x %d sheet, T = %g, Rg averaged over [%g, %g]", rows,
                 cols, t_end, avg_from, t_end);
    else
        snprintf(title, sizeof title, "%d x %d sheet, f = %g, T = %g, Rg averaged over [%g, %g]",
                 rows, cols, force, t_end, avg_from, t_end);
    printf("steady state: %s; seeds 1..%d (events switching: one realisation per seed, shared "
           "by every method)\n",
           title, s->seeds);
    fflush(stdout);
    m.runs = open_runs(o->outdir, s->n_forces > 0 ? "agreement_runs.csv" : "steady_runs.csv", &err);
    if (m.runs == NULL)
        return anet_cli_fail(&err);
    rc = s->n_forces > 0 ? agreement(&m, s, title, &err) : sweep(&m, force, title, &err);
    int rc2 = anet_csv_close(m.runs, &err);
    if (rc == ANET_OK)
        rc = rc2;
    if (rc != ANET_OK)
        return anet_cli_fail(&err);
    if (s->n_forces > 0)
        printf("wrote %s/agreement.csv, agreement_runs.csv, agreement.png/.svg, agreement.gp\n",
               o->outdir);
    else
        printf("wrote %s/steady.csv, steady_runs.csv, steady_work_precision.png/.svg, "
               "steady.gp\n",
               o->outdir);
    return 0;
}
