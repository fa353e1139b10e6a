/* Work-precision of every method (accuracy.h). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io/csv.h"
#include "sim/stepper.h"
#include "study/accuracy.h"
#include "study/charts.h"

/* the fixed-step methods and the adaptive one */
#define MAX_CURVES 16

typedef struct {
    const char *title;
    const anet_accuracy_curve *cv;
    int n_curves;
    int events; /* the links switch during the run (not --frozen) */
} trajectory_charts;

/* work_precision (chart 0) and convergence (chart 1) of accuracy.csv */
static void trajectory_chart(FILE *f, int chart, const void *ctx)
{
    const trajectory_charts *tc = ctx;
    fprintf(f, "set logscale xy\nset format y '10^{%%L}'\nset format x '10^{%%L}'\n");
    if (chart == 0)
        fprintf(f,
                "set title \"%s: error against cost\"\nset xlabel 'force "
                "evaluations (a Hessian-vector product counts as one)'\n"
                "set ylabel 'RMS node error at T (b)'\n",
                tc->title);
    else
        fprintf(f,
                "set title \"%s: error against step size\"\nset xlabel 'dt "
                "(gamma/K)'\nset ylabel 'RMS node error at T (b)'\n",
                tc->title);
    /* why every fixed-step method comes out near first order with switching */
    if (chart == 1 && tc->events)
        fprintf(f, "set label 1 \"With switching every fixed-step method is about first "
                   "order:\\na switch is applied at the step after its time, up to dt late "
                   "(an O(dt) error\\neach time; docs/methods.md). --frozen keeps the "
                   "states and shows each method's own order.\" at graph 0.02, graph 0.97 "
                   "left front font ',9' boxed\nset style textbox opaque noborder\n");
    fprintf(f, "plot ");
    int first = 1;
    for (int c = 0; c < tc->n_curves; c++) {
        const anet_accuracy_curve *cu = &tc->cv[c];
        if (chart == 1 && cu->adaptive)
            continue;
        char label[96];
        if (chart == 1 && isfinite(cu->order))
            snprintf(label, sizeof label, "%s (order %.2f)", cu->method, cu->order);
        else
            snprintf(label, sizeof label, "%s", cu->method);
        fprintf(f,
                "%s'accuracy.csv' every ::1 using %d:(strcol(1) eq '%s' && $4 > 0 "
                "? $4 : 1/0) with linespoints lw 2 pt %d title '%s'",
                first ? "" : ", \\\n     ", chart == 0 ? 5 : 2, cu->method, 5 + c, label);
        first = 0;
    }
}

/* Each method's points: fixed steps from 0.8 of its limit c / lambda
 * (from 8 times the explicit limit 2 / lambda without one) halving, each
 * rounded to the nearest step that divides T, and tolerances 1e-3 ..
 * 1e-8 for the adaptive method (stepping within intervals of 0.5, at
 * most T). The fixed-step methods are the stepper table's time
 * integrators (order > 0) that do not choose their own steps. */
static int make_curves(double lam, double t_end, anet_accuracy_curve *cv)
{
    const anet_stepper_type *const *types = anet_stepper_types();
    int n = 0;
    for (int i = 0; types[i] != NULL && n < MAX_CURVES - 1; i++) {
        const anet_stepper_type *t = types[i];
        if (t->order <= 0 || t->stops_on_switches)
            continue;
        anet_accuracy_curve *c = &cv[n++];
        memset(c, 0, sizeof *c);
        c->method = t->name;
        c->order = NAN;
        double h0 = t->stability > 0.0 ? 0.8 * t->stability / lam : 8.0 * (2.0 / lam);
        h0 = fmin(h0, t_end / 4.0);
        for (int k = 0; k < ANET_ACCURACY_POINTS; k++) {
            double dt = h0 / (double)(1 << k);
            dt = t_end / ceil(t_end / dt - 1e-9);
            c->h[k] = c->dt[k] = dt;
        }
    }
    anet_accuracy_curve *ad = &cv[n++];
    memset(ad, 0, sizeof *ad);
    ad->method = "adaptive";
    ad->adaptive = 1;
    ad->order = NAN;
    for (int k = 0; k < ANET_ACCURACY_POINTS; k++) {
        ad->h[k] = pow(10.0, -3.0 - k);
        ad->dt[k] = fmin(0.5, t_end);
    }
    return n;
}

/* The sheet as the scene builds it: its size, T, the force, lambda_max. */
static int probe(const anet_scene *scene, const anet_accuracy_desc *d, anet_accuracy_info *info,
                 anet_error *err)
{
    anet_study_sheet sh;
    int rc = anet_study_sheet_of(scene, 1, &sh, err);
    if (rc != ANET_OK)
        return rc;
    memset(info, 0, sizeof *info);
    info->rows = sh.rows;
    info->cols = sh.cols;
    info->frozen = d->frozen;
    info->budget = d->budget > 0 ? d->budget : ANET_STUDY_BUDGET;
    info->t_end = d->t_end > 0.0 ? d->t_end : fmin(5.0, sh.total_time);
    info->lambda = sh.lambda;
    info->force = d->force;
    if (rc == ANET_OK && isnan(d->force))
        rc = anet_study_first_force(scene, &info->force, err);
    return rc;
}

