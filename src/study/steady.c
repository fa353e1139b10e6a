/* The steady-state error of every method (steady.h). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io/csv.h"
#include "study/charts.h"
#include "study/steady.h"

#define GRID ANET_STEADY_GRID

static const char *const kind_name[] = {"reference", "stochastic", "mean-field", "quasi-static"};

/* The reference first: the others are differences from it. */
static const anet_steady_case_def cases[] = {
    {ANET_STEADY_REFERENCE, "heun", 0.01, 0.0},
    {ANET_STEADY_STOCHASTIC, "heun", 0.005, 0.0},
    {ANET_STEADY_STOCHASTIC, "heun", 0.02, 0.0},
    {ANET_STEADY_STOCHASTIC, "heun-full", 0.01, 0.0},
    {ANET_STEADY_STOCHASTIC, "rk4", 0.02, 0.0},
    {ANET_STEADY_STOCHASTIC, "rkc", 0.01, 0.0},
    {ANET_STEADY_STOCHASTIC, "rkc", 0.05, 0.0},
    {ANET_STEADY_STOCHASTIC, "rkc", 0.1, 0.0},
    {ANET_STEADY_STOCHASTIC, "rkc", 0.2, 0.0},
    {ANET_STEADY_STOCHASTIC, "backward-euler", 0.05, 0.0},
    {ANET_STEADY_STOCHASTIC, "backward-euler", 0.1, 0.0},
    {ANET_STEADY_STOCHASTIC, "backward-euler", 0.2, 0.0},
    {ANET_STEADY_STOCHASTIC, "adaptive", GRID, 1e-3},
    {ANET_STEADY_STOCHASTIC, "adaptive", GRID, 1e-4},
    {ANET_STEADY_STOCHASTIC, "adaptive", GRID, 1e-5},
    {ANET_STEADY_MEAN_FIELD, "heun", 0.01, 0.0},
    /* dt: FIRE's first step, capped at 1 / sqrt(rho) (stepper.c) */
    {ANET_STEADY_QUASI_STATIC, "relax", 0.1, 0.0},
};
#define N_CASES ((int)(sizeof cases / sizeof *cases))
/* the methods of the chart's point sets */
static const char *const chart_methods[] = {"heun", "heun-full",      "rk4",
                                            "rkc",  "backward-euler", "adaptive"};

/* What every run of the study shares. */
typedef struct {
    const anet_scene *scene;
    int seeds;
    double t_end, avg_from;
    long budget;
    anet_csv *runs; /* one row per run */
} mode;

void anet_steady_case_label(const anet_steady_case_def *d, char *s, size_t n)
{
    if (d->kind == ANET_STEADY_QUASI_STATIC)
        snprintf(s, n, "quasi-static (relax)");
    else if (d->kind == ANET_STEADY_MEAN_FIELD)
        snprintf(s, n, "mean-field (heun %g)", d->dt);
    else if (strcmp(d->method, "adaptive") == 0)
        snprintf(s, n, "adaptive tol %.0e", d->tol);
    else
        snprintf(s, n, "%s %g", d->method, d->dt);
}

/* The tolerance column: empty for the fixed-step methods. */
static const char *tol_text(const anet_steady_case_def *d, char *s, size_t n)
{
    s[0] = '\0';
    if (d->tol > 0.0)
        snprintf(s, n, "%.10g", d->tol);
    return s;
}

/* How far a case is from steady (steady.h: drift). */
static void drift_of(anet_steady_case *c)
{
    double d[ANET_STEADY_MAX_SEEDS];
    for (int s = 0; s < c->n; s++)
        d[s] = c->second[s] - c->first[s];
    if (c->status != ANET_STUDY_DONE || c->n < 1)
        c->drift = c->drift_ci = NAN;
    else
        anet_stats_ci95(d, c->n, &c->drift, &c->drift_ci);
}

/* Runs a case for each seed (once for the deterministic models), writing
 * each run's row; stops at the first run that fails. */
