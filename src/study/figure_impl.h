/* Inside anet figure: how a figure is defined (figures.c) and what its
 * drawing may use (figure.c). Not a public header. */
#ifndef ANET_STUDY_FIGURE_IMPL_H
#define ANET_STUDY_FIGURE_IMPL_H

#include <stdio.h>

#include "io/csv.h"
#include "io/table.h"
#include "study/charts.h"
#include "study/figure.h"

#define FIG_MAX_PARTS  12
#define FIG_MAX_SETS   12
#define FIG_MAX_AXES   4
#define FIG_MAX_CLAIMS 16

/* A sweep of one scene file. The quick version adds quick_sets after
 * sets, and replaces the axes and samples it gives. */
typedef struct {
    const char *name;  /* its folder under OUT/parts/ */
    const char *scene; /* its file, relative to scenes/ */
    const char *sets[FIG_MAX_SETS];
    const char *vary[FIG_MAX_AXES]; /* "KEY=VALUES"; none: the scene's sweep group */
    int zip;
    int samples; /* 0: the scene's */
    const char *quick_sets[FIG_MAX_SETS];
    const char *quick_vary[FIG_MAX_AXES]; /* none: vary */
    int quick_samples;                    /* 0: samples */
} fig_part;

typedef struct fig_ctx fig_ctx;

typedef struct {
    const char *id, *title;
    const fig_part *parts[FIG_MAX_PARTS];
    int (*draw)(fig_ctx *c, anet_error *err);
} fig_def;

struct fig_ctx {
    const anet_figure_desc *d;
    const fig_def *def;
    anet_figure_claim claims[FIG_MAX_CLAIMS];
    int n_claims;
};

/* The figures (figures.c). */
extern const fig_def anet_fig_defs[];
extern const int anet_fig_n_defs;

/* Part p's folder, OUT/parts/NAME. */
void fig_part_dir(const fig_ctx *c, const fig_part *p, char *buf, size_t n);

/* FILE of part p (its folder's, e.g. "ensemble.csv" or
 * "runs/p0000-s000/observables.csv") into t. ANET_OK or ANET_EIO naming it. */
int fig_read(const fig_ctx *c, const fig_part *p, const char *file, anet_table *t, anet_error *err);

/* Column name of t, or ANET_EINPUT naming file and the column. */
int fig_column(const anet_table *t, const char *file, const char *name, int *col, anet_error *err);

/* Opens OUT/<id><suffix> for writing (atomic). */
int fig_open(const fig_ctx *c, const char *suffix, anet_atomic *a, anet_error *err);

/* Draws charts names[0..n-1] of OUT/<base>.csv (charts.h) in OUT. */
int fig_charts(const fig_ctx *c, const char *base, const char *const *names, int n,
               anet_study_chart_fn body, const void *ctx, anet_error *err);

/* Records a claim: the study's value or range [lo, hi] against measured
 * +- ci95. The verdict: "quick" for a quick figure; "cannot tell" when
 * measured is NAN; "agrees" when the interval meets [lo, hi]; else
 * "disagrees" with the gap in the note. note (printf) says how it was
 * measured. */
void fig_claim(fig_ctx *c, const char *statement, const char *study, double lo, double hi,
               double measured, double ci95, const char *unit, const char *note, ...)
    __attribute__((format(printf, 9, 10)));

/* A claim that cannot be decided from what the figure measured: the note
 * says what would decide it. */
void fig_claim_open(fig_ctx *c, const char *statement, const char *study, double measured,
                    double ci95, const char *unit, const char *note, ...)
    __attribute__((format(printf, 7, 8)));

#endif