/* Runs every point of the curves into csv against the reference (rx, ry). */
static int run_points(const anet_scene *scene, const anet_accuracy_info *info,
                      const anet_accuracy_observer *obs, anet_accuracy_curve *cv, int n_curves,
                      const double *rx, const double *ry, double *x, double *y, anet_csv *csv,
                      anet_error *err)
{
    const int n = info->rows * info->cols;
    const anet_switching_kind sw = info->frozen ? ANET_SWITCH_FROZEN : ANET_SWITCH_EVENTS;
    for (int c = 0; c < n_curves; c++) {
        anet_accuracy_curve *cu = &cv[c];
        for (int k = 0; k < ANET_ACCURACY_POINTS; k++) {
            anet_study_run r = {cu->method,  cu->dt[k], cu->adaptive ? cu->h[k] : 1e-6,
                                sw,          -1,        info->force,
                                info->t_end, -1.0,      info->budget};
            anet_study_result res;
            int rc = anet_study_run_one(scene, &r, x, y, &res, err);
            if (rc != ANET_OK)
                return rc;
            cu->evals[k] = res.evals;
            cu->seconds[k] = res.seconds;
            cu->wall[k] = res.wall;
            cu->err[k] = anet_study_rms(x, y, rx, ry, n);
            cu->n = k + 1;
            if (cu->adaptive)
                rc = anet_csv_row(csv, err, "%s,%.10g,%.10g,%.10g,%ld,%.6g,%.6g", cu->method,
                                  cu->dt[k], cu->h[k], cu->err[k], cu->evals[k], cu->seconds[k],
                                  cu->wall[k]);
            else
                rc = anet_csv_row(csv, err, "%s,%.10g,,%.10g,%ld,%.6g,%.6g", cu->method, cu->h[k],
                                  cu->err[k], cu->evals[k], cu->seconds[k], cu->wall[k]);
            if (rc == ANET_OK && obs->point != NULL)
                rc = obs->point(obs->ctx, cu, k, err);
            if (rc != ANET_OK)
                return rc;
        }
        if (!cu->adaptive)
            cu->order = anet_study_fit_order(cu->dt, cu->err, cu->n);
    }
    return ANET_OK;
}

int anet_accuracy_run(const anet_scene *scene, const anet_accuracy_desc *d,
                      const anet_accuracy_observer *obs, anet_error *err)
{
    anet_accuracy_info info;
    anet_accuracy_curve cv[MAX_CURVES];
    anet_csv *csv = NULL;
    double *buf = NULL;
    int rc = probe(scene, d, &info, err);
    if (rc != ANET_OK)
        return rc;
    const int n = info.rows * info.cols;
    if ((buf = malloc(4 * (size_t)n * sizeof *buf)) == NULL) {
        rc = anet_error_set(err, ANET_ENOMEM, "out of memory");
        goto done;
    }
    double *rx = buf, *ry = buf + n, *x = buf + 2 * n, *y = buf + 3 * n;
    anet_study_run ref = {"adaptive", fmin(0.05, info.t_end),
                          1e-11,      info.frozen ? ANET_SWITCH_FROZEN : ANET_SWITCH_EVENTS,
                          -1,         info.force,
                          info.t_end, -1.0,
                          info.budget};
    anet_study_result res;
    if ((rc = anet_study_run_one(scene, &ref, rx, ry, &res, err)) != ANET_OK)
        goto done;
    if (res.status != ANET_STUDY_DONE) {
        rc = anet_error_set(err, ANET_ENUMERIC,
                            "the reference (adaptive, tolerance 1e-11) did not reach T = %g "
                            "within %ld force evaluations: the sheet is too stiff for it (active "
                            "bonds collapsing, f > K b, make the active force's stiffness f/L "
                            "grow without bound); use a smaller force, a shorter --time or a "
                            "larger --budget",
                            info.t_end, info.budget);
        goto done;
    }
    info.ref_evals = res.evals;
    info.ref_seconds = res.seconds;
    if (obs->begin != NULL && (rc = obs->begin(obs->ctx, &info, err)) != ANET_OK)
        goto done;
    int n_curves = make_curves(info.lambda, info.t_end, cv);
    char path[1200];
    snprintf(path, sizeof path, "%s/accuracy.csv", d->outdir);
    if ((rc = anet_mkdirs(d->outdir, err)) != ANET_OK)
        goto done;
    csv = anet_csv_open(path, "method,dt,tolerance,error,force_evals,cpu_s,wall_s", err);
    if (csv == NULL) {
        rc = err->status;
        goto done;
    }
    rc = run_points(scene, &info, obs, cv, n_curves, rx, ry, x, y, csv, err);
    int rc2 = anet_csv_close(csv, err);
    csv = NULL;
    if (rc == ANET_OK)
        rc = rc2;
    if (rc == ANET_OK && obs->end != NULL)
        rc = obs->end(obs->ctx, cv, n_curves, err);
    if (rc != ANET_OK)
        goto done;
    char title[160];
    snprintf(title, sizeof title, "%d x %d sheet, f = %g, %s switching, T = %g", info.rows,
             info.cols, info.force, info.frozen ? "frozen" : "events", info.t_end);
    static const char *const names[] = {"work_precision", "convergence"};
    trajectory_charts tc = {title, cv, n_curves, !info.frozen};
    rc = anet_study_charts(d->outdir, "accuracy", names, 2, trajectory_chart, &tc, err);
done:
    anet_csv_close(csv, NULL);
    free(buf);
    return rc;
}
