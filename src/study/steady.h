/* The steady-state error of every method (anet accuracy --steady).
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
 * Writes DIR/steady.csv (a row per case), steady_runs.csv (a row per run)
 * and the chart steady_work_precision.{png,svg} with steady.gp.
 *
 * With forces: that comparison over several forces instead: the
 * reference, the mean-field model and the quasi-static minimum at each,
 * into agreement.csv, agreement_runs.csv and agreement.{png,svg}.
 */
#ifndef ANET_STUDY_STEADY_H
#define ANET_STUDY_STEADY_H

#include "core/stats.h"
#include "study/study.h"

/* The largest step of the cases: T and T0 are rounded to multiples of it,
 * so that every case's steps end on them; also the adaptive method's
 * interval (it steps within it as its tolerance needs). */
#define ANET_STEADY_GRID 0.2
/* The default T: the scene's first stage, at most this. */
#define ANET_STEADY_T_CAP     400.0
#define ANET_STEADY_MAX_SEEDS (ANET_STATS_T_MAX_DOF + 1)

typedef struct {
    int seeds;            /* seeds 1 .. seeds, 2 .. ANET_STEADY_MAX_SEEDS */
    double t_end;         /* T; 0: the scene's first stage, at most ANET_STEADY_T_CAP */
    double avg_from;      /* T0; < 0: 0.9 T */
    double force;         /* the methods' force; NAN: the protocol's first value */
    const double *forces; /* n_forces > 0: the agreement over these forces instead */
    int n_forces;
    long budget;        /* force evaluations per run; 0: ANET_STUDY_BUDGET */
    const char *outdir; /* the CSVs, the charts and the scripts go here (made if missing) */
} anet_steady_desc;

/* The kinds of case. */
enum {
    ANET_STEADY_REFERENCE,
    ANET_STEADY_STOCHASTIC,
    ANET_STEADY_MEAN_FIELD,
    ANET_STEADY_QUASI_STATIC
};

typedef struct {
    int kind; /* ANET_STEADY_* */
    const char *method;
    double dt, tol; /* tol > 0 for the adaptive method only */
} anet_steady_case_def;

/* A case's result over its runs. */
typedef struct {
    const anet_steady_case_def *def;
    int status; /* ANET_STUDY_DONE if every run was; else how the first failure ended */
    int n;      /* runs done */
    double rg[ANET_STEADY_MAX_SEEDS], first[ANET_STEADY_MAX_SEEDS], second[ANET_STEADY_MAX_SEEDS];
    long evals;
    double seconds;
    double mean, ci, diff, diff_ci; /* NAN where failed */
    double drift, drift_ci; /* the window's second half's average minus its first's, over the
                               runs: mean and 95 % half-width (NAN for one run, or failed) */
} anet_steady_case;

/* The case's name in a table ("heun 0.01", "adaptive tol 1e-04",
 * "mean-field (heun 0.01)", "quasi-static (relax)") into s. */
void anet_steady_case_label(const anet_steady_case_def *d, char *s, size_t n);

/* What the study runs, known before its first run. */
typedef struct {
    int rows, cols, seeds;
    double force; /* the methods' force (not with forces) */
    double t_end, avg_from;
    int agreement; /* 1: over the forces */
    const char *title;
} anet_steady_info;

/* Callbacks, each returning ANET_OK or a failure that stops the study
 * (NULL: not called). */
typedef struct {
    void *ctx;
    int (*begin)(void *ctx, const anet_steady_info *info, anet_error *err);
    /* the methods at one force: case c has run (ref: the reference, or
     * NULL when c is the reference) */
    int (*case_done)(void *ctx, const anet_steady_case *c, const anet_steady_case *ref,
                     anet_error *err);
    /* the methods at one force: every case has run (cases[0] the reference) */
    int (*end)(void *ctx, const anet_steady_case *cases, int n, anet_error *err);
    /* the agreement: force f has run */
    int (*force_done)(void *ctx, double f, const anet_steady_case *ref,
                      const anet_steady_case *mean_field, const anet_steady_case *quasi_static,
                      anet_error *err);
} anet_steady_observer;

/* Runs the study on scene. ANET_OK; ANET_EUSAGE for an empty averaging
 * window; ANET_ENUMERIC when the reference fails at the methods' force; a
 * failure to build a run, to write a CSV or to draw a chart; or an
 * observer's failure; err set. */
int anet_steady_run(const anet_scene *scene, const anet_steady_desc *d,
                    const anet_steady_observer *obs, anet_error *err);

/* Whether a case agrees with the reference: "yes" when |diff| is within
 * the reference's interval, "no", or "failed". */
const char *anet_steady_agrees(const anet_steady_case *c, const anet_steady_case *ref);

#endif