static int run_case(const mode *m, const anet_steady_case_def *d, double force, anet_steady_case *c,
                    anet_error *err)
{
    memset(c, 0, sizeof *c);
    c->def = d;
    c->status = ANET_STUDY_DONE;
    c->mean = c->ci = c->diff = c->diff_ci = NAN;
    int stochastic = d->kind == ANET_STEADY_REFERENCE || d->kind == ANET_STEADY_STOCHASTIC;
    int n_runs = stochastic ? m->seeds : 1;
    for (int s = 0; s < n_runs; s++) {
        anet_study_run r = {d->method,
                            d->dt,
                            d->tol > 0.0 ? d->tol : 1e-6,
                            stochastic ? ANET_SWITCH_EVENTS : ANET_SWITCH_MEAN_FIELD,
                            stochastic ? s + 1 : -1,
                            force,
                            m->t_end,
                            m->avg_from,
                            m->budget};
        anet_study_result res;
        int rc = anet_study_run_one(m->scene, &r, NULL, NULL, &res, err);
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
                          anet_study_status_name(res.status));
        if (rc != ANET_OK)
            return rc;
        if (res.status != ANET_STUDY_DONE) {
            c->status = res.status;
            drift_of(c);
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
    drift_of(c);
    return ANET_OK;
}

/* The difference from the reference: seed by seed for a stochastic case;
 * for a deterministic one from the reference's mean, within its interval. */
static void compare(anet_steady_case *c, const anet_steady_case *ref)
{
    if (c->status != ANET_STUDY_DONE || ref->status != ANET_STUDY_DONE)
        return;
    if (c->def->kind == ANET_STEADY_REFERENCE) {
        c->diff = c->diff_ci = 0.0;
    } else if (c->def->kind == ANET_STEADY_STOCHASTIC) {
        double d[ANET_STEADY_MAX_SEEDS];
        for (int s = 0; s < c->n; s++)
            d[s] = c->rg[s] - ref->rg[s];
        anet_stats_ci95(d, c->n, &c->diff, &c->diff_ci);
    } else {
        c->diff = c->mean - ref->mean;
        c->diff_ci = ref->ci;
    }
}

const char *anet_steady_agrees(const anet_steady_case *c, const anet_steady_case *ref)
{
    if (c->status != ANET_STUDY_DONE || ref->status != ANET_STUDY_DONE)
        return "failed";
    return fabs(c->diff) <= ref->ci ? "yes" : "no";
}

/* The probe: the sheet's size, the force, T and T0. */
static int probe(const anet_scene *scene, const anet_steady_desc *s, anet_steady_info *info,
                 anet_error *err)
{
    anet_study_sheet sh;
    int rc = anet_study_sheet_of(scene, 0, &sh, err);
    if (rc != ANET_OK)
        return rc;
    memset(info, 0, sizeof *info);
    info->rows = sh.rows;
    info->cols = sh.cols;
    info->seeds = s->seeds;
    info->agreement = s->n_forces > 0;
    double t = s->t_end;
    if (!(t > 0.0))
        t = sh.first_time > 0.0 ? fmin(ANET_STEADY_T_CAP, sh.first_time) : ANET_STEADY_T_CAP;
    info->force = s->force;
    if (isnan(s->force)) {
        if ((rc = anet_study_first_force(scene, &info->force, err)) != ANET_OK)
            return rc;
    }
    info->t_end = fmax(GRID, GRID * round(t / GRID));
    double t0 = s->avg_from >= 0.0 ? s->avg_from : 0.9 * info->t_end;
    info->avg_from = GRID * round(t0 / GRID);
    if (!(info->avg_from < info->t_end))
        return anet_error_set(err, ANET_EUSAGE,
                              "--average-from %g: the averaging window [T0, T] is empty: T0 must "
                              "be below the end T = %g (--time; both are rounded to multiples "
                              "of %g)",
                              t0, info->t_end, GRID);
    return ANET_OK;
}

static anet_csv *open_in(const char *dir, const char *name, const char *header, anet_error *err)
{
    char path[1200];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    return anet_csv_open(path, header, err);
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

/* The chart's axes: every finished case's cost and error bar. */
static void steady_axes(const anet_steady_case *res, steady_chart_ctx *cc)
{
    const anet_steady_case *ref = &res[0];
    cc->xmin = cc->xmax = (double)ref->evals;
    cc->ymin = INFINITY;
    for (int k = 1; k < N_CASES; k++) {
        const anet_steady_case *c = &res[k];
        if (c->status != ANET_STUDY_DONE || !isfinite(c->diff))
            continue;
        cc->xmin = fmin(cc->xmin, (double)c->evals);
        cc->xmax = fmax(cc->xmax, (double)c->evals);
        double lo = fabs(c->diff) - c->diff_ci;
        if (fabs(c->diff) > 0.0)
            cc->ymin = fmin(cc->ymin, fabs(c->diff));
        if (lo > 0.0)
            cc->ymin = fmin(cc->ymin, lo);
    }
    if (ref->ci > 0.0)
        cc->ymin = fmin(cc->ymin, ref->ci);
    cc->ymin = isfinite(cc->ymin) ? 0.3 * cc->ymin : 1e-6;
    cc->xmin *= 0.5;
    cc->xmax *= 2.0;
}

/* Every case at the force, into steady.csv, then its chart. */
static int sweep(const mode *m, const anet_steady_info *info, const char *dir,
                 const anet_steady_observer *obs, anet_error *err)
{
    anet_csv *csv = open_in(dir, "steady.csv",
                            "case,method,dt,tolerance,seeds,rg_mean,rg_ci95,rg_diff,"
                            "rg_diff_ci95,force_evals,cpu_s,status",
                            err);
    if (csv == NULL)
        return err->status;
    anet_steady_case *res = calloc(N_CASES, sizeof *res);
    if (res == NULL) {
        anet_csv_close(csv, NULL);
        return anet_error_set(err, ANET_ENOMEM, "out of memory");
    }
    int rc = ANET_OK;
    for (int k = 0; k < N_CASES && rc == ANET_OK; k++) {
        anet_steady_case *c = &res[k];
        if ((rc = run_case(m, &cases[k], info->force, c, err)) != ANET_OK)
            break;
        if (k == 0 && c->status != ANET_STUDY_DONE) {
            rc = anet_error_set(err, ANET_ENUMERIC,
                                "the reference (heun, dt = 0.01) %s at f = %g, seed %d: nothing "
                                "to compare with; use a smaller force, a shorter --time or a "
                                "larger --budget",
                                c->status == ANET_STUDY_UNSTABLE ? "became unstable"
                                                                 : "passed the --budget",
                                info->force, c->n + 1);
            break;
        }
        compare(c, &res[0]);
        if (obs->case_done != NULL &&
            (rc = obs->case_done(obs->ctx, c, k == 0 ? NULL : &res[0], err)) != ANET_OK)
            break;
        char tol[32];
        rc = anet_csv_row(csv, err, "%s,%s,%.10g,%s,%d,%.12g,%.6g,%.12g,%.6g,%ld,%.6g,%s",
                          kind_name[c->def->kind], c->def->method, c->def->dt,
                          tol_text(c->def, tol, sizeof tol), c->n, c->mean, c->ci, c->diff,
                          c->diff_ci, c->evals, c->seconds, anet_study_status_name(c->status));
    }
    int rc2 = anet_csv_close(csv, err);
    if (rc == ANET_OK)
        rc = rc2;
    if (rc == ANET_OK && obs->end != NULL)
        rc = obs->end(obs->ctx, res, N_CASES, err);
    steady_chart_ctx cc = {info->title, res[0].ci, 0.0, 0.0, 0.0, m->seeds};
    if (rc == ANET_OK)
        steady_axes(res, &cc);
    free(res);
    if (rc != ANET_OK)
        return rc;
    static const char *const names[] = {"steady_work_precision"};
    return anet_study_charts(dir, "steady", names, 1, steady_chart, &cc, err);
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
            "set key tmargin horizontal center font ',10'\n" /* above the plot: it covers no data */
            "set offsets graph 0.04, graph 0.04, graph 0.06, graph 0.06\n"
            "plot 'agreement.csv' every ::1 using 1:2:3 with yerrorbars lw 2 pt 7 ps 1.3 "
            "title 'stochastic: heun 0.01, events, %d seeds (95%%)', \\\n     "
            "'' every ::1 using 1:4 with linespoints lw 2 pt 5 title 'mean-field (heun 0.01)', "
            "\\\n     "
            "'' every ::1 using 1:5 with points lw 2 pt 6 ps 2.2 title 'quasi-static (relax)'",
            c->title, c->seeds);
}

/* The first case of a kind. */
static const anet_steady_case_def *case_of(int kind)
{
    for (int k = 0; k < N_CASES; k++)
        if (cases[k].kind == kind)
            return &cases[k];
    return NULL;
}

static int agreement(const mode *m, const anet_steady_desc *s, const anet_steady_info *info,
                     const anet_steady_observer *obs, anet_error *err)
{
    anet_csv *csv = open_in(s->outdir, "agreement.csv",
                            "force,rg_stochastic,rg_stochastic_ci95,rg_mean_field,"
                            "rg_quasi_static,mean_field_minus_stochastic,"
                            "quasi_static_minus_stochastic,mean_field_agrees,"
                            "quasi_static_agrees,force_evals_stochastic,"
                            "force_evals_mean_field,force_evals_quasi_static,"
                            "drift_stochastic,drift_stochastic_ci95,drift_mean_field",
                            err);
    if (csv == NULL)
        return err->status;
    anet_steady_case *res = calloc(3, sizeof *res);
    if (res == NULL) {
        anet_csv_close(csv, NULL);
        return anet_error_set(err, ANET_ENOMEM, "out of memory");
    }
    anet_steady_case *ref = &res[0], *mf = &res[1], *qs = &res[2];
    int rc = ANET_OK;
    for (int k = 0; k < s->n_forces && rc == ANET_OK; k++) {
        double f = s->forces[k];
        if ((rc = run_case(m, case_of(ANET_STEADY_REFERENCE), f, ref, err)) != ANET_OK ||
            (rc = run_case(m, case_of(ANET_STEADY_MEAN_FIELD), f, mf, err)) != ANET_OK ||
            (rc = run_case(m, case_of(ANET_STEADY_QUASI_STATIC), f, qs, err)) != ANET_OK)
            break;
        compare(mf, ref);
        compare(qs, ref);
        if (obs->force_done != NULL &&
            (rc = obs->force_done(obs->ctx, f, ref, mf, qs, err)) != ANET_OK)
            break;
        rc = anet_csv_row(csv, err,
                          "%.10g,%.12g,%.6g,%.12g,%.12g,%.6g,%.6g,%s,%s,%ld,%ld,%ld,%.6g,%.6g,%.6g",
                          f, ref->mean, ref->ci, mf->mean, qs->mean, mf->diff, qs->diff,
                          anet_steady_agrees(mf, ref), anet_steady_agrees(qs, ref), ref->evals,
                          mf->evals, qs->evals, ref->drift, ref->drift_ci, mf->drift);
    }
    free(res);
    int rc2 = anet_csv_close(csv, err);
    if (rc == ANET_OK)
        rc = rc2;
    if (rc != ANET_OK)
        return rc;
    agreement_chart_ctx cc = {info->title, m->seeds};
    static const char *const names[] = {"agreement"};
    return anet_study_charts(s->outdir, "agreement", names, 1, agreement_chart, &cc, err);
}

int anet_steady_run(const anet_scene *scene, const anet_steady_desc *s,
                    const anet_steady_observer *obs, anet_error *err)
{
    anet_steady_info info;
    int rc = probe(scene, s, &info, err);
    if (rc != ANET_OK)
        return rc;
    if ((rc = anet_mkdirs(s->outdir, err)) != ANET_OK)
        return rc;
    char title[200];
    if (info.agreement)
        snprintf(title, sizeof title, "%d x %d sheet, T = %g, Rg averaged over [%g, %g]", info.rows,
                 info.cols, info.t_end, info.avg_from, info.t_end);
    else
        snprintf(title, sizeof title, "%d x %d sheet, f = %g, T = %g, Rg averaged over [%g, %g]",
                 info.rows, info.cols, info.force, info.t_end, info.avg_from, info.t_end);
    info.title = title;
    if (obs->begin != NULL && (rc = obs->begin(obs->ctx, &info, err)) != ANET_OK)
        return rc;
    mode m = {scene, s->seeds, info.t_end, info.avg_from, s->budget, NULL};
    m.runs = open_in(s->outdir, info.agreement ? "agreement_runs.csv" : "steady_runs.csv",
                     "force,case,method,dt,tolerance,seed,rg_avg,rg_avg_first_half,"
                     "rg_avg_second_half,force_evals,cpu_s,status",
                     err);
    if (m.runs == NULL)
        return err->status;
    rc = info.agreement ? agreement(&m, s, &info, obs, err) : sweep(&m, &info, s->outdir, obs, err);
    int rc2 = anet_csv_close(m.runs, err);
    if (rc == ANET_OK)
        rc = rc2;
    return rc;
}
