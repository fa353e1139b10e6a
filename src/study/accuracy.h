/* Work-precision of every method on the scene's sheet (anet accuracy).
 *
 * Each fixed-step method of the stepper table over six step sizes, halving
 * from 0.8 of its stability limit (from 8 times the explicit limit for the
 * methods without one), and the adaptive method over tolerances 1e-3 ..
 * 1e-8, all on the same forcing realisation (events switching: switching
 * times drawn once from the seed; frozen: the states of t = 0 kept, to see
 * each method's own order), against a reference from the adaptive method
 * at tolerance 1e-11, stepping onto every switching time. Error: the RMS
 * node displacement from the reference at time T. Cost: force evaluations
 * (a Hessian-vector product counted as one) and CPU time. Writes
 * DIR/accuracy.csv and the charts work_precision.{png,svg} (error against
 * force evaluations) and convergence.{png,svg} (error against dt, with the
 * fitted order of each method), and accuracy.gp, the script that drew them.
 */
#ifndef ANET_STUDY_ACCURACY_H
#define ANET_STUDY_ACCURACY_H

#include "study/study.h"

#define ANET_ACCURACY_POINTS 6

typedef struct {
    double t_end;       /* T; 0: the scene's protocol time, at most 5 */
    int frozen;         /* frozen switching instead of events */
    double force;       /* NAN: the protocol's first force value */
    long budget;        /* force evaluations per run; 0: ANET_STUDY_BUDGET */
    const char *outdir; /* the CSV, the charts and the script go here (made if missing) */
} anet_accuracy_desc;

/* One method's points, filled as they run. */
typedef struct {
    const char *method;
    int adaptive;                         /* the points are tolerances */
    int n;                                /* points so far */
    double h[ANET_ACCURACY_POINTS];       /* dt, or tolerance */
    double dt[ANET_ACCURACY_POINTS];      /* the step (adaptive: its interval) */
    double err[ANET_ACCURACY_POINTS];     /* RMS error at T (b); infinite: gave up */
    long evals[ANET_ACCURACY_POINTS];     /* force evaluations */
    double seconds[ANET_ACCURACY_POINTS]; /* CPU time */
    double wall[ANET_ACCURACY_POINTS];    /* wall-clock time */
    double order;                         /* anet_study_fit_order of err against dt; NAN for
                                             the adaptive method and until all points ran */
} anet_accuracy_curve;

/* What the study knows once its reference has run. */
typedef struct {
    int rows, cols;
    double force, t_end;
    int frozen;
    long ref_evals; /* the reference's cost */
    double ref_seconds;
    double lambda; /* lambda_max in the worst case at the start (anet_sim_lambda_worst) */
    long budget;
} anet_accuracy_info;

/* Callbacks, each returning ANET_OK or a failure that stops the study
 * (NULL: not called). */
typedef struct {
    void *ctx;
    int (*begin)(void *ctx, const anet_accuracy_info *info, anet_error *err);
    /* point k of curve c has run (its row is in the CSV) */
    int (*point)(void *ctx, const anet_accuracy_curve *c, int k, anet_error *err);
    /* every point has run, the orders are fitted; the charts come next */
    int (*end)(void *ctx, const anet_accuracy_curve *curves, int n, anet_error *err);
} anet_accuracy_observer;

/* Runs the study on scene. ANET_OK; ANET_ENUMERIC when the reference does
 * not reach T within the budget; a failure to build a run, to write the
 * CSV or to draw the charts; or an observer's failure; err set. */
int anet_accuracy_run(const anet_scene *scene, const anet_accuracy_desc *d,
                      const anet_accuracy_observer *obs, anet_error *err);

#endif
