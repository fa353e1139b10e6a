/* Where each explicit method fails, measured against where it should
 * (anet limits; docs/methods.md, "Measured stability limits").
 *
 * For each force f and state time T the scene's sheet is run with its own
 * method and dt and telegraph switching at f to time T; that state, its ON
 * links frozen, is the case. Per case: lambda_max of the frozen-state
 * Hessian (Lanczos), and for every method of the stepper table with a
 * stability limit the predicted limit c / lambda_max (c from the table)
 * and the measured one: a bisection in log dt (anet_limits_bisect) of
 * "fails within N steps" (positions not finite, the frozen-state energy E
 * rising in a step, or the run at dt ending away from the run at dt/2 by
 * more than its order allows), from the state nudged by a fixed 1e-6 b
 * perturbation so every mode is present, and the largest lambda_max along
 * the probe's trajectory. Writes DIR/limits.csv, the charts
 * limits.{png,svg} (measured against predicted) and limits_force.{png,svg}
 * (the limits against f, a panel per method, a curve per T) and
 * limits.gp, the script that drew them.
 */
#ifndef ANET_STUDY_LIMITS_H
#define ANET_STUDY_LIMITS_H

#include "study/study.h"

typedef struct {
    const double *forces; /* ascending */
    int n_forces;
    const double *times; /* ascending, >= 0 */
    int n_times;
    int steps;          /* N */
    const char *outdir; /* the CSV, the charts and the script go here (made if missing) */
} anet_limits_desc;

/* What a probe at one dt found. */
enum { ANET_LIMITS_PASS, ANET_LIMITS_NONFINITE, ANET_LIMITS_ENERGY, ANET_LIMITS_HALF };

typedef struct {
    int verdict;    /* ANET_LIMITS_* */
    int step;       /* the step it fired at (HALF: N), 0 for PASS */
    double half;    /* RMS distance of the runs at dt and dt/2 (b); NAN if not run */
    double quarter; /* the same of the runs at dt/2 and dt/4; NAN if not run */
} anet_limits_outcome;

/* "none", "nonfinite", "energy", "half-step". */
const char *anet_limits_verdict_name(int verdict);

/* An outcome as a table shows it: "stable", or "<verdict>@<step>", into
 * buf; returns buf. */
const char *anet_limits_verdict_text(const anet_limits_outcome *o, char *buf, size_t n);

/* One method at one case. */
typedef struct {
    double force, time; /* the case */
    int n_on;           /* its ON links */
    double lambda;      /* lambda_max of its frozen-state Hessian */
    const char *method;
    double c, predicted, measured;    /* measured: NAN when no bracket was found */
    anet_limits_outcome at095, at105; /* at 0.95 and 1.05 times the prediction */
    double lambda_probe; /* largest lambda_max along the probe at the measured limit; NAN: none */
} anet_limits_row;

typedef struct {
    void *ctx;
    /* before the first case: title names the sheet, the method, dt and N */
    int (*begin)(void *ctx, const char *title, anet_error *err);
    int (*row)(void *ctx, const anet_limits_row *row, anet_error *err);
} anet_limits_observer;

/* Runs the study on scene. ANET_OK; ANET_ENUMERIC if the scene's own run
 * blows up before a state time; a failure to write the CSV or draw the
 * charts; or an observer's failure; err set. */
int anet_limits_run(const anet_scene *scene, const anet_limits_desc *d,
                    const anet_limits_observer *obs, anet_error *err);

/* Does dt pass (*pass = 1) or fail (0)? ANET_OK, or a failure that stops
 * the search. */
typedef int (*anet_limits_test)(void *ctx, double dt, int *pass, anet_error *err);

/* The bisection behind a measured limit: a bracket [lo, hi] (lo passes,
 * hi fails) found from [guess/2, 2 guess] by halving lo or doubling hi (at
 * most 12 times each), then 30 bisections in log dt; *limit the largest
 * passing dt found (within a factor 2^(2^-30 log2(hi/lo)) of the true
 * threshold of a monotone test), NAN when no bracket was found. */
int anet_limits_bisect(anet_limits_test test, void *ctx, double guess, double *limit,
                       anet_error *err);

#endif
