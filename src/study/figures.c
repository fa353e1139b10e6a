/* The study's figures: their parts (which scenes, which keys) and how each
 * is drawn from its parts' tables, with the claims it checks
 * (figure_impl.h). docs/study.md lists them with their results. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_cdf.h>
#include <gsl/gsl_fit.h>

#include "core/stats.h"
#include "sim/lattice.h"
#include "sim/sim.h"
#include "study/figure_impl.h"

/* ---- the parts ------------------------------------------------------------------ */

/* The quick versions: a 12 x 12 sheet, 40 time units a force value
 * averaged from 30. */
#define QUICK_SHEET  "network.rows=12", "network.cols=12"
#define QUICK_TIME   "protocol.[*].time=40.0", "protocol.[*].average_from=30.0"
#define QUICK_FORCES "protocol.[0].force=0.1,1.0,3.0,6.0"

/* Fig. 3a's sweeps, one per pattern, as their scenes say (11 forces, 4
 * samples). */
#define STEADY_SWEEP(pat)                                                                          \
    static const fig_part sweep_##pat = {.name = "sweep_" #pat,                                    \
                                         .scene = "sweep_" #pat ".scene",                          \
                                         .quick_sets = {QUICK_SHEET, QUICK_TIME},                  \
                                         .quick_vary = {QUICK_FORCES},                             \
                                         .quick_samples = 2}
STEADY_SWEEP(core);
STEADY_SWEEP(periphery);
STEADY_SWEEP(uniform);
STEADY_SWEEP(patches);

static const fig_part patterns = {
    .name = "patterns", .scene = "study/patterns.scene", .quick_sets = {QUICK_SHEET}};

static const fig_part steady_pictures = {.name = "steady_pictures",
                                         .scene = "study/steady_pictures.scene",
                                         .quick_sets = {QUICK_SHEET, QUICK_TIME}};

/* Fig. 7: 30 samples of the core (stochasticity_core.scene) at two forces. */
static const fig_part stoch_f1 = {.name = "stochasticity_f1",
                                  .scene = "stochasticity_core.scene",
                                  .sets = {"activity.force=1.0"},
                                  .quick_sets = {QUICK_SHEET, QUICK_TIME},
                                  .quick_samples = 8};
static const fig_part stoch_f03 = {.name = "stochasticity_f0.3",
                                   .scene = "stochasticity_core.scene",
                                   .sets = {"activity.force=0.3"},
                                   .quick_sets = {QUICK_SHEET, QUICK_TIME},
                                   .quick_samples = 8};

/* Fig. 8: defects_core.scene (keep 1 .. 0.97, 30 samples, O from keep 1). */
static const fig_part defects = {.name = "defects",
                                 .scene = "defects_core.scene",
                                 .quick_sets = {QUICK_SHEET, QUICK_TIME},
                                 .quick_samples = 3};

/* Figs. 3b, 5b: Rg against phi at forces above 1 (core) and 2 (periphery),
 * fitted as a power law of (1 - phi); Fig. 4a: Rg against phi at f = 1
 * (core, periphery) and f = 0.65 (uniform). Fresh sheets at every point,
 * 4 samples (the sweep scenes' own). */
#define PHI_FIT   "activity.phi=0.1,0.2,0.3,0.4,0.5"
#define PHI_FINE  "activity.phi=0.1,0.15,0.2,0.25,0.3,0.35,0.4,0.45,0.5"
#define QUICK_PHI "activity.phi=0.1,0.3,0.5"
static const fig_part phi_core_high = {.name = "phi_core_high",
                                       .scene = "sweep_core.scene",
                                       .vary = {PHI_FIT, "protocol.[0].force=2.0,4.0,6.0"},
                                       .quick_sets = {QUICK_SHEET, QUICK_TIME},
                                       .quick_vary = {QUICK_PHI, "protocol.[0].force=2.0,6.0"},
                                       .quick_samples = 2};
static const fig_part phi_periphery_high = {.name = "phi_periphery_high",
                                            .scene = "sweep_periphery.scene",
                                            .vary = {PHI_FIT, "protocol.[0].force=3.0,4.0,6.0"},
                                            .quick_sets = {QUICK_SHEET, QUICK_TIME},
                                            .quick_vary = {QUICK_PHI, "protocol.[0].force=3.0,6.0"},
                                            .quick_samples = 2};
#define PHI_AT(var, pat, f)                                                                        \
    static const fig_part var = {.name = "phi_" #pat "_f" #f,                                      \
                                 .scene = "sweep_" #pat ".scene",                                  \
                                 .vary = {PHI_FINE, "protocol.[0].force=" #f},                     \
                                 .quick_sets = {QUICK_SHEET, QUICK_TIME},                          \
                                 .quick_vary = {QUICK_PHI, "protocol.[0].force=" #f},              \
                                 .quick_samples = 2}
PHI_AT(phi_core_f1, core, 1.0);
PHI_AT(phi_periphery_f1, periphery, 1.0);
PHI_AT(phi_uniform_f065, uniform, 0.65);

/* Fig. 3c: Rg(t) from the flat sheet at f = 1, the core and the uniform
 * pattern, 4 samples each (relaxation_*.scene at f = 1). The core settles
 * within the scene's 20000 time units (its relaxation time is about
 * 1250); the uniform sheet is still creeping then (Fig. 3a's runs: 1/e at
 * about 5000, Rg moving 1 to 4 % of its change over the last fifth), so
 * its runs are 10 times longer: 2e7 steps, a row every 10. */
#define RELAX(var, pat, ...)                                                                       \
    static const fig_part var = {.name = "relaxation_" #pat "_f1",                                 \
                                 .scene = "relaxation_" #pat ".scene",                             \
                                 .sets = {"activity.force=1.0", __VA_ARGS__},                      \
                                 .samples = 4,                                                     \
                                 .quick_sets = {QUICK_SHEET, QUICK_TIME},                          \
                                 .quick_samples = 2}
RELAX(relax_core, core, NULL);
RELAX(relax_uniform, uniform, "protocol.[0].time=200000.0", "protocol.[0].average_from=180000.0",
      "outputs.observables.every=10.0");

/* Fig. 6: hysteresis loops 0 -> f_max -> -f_max -> f_max by 0.1, the
 * study's 2e6 steps a value (hysteresis_core.scene, its pattern set);
 * the uniform pattern's loops to 0.8, 0.85, 0.9 run 1e7 steps at the
 * values near its critical force (hysteresis_uniform.scene). */
#define LOOP(fmax)                                                                                 \
    "protocol.[0].force.to=" #fmax, "protocol.[1].force.from=" #fmax,                              \
        "protocol.[1].force.to=-" #fmax, "protocol.[2].force.from=-" #fmax,                        \
        "protocol.[2].force.to=" #fmax
#define QUICK_LOOP QUICK_SHEET, "protocol.[*].time=20.0", "protocol.[*].average_from=15.0"
#define HYST(var, pat, fmax, tag)                                                                  \
    static const fig_part var = {.name = "hysteresis_" #pat "_" tag,                               \
                                 .scene = "hysteresis_core.scene",                                 \
                                 .sets = {"activity.pattern=\"" #pat "\"", LOOP(fmax)},            \
                                 .quick_sets = {QUICK_LOOP}}
HYST(hyst_core_12, core, 1.2, "1.2");
HYST(hyst_core_05, core, 0.5, "0.5");
HYST(hyst_periphery_12, periphery, 1.2, "1.2");
HYST(hyst_periphery_05, periphery, 0.5, "0.5");
HYST(hyst_patches_12, patches, 1.2, "1.2");
HYST(hyst_patches_05, patches, 0.5, "0.5");
#define UHYST(var, tag)                                                                            \
    static const fig_part var = {.name = "hysteresis_uniform_" tag,                                \
                                 .scene = "study/hysteresis_uniform_" tag ".scene",                \
                                 .quick_sets = {QUICK_LOOP}}
UHYST(hyst_uniform_08, "0.8");
UHYST(hyst_uniform_085, "0.85");
UHYST(hyst_uniform_09, "0.9");

/* Fig. 9: switching at tau = 3 (switching_tau3.scene), every switch of
 * its first 50 active links recorded. */
static const fig_part switching = {.name = "switching_tau3",
                                   .scene = "switching_tau3.scene",
                                   .sets = {"outputs.switches.links=50"},
                                   .quick_sets = {QUICK_SHEET, "protocol.[0].time=400.0",
                                                  "protocol.[0].average_from=360.0",
                                                  "outputs.switches.links=0"}};

/* The movies, as their scenes say. */
static const fig_part mov1 = {.name = "mov1",
                              .scene = "mov1_active_core.scene",
                              .quick_sets = {QUICK_SHEET, "protocol.[0].time=40.0"}};
static const fig_part mov2 = {.name = "mov2",
                              .scene = "mov2_active_periphery.scene",
                              .quick_sets = {QUICK_SHEET, "protocol.[0].time=40.0"}};

/* ---- reading the parts ---------------------------------------------------------- */

#define MAX_ROWS 128

/* A sweep's ensemble.csv: x (a column's value) and, for each asked
 * column C, C_mean and C_ci95, per row. */
typedef struct {
    int n;
    double x[MAX_ROWS], samples[MAX_ROWS];
    double v[4][MAX_ROWS], ci[4][MAX_ROWS];
} curve;

static int curve_read(const fig_ctx *c, const fig_part *p, const char *xcol,
                      const char *const *cols, int n_cols, curve *cv, anet_error *err)
{
    anet_table t;
    int rc = fig_read(c, p, "ensemble.csv", &t, err);
    if (rc != ANET_OK)
        return rc;
    memset(cv, 0, sizeof *cv);
    int cx = 0, cs = 0, cm[4] = {0}, cc[4] = {0};
    rc = fig_column(&t, "ensemble.csv", xcol, &cx, err);
    if (rc == ANET_OK)
        rc = fig_column(&t, "ensemble.csv", "samples", &cs, err);
    for (int k = 0; rc == ANET_OK && k < n_cols; k++) {
        char m[80], h[80];
        snprintf(m, sizeof m, "%s_mean", cols[k]);
        snprintf(h, sizeof h, "%s_ci95", cols[k]);
        if ((rc = fig_column(&t, "ensemble.csv", m, &cm[k], err)) == ANET_OK)
            rc = fig_column(&t, "ensemble.csv", h, &cc[k], err);
    }
    if (rc == ANET_OK && t.n_rows > MAX_ROWS)
        rc = anet_error_set(err, ANET_EINPUT,
                            "%s/parts/%s/ensemble.csv: %d rows; a figure draws at most %d",
                            c->d->outdir, p->name, t.n_rows, MAX_ROWS);
    for (int r = 0; rc == ANET_OK && r < t.n_rows; r++, cv->n++) {
        cv->x[cv->n] = anet_table_get(&t, r, cx);
        cv->samples[cv->n] = anet_table_get(&t, r, cs);
        for (int k = 0; k < n_cols; k++) {
            cv->v[k][cv->n] = anet_table_get(&t, r, cm[k]);
            cv->ci[k][cv->n] = anet_table_get(&t, r, cc[k]);
        }
    }
    if (rc == ANET_OK && cv->n == 0)
        rc = anet_error_set(err, ANET_EINPUT, "%s/parts/%s/ensemble.csv: no rows", c->d->outdir,
                            p->name);
    anet_table_free(&t);
    return rc;
}

/* The row of cv at x (to 1e-9), or -1. */
static int curve_at(const curve *cv, double x)
{
    for (int i = 0; i < cv->n; i++)
        if (fabs(cv->x[i] - x) < 1e-9)
            return i;
    return -1;
}

/* One state of a run, its last time: nodes and links. */
typedef struct {
    int n_nodes, n_links;
    double *x, *y, *sigma;
    int *i, *j, *active_node;
    int *a, *b, *active, *on;
    double t;
} state;

static void state_free(state *s)
{
    free(s->x);
    free(s->y);
    free(s->sigma);
    free(s->i);
    free(s->j);
    free(s->active_node);
    free(s->a);
    free(s->b);
    free(s->active);
    free(s->on);
    memset(s, 0, sizeof *s);
}

/* The last state run RUN of part p wrote (its state.csv and
 * state_links.csv); with links = 0 the nodes only. */
static int state_read(const fig_ctx *c, const fig_part *p, const char *run, int links, state *s,
                      anet_error *err)
{
    memset(s, 0, sizeof *s);
    char file[300];
    anet_table t;
    snprintf(file, sizeof file, "runs/%s/state.csv", run);
    int rc = fig_read(c, p, file, &t, err);
    if (rc != ANET_OK)
        return rc;
    const char *names[] = {"t", "i", "j", "x", "y", "sigma_mean", "active"};
    int col[7];
    for (int k = 0; k < 7 && rc == ANET_OK; k++)
        rc = fig_column(&t, file, names[k], &col[k], err);
    const double t_last = anet_table_get(&t, t.n_rows - 1, col[0]);
    int first = t.n_rows;
    while (first > 0 && anet_table_get(&t, first - 1, col[0]) == t_last)
        first--;
    const int n = t.n_rows - first;
    s->t = t_last;
    s->x = calloc((size_t)n + 1, sizeof *s->x);
    s->y = calloc((size_t)n + 1, sizeof *s->y);
    s->sigma = calloc((size_t)n + 1, sizeof *s->sigma);
    s->i = calloc((size_t)n + 1, sizeof *s->i);
    s->j = calloc((size_t)n + 1, sizeof *s->j);
    s->active_node = calloc((size_t)n + 1, sizeof *s->active_node);
    if (rc == ANET_OK && (!s->x || !s->y || !s->sigma || !s->i || !s->j || !s->active_node))
        rc = anet_error_set(err, ANET_ENOMEM, "out of memory");
    for (int r = first; rc == ANET_OK && r < t.n_rows; r++, s->n_nodes++) {
        s->i[s->n_nodes] = (int)anet_table_get(&t, r, col[1]);
        s->j[s->n_nodes] = (int)anet_table_get(&t, r, col[2]);
        s->x[s->n_nodes] = anet_table_get(&t, r, col[3]);
        s->y[s->n_nodes] = anet_table_get(&t, r, col[4]);
        s->sigma[s->n_nodes] = anet_table_get(&t, r, col[5]);
        s->active_node[s->n_nodes] = (int)anet_table_get(&t, r, col[6]);
    }
    anet_table_free(&t);
    if (rc != ANET_OK || !links) {
        if (rc != ANET_OK)
            state_free(s);
        return rc;
    }
    snprintf(file, sizeof file, "runs/%s/state_links.csv", run);
    if ((rc = fig_read(c, p, file, &t, err)) != ANET_OK) {
        state_free(s);
        return rc;
    }
    const char *lnames[] = {"t", "a", "b", "active", "on"};
    int lc[5];
    for (int k = 0; k < 5 && rc == ANET_OK; k++)
        rc = fig_column(&t, file, lnames[k], &lc[k], err);
    first = t.n_rows;
    while (first > 0 && anet_table_get(&t, first - 1, lc[0]) == t_last)
        first--;
    const int m = t.n_rows - first;
    s->a = calloc((size_t)m + 1, sizeof *s->a);
    s->b = calloc((size_t)m + 1, sizeof *s->b);
    s->active = calloc((size_t)m + 1, sizeof *s->active);
    s->on = calloc((size_t)m + 1, sizeof *s->on);
    if (rc == ANET_OK && (!s->a || !s->b || !s->active || !s->on))
        rc = anet_error_set(err, ANET_ENOMEM, "out of memory");
    for (int r = first; rc == ANET_OK && r < t.n_rows; r++, s->n_links++) {
        s->a[s->n_links] = (int)anet_table_get(&t, r, lc[1]);
        s->b[s->n_links] = (int)anet_table_get(&t, r, lc[2]);
        s->active[s->n_links] = (int)anet_table_get(&t, r, lc[3]);
        s->on[s->n_links] = (int)anet_table_get(&t, r, lc[4]);
        if (s->a[s->n_links] < 0 || s->a[s->n_links] >= s->n_nodes || s->b[s->n_links] < 0 ||
            s->b[s->n_links] >= s->n_nodes)
            rc = anet_error_set(err, ANET_EINPUT, "%s: row %d: a link to no node", file, r + 2);
    }
    anet_table_free(&t);
    if (rc != ANET_OK)
        state_free(s);
    return rc;
}

/* The links of s as rows "label,x1,y1,x2,y2,kind" (kind 0 passive, 1
 * active ON, 2 active OFF) into f: a block of the figure's CSV. */
static void segments(FILE *f, const char *label, const state *s)
{
    for (int k = 0; k < s->n_links; k++) {
        const int kind = s->active[k] ? (s->on[k] ? 1 : 2) : 0;
        fprintf(f, "%s,%.6g,%.6g,%.6g,%.6g,%d\n", label, s->x[s->a[k]], s->y[s->a[k]],
                s->x[s->b[k]], s->y[s->b[k]], kind);
    }
}

/* The gnuplot lines that draw the segments of block `block` of data:
 * passive blue, active ON red, OFF pale red (the renderer's colours). */
static void plot_segments(FILE *f, const char *data, int block, const char *title)
{
    fprintf(f,
            "set size ratio -1\nset xlabel 'x (b)'\nset ylabel 'y (b)'\nset title \"%s\"\n"
            "unset key\n"
            "plot '%s' index %d using 2:3:($4-$2):($5-$3):($6==0?0x1f59d9:$6==1?0xd91a1a:0xf2a6a6) "
            "with vectors nohead lw 1 lc rgb variable\n",
            title, data, block);
}

/* The blank lines between blocks of a figure's CSV (gnuplot's index). */
static void next_block(FILE *f)
{
    fputs("\n\n", f);
}

/* The chart settings every figure shares. The CSV's first line, its
 * header, has no number in the columns plotted, so gnuplot skips it as
 * it does any invalid point ("set datafile columnheaders" would take the
 * first line of every block instead). */
static void csv_chart(FILE *f)
{
    fputs("set datafile missing 'nan'\n", f);
}

/* ---- Fig. 1: the patterns ------------------------------------------------------- */

static const char *const pattern_names[] = {"uniform", "core", "periphery", "patches"};

typedef struct {
    char titles[4][160];
} fig1_ctx;

static void fig1_chart(FILE *f, int chart, const void *vctx)
{
    (void)chart;
    const fig1_ctx *x = vctx;
    csv_chart(f);
    fputs("set terminal pngcairo size 1400,1300 font 'DejaVu Sans,11'\n", f);
    fputs("set multiplot layout 2,2 title 'Fig. 1: active links (red) and passive links (blue) "
          "on the flat sheet'\n",
          f);
    for (int k = 0; k < 4; k++)
        plot_segments(f, "1.csv", k, x->titles[k]);
    fputs("unset multiplot\n", f);
}

static int draw_fig1(fig_ctx *c, anet_error *err)
{
    static const double study_phi[4] = {0.2, 0.202, 0.195, 0.2};
    anet_atomic a;
    int rc = fig_open(c, ".csv", &a, err);
    if (rc != ANET_OK)
        return rc;
    fig1_ctx x;
    double phi[4];
    fputs("pattern,x1,y1,x2,y2,kind\n", a.f);
    for (int k = 0; k < 4 && rc == ANET_OK; k++) {
        char run[32];
        snprintf(run, sizeof run, "p%04d-s000", k);
        state s;
        if ((rc = state_read(c, &patterns, run, 1, &s, err)) != ANET_OK)
            break;
        int act = 0;
        for (int l = 0; l < s.n_links; l++)
            act += s.active[l] != 0;
        phi[k] = (double)act / s.n_links;
        snprintf(x.titles[k], sizeof x.titles[k], "%s: %d of %d links active, phi = %.4f",
                 pattern_names[k], act, s.n_links, phi[k]);
        if (k > 0)
            next_block(a.f);
        segments(a.f, pattern_names[k], &s);
        state_free(&s);
    }
    if (rc != ANET_OK) {
        anet_atomic_abort(&a);
        return rc;
    }
    if ((rc = anet_atomic_commit(&a, err)) != ANET_OK)
        return rc;
    static const char *const names[] = {"1"};
    if ((rc = fig_charts(c, "1", names, 1, fig1_chart, &x, err)) != ANET_OK)
        return rc;
    /* the realised phi: the nearest the pattern's discrete sizes allow */
    for (int k = 1; k < 4; k++) {
        char st[80];
        snprintf(st, sizeof st, "the %s pattern's phi", pattern_names[k]);
        fig_claim(c, st,
                  k == 1   ? "0.202"
                  : k == 2 ? "0.195"
                           : "about 0.2",
                  study_phi[k] - 0.005, study_phi[k] + 0.005, phi[k], 0.0, "",
                  "active links / links on the sheet; the pattern's size is discrete, "
                  "so 0.005 either side is counted as the same");
    }
    return ANET_OK;
}

/* ---- Fig. 3a, 3d, 5a: steady Rg against f --------------------------------------- */

static const fig_part *const steady_parts[4] = {&sweep_uniform, &sweep_core, &sweep_periphery,
                                                &sweep_patches};

typedef struct {
    const char *title, *ylabel, *data;
    int blocks;
    const char *names[4];
    int cols[2];  /* y and its interval: columns of the CSV */
    int n_series; /* per block: 1, or 2 (Rg_a and Rg_p) */
    int log_x;
} curve_chart;

static void curves_chart(FILE *f, int chart, const void *vctx)
{
    (void)chart;
    const curve_chart *x = vctx;
    csv_chart(f);
    fprintf(f,
            "set title \"%s\"\nset xlabel 'f (K b)'\nset ylabel \"%s\"\n"
            "set offsets graph 0.02, graph 0.02, graph 0.05, graph 0.05\n",
            x->title, x->ylabel);
    if (x->log_x)
        fputs("set logscale x\n", f);
    fputs("plot ", f);
    for (int b = 0; b < x->blocks; b++)
        for (int s = 0; s < x->n_series; s++)
            fprintf(f, "%s'%s' index %d using 2:%d:%d with yerrorlines lw 2 pt %d title \"%s%s\"",
                    b + s > 0 ? ", " : "", x->data, b, x->cols[0] + 2 * s, x->cols[1] + 2 * s,
                    5 + 2 * s, x->names[b],
                    x->n_series == 1 ? ""
                    : s == 0         ? ": R_g^a (active nodes)"
                                     : ": R_g^p (passive)");
    fputs("\n", f);
}

/* The force where curve y falls halfway from its first to its last value
 * (linear between the forces run); NAN if it never does. */
static double halfway_force(const curve *cv, int k)
{
    const double half = 0.5 * (cv->v[k][0] + cv->v[k][cv->n - 1]);
    for (int i = 1; i < cv->n; i++)
        if (cv->v[k][i] <= half && cv->v[k][i - 1] > half)
            return cv->x[i - 1] + (cv->x[i] - cv->x[i - 1]) * (cv->v[k][i - 1] - half) /
                                      (cv->v[k][i - 1] - cv->v[k][i]);
    return NAN;
}

/* Where the periphery's Rg falls below the core's (linear between the
 * forces run), with d = periphery - core shifted by -h and +h (h the two
 * intervals combined) for the interval; NAN if it does not. */
static double crossing(const curve *core, const curve *peri, double shift)
{
    double prev = NAN, fprev = NAN;
    for (int i = 0; i < core->n; i++) {
        const int j = curve_at(peri, core->x[i]);
        if (j < 0)
            continue;
        const double h = hypot(core->ci[0][i], peri->ci[0][j]);
        const double d = peri->v[0][j] - core->v[0][i] + shift * h;
        if (isfinite(prev) && prev > 0 && d <= 0)
            return fprev + (core->x[i] - fprev) * prev / (prev - d);
        prev = d;
        fprev = core->x[i];
    }
    return NAN;
}

static int draw_steady(fig_ctx *c, int which, anet_error *err)
{
    static const char *const cols[] = {"rg_mean", "rg_a_mean", "rg_p_mean"};
    static curve cv[4];
    int rc = ANET_OK;
    for (int k = 0; k < 4 && rc == ANET_OK; k++)
        rc = curve_read(c, steady_parts[k], "force_mean", cols, 3, &cv[k], err);
    if (rc != ANET_OK)
        return rc;
    anet_atomic a;
    if ((rc = fig_open(c, ".csv", &a, err)) != ANET_OK)
        return rc;
    curve_chart x = {.data = which == 0 ? "3a.csv" : which == 1 ? "3d.csv" : "5a.csv"};
    if (which == 0) {
        fputs("pattern,f,samples,rg,rg_ci95,rg_a,rg_a_ci95,rg_p,rg_p_ci95\n", a.f);
        for (int k = 0; k < 4; k++) {
            if (k > 0)
                next_block(a.f);
            for (int i = 0; i < cv[k].n; i++)
                fprintf(a.f, "%s,%g,%g,%.6g,%.3g,%.6g,%.3g,%.6g,%.3g\n", pattern_names[k],
                        cv[k].x[i], cv[k].samples[i], cv[k].v[0][i], cv[k].ci[0][i], cv[k].v[1][i],
                        cv[k].ci[1][i], cv[k].v[2][i], cv[k].ci[2][i]);
            x.names[k] = pattern_names[k];
        }
        x.title = "Fig. 3a: steady R_g against the dipole force (mean over samples, 95% interval)";
        x.ylabel = "R_g (b)";
        x.blocks = 4;
        x.cols[0] = 4;
        x.cols[1] = 5;
        x.n_series = 1;
    } else {
        /* Rg_a and Rg_p over their values at the smallest force */
        const curve *v = &cv[which == 1 ? 1 : 2];
        fputs("pattern,f,samples,rg_a_rel,rg_a_rel_ci95,rg_p_rel,rg_p_rel_ci95\n", a.f);
        for (int i = 0; i < v->n; i++) {
            double r[2], h[2];
            for (int s = 0; s < 2; s++) {
                const double y = v->v[1 + s][i], y0 = v->v[1 + s][0];
                r[s] = y / y0;
                h[s] = i == 0 ? 0.0 : r[s] * hypot(v->ci[1 + s][i] / y, v->ci[1 + s][0] / y0);
            }
            fprintf(a.f, "%s,%g,%g,%.6g,%.3g,%.6g,%.3g\n", pattern_names[which == 1 ? 1 : 2],
                    v->x[i], v->samples[i], r[0], h[0], r[1], h[1]);
        }
        x.title = which == 1 ? "Fig. 3d: the active core, R_g^a and R_g^p over their values at "
                               "f = 0.1 (95% interval)"
                             : "Fig. 5a: the active periphery, R_g^a and R_g^p over their values "
                               "at f = 0.1 (95% interval)";
        x.ylabel = "R_g / R_g(f = 0.1)";
        x.blocks = 1;
        x.names[0] = which == 1 ? "core" : "periphery";
        x.cols[0] = 4;
        x.cols[1] = 5;
        x.n_series = 2;
    }
    if ((rc = anet_atomic_commit(&a, err)) != ANET_OK)
        return rc;
    const char *names[1] = {which == 0 ? "3a" : which == 1 ? "3d" : "5a"};
    if ((rc = fig_charts(c, names[0], names, 1, curves_chart, &x, err)) != ANET_OK)
        return rc;
    if (which != 0)
        return ANET_OK;
    /* the claims of Fig. 3a */
    const curve *core = &cv[1], *peri = &cv[2], *uni = &cv[0];
    const int i6 = curve_at(core, 6.0), i3 = curve_at(core, 3.0);
    fig_claim(c, "the active core's Rg stays near 9 b up to f = 6", "Rg ~ 9 b", 8.1, 9.9,
              i6 >= 0 ? core->v[0][i6] : NAN, i6 >= 0 ? core->ci[0][i6] : NAN, "b",
              "Rg at f = 6, mean of %g samples; 'near' read as within 10 %%",
              i6 >= 0 ? core->samples[i6] : 0.0);
    fig_claim(c, "the active core's Rg near 9 b at f = 3", "Rg ~ 9 b", 8.1, 9.9,
              i3 >= 0 ? core->v[0][i3] : NAN, i3 >= 0 ? core->ci[0][i3] : NAN, "b",
              "Rg at f = 3, mean of %g samples; within 10 %%", i3 >= 0 ? core->samples[i3] : 0.0);
    const double fx = crossing(core, peri, 0.0), lo = crossing(core, peri, -1.0),
                 hi = crossing(core, peri, 1.0);
    double h = NAN;
    if (isfinite(lo) && isfinite(hi))
        h = 0.5 * fabs(hi - lo);
    fig_claim(c, "the core and periphery curves cross near f = 3", "f ~ 3 K b", 2.5, 3.5, fx, h,
              "K b",
              "where Rg(periphery) - Rg(core) changes sign, linear between the forces run; the "
              "interval from the difference shifted by its 95 %% interval either way (%.3g to "
              "%.3g)",
              lo, hi);
    const double fc = halfway_force(uni, 0);
    int below = 0;
    while (below + 1 < uni->n && uni->x[below + 1] < fc)
        below++;
    const double res = below + 1 < uni->n ? 0.5 * (uni->x[below + 1] - uni->x[below]) : NAN;
    fig_claim(c, "the uniform sheet collapses at a critical force f_c ~ 0.9", "f_c ~ 0.9 K b", 0.8,
              1.0, fc, res, "K b",
              "the force where Rg has fallen half way from f = 0.1 to f = 6, linear between the "
              "forces run; the interval is half the grid's step there (Fig. 6's uniform loops "
              "resolve it to 0.05)");
    return ANET_OK;
}

static int draw_3a(fig_ctx *c, anet_error *err)
{
    return draw_steady(c, 0, err);
}

static int draw_3d(fig_ctx *c, anet_error *err)
{
    return draw_steady(c, 1, err);
}

static int draw_5a(fig_ctx *c, anet_error *err)
{
    return draw_steady(c, 2, err);
}

/* ---- Figs. 4b, 5c (snapshots) and 4c, 4d, 5d (heat maps) ------------------------ */

typedef struct {
    const char *data;
    char title[200];
    double range;
    char range_what[120];
    int rows, cols;
} picture_ctx;

static int by_value(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static void snapshot_chart(FILE *f, int chart, const void *vctx)
{
    (void)chart;
    const picture_ctx *x = vctx;
    csv_chart(f);
    fputs("set terminal pngcairo size 1000,1000 font 'DejaVu Sans,11'\n", f);
    plot_segments(f, x->data, 0, x->title);
}

/* Moreland's coolwarm, its end points and centre (docs/rendering.md). */
static void heat_chart(FILE *f, int chart, const void *vctx)
{
    (void)chart;
    const picture_ctx *x = vctx;
    csv_chart(f);
    fprintf(f,
            "set terminal pngcairo size 1000,900 font 'DejaVu Sans,11'\n"
            "set title \"%s\"\nset xlabel 'i (lattice column)'\nset ylabel 'j (lattice row)'\n"
            "set size ratio -1\nunset key\nunset grid\n"
            "set palette defined (0 '#3b4cc0', 0.5 '#dddddd', 1 '#b40426')\n"
            "set cbrange [%g:%g]\nset cblabel \"{/Symbol s}_{mean} (K b^2): blue compressed, "
            "red stretched; the scale is %s\"\n"
            "set xrange [-0.5:%g]\nset yrange [-0.5:%g]\n"
            "plot '%s' using 1:2:3 with image\n",
            x->title, -x->range, x->range, x->range_what, x->cols - 0.5, x->rows - 0.5, x->data);
}

/* Picture `kind` (0 snapshot, 1 heat map) of point `point` of the steady
 * pictures. */
static int draw_picture(fig_ctx *c, int point, int kind, const char *what, anet_error *err)
{
    char run[32];
    snprintf(run, sizeof run, "p%04d-s000", point);
    state s;
    int rc = state_read(c, &steady_pictures, run, kind == 0, &s, err);
    if (rc != ANET_OK)
        return rc;
    anet_atomic a;
    picture_ctx x = {.range = 0.0};
    char data[40];
    snprintf(data, sizeof data, "%s.csv", c->def->id);
    x.data = data;
    if ((rc = fig_open(c, ".csv", &a, err)) != ANET_OK) {
        state_free(&s);
        return rc;
    }
    double rg2 = 0.0, cx = 0.0, cy = 0.0;
    for (int k = 0; k < s.n_nodes; k++) {
        cx += s.x[k] / s.n_nodes;
        cy += s.y[k] / s.n_nodes;
    }
    for (int k = 0; k < s.n_nodes; k++)
        rg2 += ((s.x[k] - cx) * (s.x[k] - cx) + (s.y[k] - cy) * (s.y[k] - cy)) / s.n_nodes;
    if (kind == 0) {
        fputs("picture,x1,y1,x2,y2,kind\n", a.f);
        segments(a.f, c->def->id, &s);
    } else {
        /* the colours span the 98th percentile of |sigma_mean|: a few nodes
         * at the folds' tips carry several times the rest's stress, and the
         * largest would leave every other node pale; those beyond it take
         * the end colours (the CSV has every value) */
        double *mag = malloc((size_t)s.n_nodes * sizeof *mag);
        if (mag == NULL) {
            anet_atomic_abort(&a);
            state_free(&s);
            return anet_error_set(err, ANET_ENOMEM, "out of memory");
        }
        fputs("i,j,sigma_mean\n", a.f);
        double top = 0.0;
        for (int k = 0; k < s.n_nodes; k++) {
            fprintf(a.f, "%d,%d,%.6g\n", s.i[k], s.j[k], s.sigma[k]);
            mag[k] = fabs(s.sigma[k]);
            top = fmax(top, mag[k]);
            x.cols = s.i[k] + 1 > x.cols ? s.i[k] + 1 : x.cols;
            x.rows = s.j[k] + 1 > x.rows ? s.j[k] + 1 : x.rows;
        }
        qsort(mag, (size_t)s.n_nodes, sizeof *mag, by_value);
        x.range = mag[(int)floor(0.98 * (s.n_nodes - 1))];
        free(mag);
        snprintf(x.range_what, sizeof x.range_what,
                 "the 98th percentile of |{/Symbol s}_{mean}|, %.3g (largest %.3g)", x.range, top);
    }
    snprintf(x.title, sizeof x.title, "Fig. %s: %s at t = %g (Rg = %.3f b)", c->def->id, what, s.t,
             sqrt(rg2));
    state_free(&s);
    if ((rc = anet_atomic_commit(&a, err)) != ANET_OK)
        return rc;
    if (x.range == 0.0)
        x.range = 1.0;
    const char *names[1] = {c->def->id};
    return fig_charts(c, c->def->id, names, 1, kind == 0 ? snapshot_chart : heat_chart, &x, err);
}

static int draw_4b(fig_ctx *c, anet_error *err)
{
    return draw_picture(c, 0, 0, "the active core folded at f = 3 K b", err);
}

static int draw_5c(fig_ctx *c, anet_error *err)
{
    return draw_picture(c, 1, 0, "the active periphery folded at f = 3 K b", err);
}

static int draw_4c(fig_ctx *c, anet_error *err)
{
    return draw_picture(c, 0, 1, "{/Symbol s}_{mean} of the active core at f = 3 K b", err);
}

static int draw_4d(fig_ctx *c, anet_error *err)
{
    return draw_picture(c, 2, 1, "{/Symbol s}_{mean} of the uniform sheet at f = 0.8 K b", err);
}

static int draw_5d(fig_ctx *c, anet_error *err)
{
    return draw_picture(c, 1, 1, "{/Symbol s}_{mean} of the active periphery at f = 3 K b", err);
}

/* ---- Fig. 7: temporal stochasticity --------------------------------------------- */

typedef struct {
    char title[2][200];
    int n_rg;
    double o[2], o_ci[2];
} fig7_ctx;

static void fig7_chart(FILE *f, int chart, const void *vctx)
{
    (void)chart;
    const fig7_ctx *x = vctx;
    csv_chart(f);
    fputs("set terminal pngcairo size 1500,1000 font 'DejaVu Sans,11'\n"
          "set multiplot layout 2,3 title 'Fig. 7: 30 samples of the active core, different "
          "switching seeds'\n",
          f);
    for (int k = 0; k < 2; k++) {
        /* the mean shape (grey) with sample 0 over it */
        fprintf(f,
                "set size ratio -1\nset xlabel 'x (b)'\nset ylabel 'y (b)'\nunset key\n"
                "set title \"%s\"\n"
                "plot '7_shapes.csv' index %d using 2:3:($4-$2):($5-$3) with vectors nohead lw 3 "
                "lc rgb '#b0b0b0', "
                "'7_shapes.csv' index %d using 2:3:($4-$2):($5-$3):($6==0?0x1f59d9:0xd91a1a) with "
                "vectors nohead lw 1 lc rgb variable\n",
                x->title[k], 2 * k, 2 * k + 1);
        fprintf(f,
                "set size noratio\nset xlabel 't (gamma/K)'\nset ylabel 'R_g (b)'\n"
                "set title 'R_g(t) of %d samples'\nplot for [s=0:%d] '7_rg.csv' index %d*%d+s "
                "using 2:3 with lines lw 1 notitle\n",
                x->n_rg, x->n_rg - 1, k, x->n_rg);
        fprintf(f,
                "set xlabel 'sample'\nset ylabel 'O (b)'\nset title \"O of each sample from the "
                "mean shape: %.3g +- %.2g b\"\nplot '7.csv' index %d using 2:3 with points pt 7 "
                "notitle\n",
                x->o[k], x->o_ci[k], k);
    }
    fputs("unset multiplot\n", f);
}

/* The mean shape of part p (shapes/p0000.csv) as segments, with the links
 * of sample 0. */
static int mean_segments(const fig_ctx *c, const fig_part *p, const state *one, FILE *f,
                         const char *label, anet_error *err)
{
    anet_table t;
    int rc = fig_read(c, p, "shapes/p0000.csv", &t, err);
    if (rc != ANET_OK)
        return rc;
    int cx, cy;
    if ((rc = fig_column(&t, "shapes/p0000.csv", "x", &cx, err)) == ANET_OK)
        rc = fig_column(&t, "shapes/p0000.csv", "y", &cy, err);
    if (rc == ANET_OK && t.n_rows != one->n_nodes)
        rc = anet_error_set(err, ANET_EINPUT, "%s/parts/%s/shapes/p0000.csv: %d nodes, not %d",
                            c->d->outdir, p->name, t.n_rows, one->n_nodes);
    for (int k = 0; rc == ANET_OK && k < one->n_links; k++) {
        const int a = one->a[k], b = one->b[k];
        fprintf(f, "%s,%.6g,%.6g,%.6g,%.6g,%d\n", label, anet_table_get(&t, a, cx),
                anet_table_get(&t, a, cy), anet_table_get(&t, b, cx), anet_table_get(&t, b, cy),
                one->active[k]);
    }
    anet_table_free(&t);
    return rc;
}

static int draw_7(fig_ctx *c, anet_error *err)
{
    const fig_part *parts[2] = {&stoch_f1, &stoch_f03};
    const double force[2] = {1.0, 0.3};
    fig7_ctx x = {.n_rg = 8};
    anet_atomic o, sh, rg;
    int rc = fig_open(c, ".csv", &o, err);
    if (rc != ANET_OK)
        return rc;
    int open_sh = 0, open_rg = 0;
    if ((rc = fig_open(c, "_shapes.csv", &sh, err)) == ANET_OK)
        open_sh = 1;
    if (rc == ANET_OK && (rc = fig_open(c, "_rg.csv", &rg, err)) == ANET_OK)
        open_rg = 1;
    if (rc == ANET_OK) {
        fputs("f,sample,o\n", o.f);
        fputs("shape,x1,y1,x2,y2,kind\n", sh.f);
        fputs("f,t,rg,sample\n", rg.f);
    }
    double o_mean[2] = {NAN, NAN}, o_ci[2] = {NAN, NAN};
    int n_samples[2] = {0, 0};
    for (int k = 0; k < 2 && rc == ANET_OK; k++) {
        /* O per sample */
        anet_table t;
        if ((rc = fig_read(c, parts[k], "shape.csv", &t, err)) != ANET_OK)
            break;
        int co, cs;
        if ((rc = fig_column(&t, "shape.csv", "o", &co, err)) == ANET_OK)
            rc = fig_column(&t, "shape.csv", "sample", &cs, err);
        double *v = calloc((size_t)t.n_rows + 1, sizeof *v);
        if (rc == ANET_OK && v == NULL)
            rc = anet_error_set(err, ANET_ENOMEM, "out of memory");
        if (k > 0 && rc == ANET_OK)
            next_block(o.f);
        for (int r = 0; rc == ANET_OK && r < t.n_rows; r++) {
            v[r] = anet_table_get(&t, r, co);
            fprintf(o.f, "%g,%g,%.6g\n", force[k], anet_table_get(&t, r, cs), v[r]);
        }
        n_samples[k] = t.n_rows;
        if (rc == ANET_OK)
            anet_stats_ci95(v, t.n_rows, &o_mean[k], &o_ci[k]);
        free(v);
        anet_table_free(&t);
        /* the mean shape and sample 0 */
        state one;
        if (rc != ANET_OK || (rc = state_read(c, parts[k], "p0000-s000", 1, &one, err)) != ANET_OK)
            break;
        if (k > 0)
            next_block(sh.f);
        rc = mean_segments(c, parts[k], &one, sh.f, "mean", err);
        next_block(sh.f);
        segments(sh.f, "sample 0", &one);
        state_free(&one);
        x.o[k] = o_mean[k];
        x.o_ci[k] = o_ci[k];
        snprintf(x.title[k], sizeof x.title[k], "f = %g K b: mean shape (grey), sample 0 over it",
                 force[k]);
        /* Rg(t) of 8 samples */
        for (int s = 0; s < x.n_rg && rc == ANET_OK; s++) {
            char file[64];
            snprintf(file, sizeof file, "runs/p0000-s%03d/observables.csv", s);
            anet_table ob;
            if ((rc = fig_read(c, parts[k], file, &ob, err)) != ANET_OK)
                break;
            int ct, cr;
            if ((rc = fig_column(&ob, file, "t", &ct, err)) == ANET_OK)
                rc = fig_column(&ob, file, "rg", &cr, err);
            if (k + s > 0)
                next_block(rg.f);
            for (int r = 0; rc == ANET_OK && r < ob.n_rows; r++)
                fprintf(rg.f, "%g,%g,%.6g,%d\n", force[k], anet_table_get(&ob, r, ct),
                        anet_table_get(&ob, r, cr), s);
            anet_table_free(&ob);
        }
    }
    int rc2 = ANET_OK;
    if (rc == ANET_OK) {
        rc = anet_atomic_commit(&o, err);
        rc2 = anet_atomic_commit(&sh, err);
        rc = rc != ANET_OK ? rc : rc2;
        rc2 = anet_atomic_commit(&rg, err);
        rc = rc != ANET_OK ? rc : rc2;
    } else {
        anet_atomic_abort(&o);
        if (open_sh)
            anet_atomic_abort(&sh);
        if (open_rg)
            anet_atomic_abort(&rg);
    }
    if (rc != ANET_OK)
        return rc;
    const char *names[1] = {"7"};
    if ((rc = fig_charts(c, "7", names, 1, fig7_chart, &x, err)) != ANET_OK)
        return rc;
    fig_claim(c, "samples of the active core differ in shape by O ~ b at f = 1", "O ~ b", 0.5, 2.0,
              o_mean[0], o_ci[0], "b",
              "mean O of %d samples from their mean shape; '~ b' read as 0.5 to 2 b", n_samples[0]);
    return ANET_OK;
}

/* ---- Fig. 8: defects ------------------------------------------------------------ */

typedef struct {
    char titles[4][160];
} fig8_ctx;

static void fig8_chart(FILE *f, int chart, const void *vctx)
{
    (void)chart;
    const fig8_ctx *x = vctx;
    csv_chart(f);
    fputs("set terminal pngcairo size 1500,1000 font 'DejaVu Sans,11'\n"
          "set multiplot layout 2,3 title 'Fig. 8: the active core with defects (bonds kept "
          "with probability p)'\n",
          f);
    for (int k = 0; k < 4; k++)
        plot_segments(f, "8_shapes.csv", k, x->titles[k]);
    fputs("set size noratio\nset xlabel 'p (bonds kept)'\nset ylabel 'O (b)'\n"
          "set title 'O from the mean shape at p = 1 (mean, 95% interval)'\nset xrange [*:*] "
          "reverse\n"
          "plot '8.csv' using 1:3:4 with yerrorlines lw 2 pt 7 notitle\nunset multiplot\n",
          f);
}

static int draw_8(fig_ctx *c, anet_error *err)
{
    static const char *const cols[] = {"o", "rg_mean"};
    curve cv;
    int rc = curve_read(c, &defects, "network.keep", cols, 2, &cv, err);
    if (rc != ANET_OK)
        return rc;
    anet_atomic o, sh;
    if ((rc = fig_open(c, ".csv", &o, err)) != ANET_OK)
        return rc;
    if ((rc = fig_open(c, "_shapes.csv", &sh, err)) != ANET_OK) {
        anet_atomic_abort(&o);
        return rc;
    }
    fputs("keep,samples,o,o_ci95,rg,rg_ci95\n", o.f);
    /* ensemble.csv has a row per stage: O is on each point's last */
    fig8_ctx x;
    for (int i = 0; i < cv.n; i++)
        if (isfinite(cv.v[0][i]))
            fprintf(o.f, "%g,%g,%.6g,%.3g,%.6g,%.3g\n", cv.x[i], cv.samples[i], cv.v[0][i],
                    cv.ci[0][i], cv.v[1][i], cv.ci[1][i]);
    fputs("keep,x1,y1,x2,y2,kind\n", sh.f);
    for (int k = 0; k < 4 && rc == ANET_OK && k < cv.n; k++) {
        char run[32], label[32];
        snprintf(run, sizeof run, "p%04d-s000", k);
        state s;
        if ((rc = state_read(c, &defects, run, 1, &s, err)) != ANET_OK)
            break;
        snprintf(label, sizeof label, "%g", cv.x[k]);
        snprintf(x.titles[k], sizeof x.titles[k], "p = %g: sample 0 folded, %d links", cv.x[k],
                 s.n_links);
        if (k > 0)
            next_block(sh.f);
        segments(sh.f, label, &s);
        state_free(&s);
    }
    if (rc != ANET_OK) {
        anet_atomic_abort(&o);
        anet_atomic_abort(&sh);
        return rc;
    }
    if ((rc = anet_atomic_commit(&o, err)) != ANET_OK ||
        (rc = anet_atomic_commit(&sh, err)) != ANET_OK)
        return rc;
    const char *names[1] = {"8"};
    if ((rc = fig_charts(c, "8", names, 1, fig8_chart, &x, err)) != ANET_OK)
        return rc;
    /* the study states no number for Fig. 8: O against p is in 8.csv */
    return ANET_OK;
}

/* ---- Figs. 3b, 5b, 4a: Rg against phi ------------------------------------------- */

/* The realised phi of each point of part p (from its first run's
 * resolved scene, the sheet built as the run built it) into phi[0..n-1]. */
static int realised_phi(const fig_ctx *c, const fig_part *p, int n, double *phi, anet_error *err)
{
    for (int k = 0; k < n; k++) {
        char path[ANET_PATH_MAX + 300];
        snprintf(path, sizeof path, "%s/parts/%s/runs/p%04d-s000/resolved.scene", c->d->outdir,
                 p->name, k);
        anet_scene *scene = anet_scene_load(path, NULL, 0, err);
        if (scene == NULL)
            return err->status;
        anet_sim *sim = anet_sim_alloc(scene, err);
        if (sim == NULL) {
            anet_scene_free(scene);
            return err->status;
        }
        phi[k] = (double)sim->n_links / sim->lat->n_bonds;
        anet_sim_free(sim);
        anet_scene_free(scene);
    }
    return ANET_OK;
}

/* A sweep of phi (x) at some forces: its rows, the realised phi of each. */
typedef struct {
    curve cv; /* x: the force; v[0]: Rg */
    double target[MAX_ROWS], phi[MAX_ROWS];
} phi_sweep;

static int phi_read(const fig_ctx *c, const fig_part *p, phi_sweep *ps, anet_error *err)
{
    static const char *const cols[] = {"rg_mean"};
    int rc = curve_read(c, p, "force_mean", cols, 1, &ps->cv, err);
    if (rc != ANET_OK)
        return rc;
    curve tg;
    static const char *const none[] = {"rg_mean"};
    if ((rc = curve_read(c, p, "activity.phi", none, 1, &tg, err)) != ANET_OK)
        return rc;
    for (int i = 0; i < ps->cv.n; i++)
        ps->target[i] = tg.x[i];
    return realised_phi(c, p, ps->cv.n, ps->phi, err);
}

/* The power law Rg = A (1 - phi)^nu fitted to the rows of ps at force f
 * (least squares on the logarithms, GSL): nu, its standard error and the
 * 95 % half-width (Student's t, n - 2 degrees of freedom). */
static int power_law(const phi_sweep *ps, double f, double *nu, double *se, double *half,
                     double *amp)
{
    double lx[MAX_ROWS], ly[MAX_ROWS];
    int n = 0;
    for (int i = 0; i < ps->cv.n; i++)
        if (fabs(ps->cv.x[i] - f) < 1e-9 && ps->cv.v[0][i] > 0 && ps->phi[i] < 1) {
            lx[n] = log(1.0 - ps->phi[i]);
            ly[n++] = log(ps->cv.v[0][i]);
        }
    *nu = *se = *half = *amp = NAN;
    if (n < 3)
        return n;
    double c0, c1, cov00, cov01, cov11, sumsq;
    gsl_fit_linear(lx, 1, ly, 1, (size_t)n, &c0, &c1, &cov00, &cov01, &cov11, &sumsq);
    *nu = c1;
    *se = sqrt(cov11);
    *half = gsl_cdf_tdist_Pinv(0.975, n - 2) * *se;
    *amp = exp(c0);
    return n;
}

typedef struct {
    const char *title;
    char data[40];
    int fit;             /* 1: against 1 - phi on log axes with the fitted law; 0: against phi */
    double lo[2], hi[2]; /* with fit: the range of 1 - phi and of Rg */
    int n_curves;
    char names[8][160];
} phi_chart_ctx;

static void phi_chart(FILE *f, int chart, const void *vctx)
{
    (void)chart;
    const phi_chart_ctx *x = vctx;
    csv_chart(f);
    fprintf(f, "set title \"%s\"\nset ylabel 'R_g (b)'\n", x->title);
    if (x->fit)
        fprintf(f,
                "set xrange [%g:%g]\nset yrange [%g:%g]\nset xtics (0.5, 0.6, 0.7, 0.8, 0.9, "
                "1)\nset ytics (1, 1.5, 2, 3, 4, 5, 6, 8, 10, 12, 15, 20, 30)\n",
                0.95 * x->lo[0], 1.03 * x->hi[0], 0.9 * x->lo[1], 1.1 * x->hi[1]);
    fputs(x->fit ? "set xlabel '1 - {/Symbol f} (realised)'\nset logscale xy\n"
                   "set key inside top left\n"
                 : "set xlabel '{/Symbol f} (realised fraction of active links)'\n",
          f);
    fputs("set offsets graph 0.02, graph 0.02, graph 0.05, graph 0.05\nplot ", f);
    for (int k = 0; k < x->n_curves; k++) {
        if (x->fit)
            fprintf(f,
                    "%s'%s' index %d using (1-$4):5:6 with yerrorbars pt 7 lc %d title \"%s\", '' "
                    "index %d using (1-$4):7 with lines lw 2 lc %d notitle",
                    k > 0 ? ", " : "", x->data, k, k + 1, x->names[k], k, k + 1);
        else
            fprintf(f, "%s'%s' index %d using 4:5:6 with yerrorlines lw 2 pt 7 lc %d title \"%s\"",
                    k > 0 ? ", " : "", x->data, k, k + 1, x->names[k]);
    }
    fputs("\n", f);
}

/* Rg against phi for the parts, at the forces given per part (fit: with
 * the power law per force), CSV blocks per (part, force). */
static int draw_phi(fig_ctx *c, const fig_part *const *parts, const char *const *labels,
                    int n_parts, const double *const *forces, const int *n_forces, int fit,
                    const char *title, phi_chart_ctx *x, double (*nu)[4], double (*nu_half)[4],
                    anet_error *err)
{
    static phi_sweep ps[4];
    int rc = ANET_OK;
    for (int k = 0; k < n_parts && rc == ANET_OK; k++)
        rc = phi_read(c, parts[k], &ps[k], err);
    if (rc != ANET_OK)
        return rc;
    anet_atomic a;
    if ((rc = fig_open(c, ".csv", &a, err)) != ANET_OK)
        return rc;
    fputs("pattern,f,phi_target,phi,rg,rg_ci95,rg_fit,nu,nu_se,nu_ci95\n", a.f);
    x->title = title;
    x->fit = fit;
    snprintf(x->data, sizeof x->data, "%s.csv", c->def->id);
    x->n_curves = 0;
    x->lo[0] = x->lo[1] = INFINITY;
    x->hi[0] = x->hi[1] = -INFINITY;
    for (int k = 0; k < n_parts; k++)
        for (int i = 0; i < ps[k].cv.n; i++) {
            const double u = 1.0 - ps[k].phi[i], v = ps[k].cv.v[0][i];
            x->lo[0] = fmin(x->lo[0], u);
            x->hi[0] = fmax(x->hi[0], u);
            x->lo[1] = fmin(x->lo[1], v);
            x->hi[1] = fmax(x->hi[1], v);
        }
    for (int k = 0; k < n_parts; k++)
        for (int q = 0; q < n_forces[k] && x->n_curves < 8; q++) {
            const double f = forces[k][q];
            double se = NAN, amp = NAN;
            nu[k][q] = nu_half[k][q] = NAN;
            const int used = fit ? power_law(&ps[k], f, &nu[k][q], &se, &nu_half[k][q], &amp) : 0;
            if (x->n_curves > 0)
                next_block(a.f);
            for (int i = 0; i < ps[k].cv.n; i++) {
                if (fabs(ps[k].cv.x[i] - f) > 1e-9)
                    continue;
                const double law = fit ? amp * pow(1.0 - ps[k].phi[i], nu[k][q]) : NAN;
                fprintf(a.f, "%s,%g,%g,%.6g,%.6g,%.3g,%.6g,%.6g,%.3g,%.3g\n", labels[k], f,
                        ps[k].target[i], ps[k].phi[i], ps[k].cv.v[0][i], ps[k].cv.ci[0][i], law,
                        nu[k][q], se, nu_half[k][q]);
            }
            if (fit)
                snprintf(x->names[x->n_curves], sizeof x->names[0],
                         "%s, f = %g: {/Symbol n} = %.3g +- %.2g (%d points)", labels[k], f,
                         nu[k][q], nu_half[k][q], used);
            else
                snprintf(x->names[x->n_curves], sizeof x->names[0], "%s, f = %g", labels[k], f);
            x->n_curves++;
        }
    if ((rc = anet_atomic_commit(&a, err)) != ANET_OK)
        return rc;
    const char *names[1] = {c->def->id};
    return fig_charts(c, c->def->id, names, 1, phi_chart, x, err);
}

static int draw_power(fig_ctx *c, const fig_part *p, const char *label, const double *forces, int n,
                      double study_nu, const char *study, anet_error *err)
{
    const fig_part *parts[1] = {p};
    const char *labels[1] = {label};
    const double *fs[1] = {forces};
    double nu[4][4], half[4][4];
    phi_chart_ctx x;
    char title[200];
    snprintf(
        title, sizeof title,
        "Fig. %s: the %s's R_g against 1 - {/Symbol f}, fitted as A (1 - {/Symbol f})^{/Symbol "
        "n} (95%% intervals)",
        c->def->id, label);
    int rc = draw_phi(c, parts, labels, 1, fs, &n, 1, title, &x, nu, half, err);
    if (rc != ANET_OK)
        return rc;
    for (int q = 0; q < n; q++) {
        char st[200];
        snprintf(st, sizeof st, "the %s's Rg scales as (1 - phi)^nu at f = %g", label, forces[q]);
        fig_claim(c, st, study, study_nu, study_nu, nu[0][q], half[0][q], "",
                  "least squares on log Rg against log(1 - phi), phi realised, 0.1 to 0.5; the "
                  "interval is Student's t on the fit's standard error (the scatter of the "
                  "points, each a mean of the samples)");
    }
    return ANET_OK;
}

static int draw_3b(fig_ctx *c, anet_error *err)
{
    static const double f[] = {2.0, 4.0, 6.0}, fq[] = {2.0, 6.0};
    return draw_power(c, &phi_core_high, "core", c->d->quick ? fq : f, c->d->quick ? 2 : 3, 2.5,
                      "nu = 2.5", err);
}

static int draw_5b(fig_ctx *c, anet_error *err)
{
    static const double f[] = {3.0, 4.0, 6.0}, fq[] = {3.0, 6.0};
    return draw_power(c, &phi_periphery_high, "periphery", c->d->quick ? fq : f,
                      c->d->quick ? 2 : 3, 1.75, "nu = 1.75", err);
}

/* The phi where curve (phi, Rg) falls half way from its first to its
 * last value, linear between the points; NAN if it does not. */
static double halfway_phi(const phi_sweep *ps)
{
    const int n = ps->cv.n;
    const double half = 0.5 * (ps->cv.v[0][0] + ps->cv.v[0][n - 1]);
    for (int i = 1; i < n; i++)
        if (ps->cv.v[0][i] <= half && ps->cv.v[0][i - 1] > half)
            return ps->phi[i - 1] + (ps->phi[i] - ps->phi[i - 1]) * (ps->cv.v[0][i - 1] - half) /
                                        (ps->cv.v[0][i - 1] - ps->cv.v[0][i]);
    return NAN;
}

static int draw_4a(fig_ctx *c, anet_error *err)
{
    const fig_part *parts[3] = {&phi_core_f1, &phi_periphery_f1, &phi_uniform_f065};
    const char *labels[3] = {"core", "periphery", "uniform"};
    static const double f1[] = {1.0}, f065[] = {0.65};
    const double *fs[3] = {f1, f1, f065};
    const int nf[3] = {1, 1, 1};
    double nu[4][4], half[4][4];
    phi_chart_ctx x;
    int rc = draw_phi(c, parts, labels, 3, fs, nf, 0,
                      "Fig. 4a: steady R_g against {/Symbol f} (mean over samples, 95% interval)",
                      &x, nu, half, err);
    if (rc != ANET_OK)
        return rc;
    phi_sweep u;
    if ((rc = phi_read(c, &phi_uniform_f065, &u, err)) != ANET_OK)
        return rc;
    const double pc = halfway_phi(&u);
    int below = 0;
    while (below + 1 < u.cv.n && u.phi[below + 1] < pc)
        below++;
    const double res = below + 1 < u.cv.n ? 0.5 * (u.phi[below + 1] - u.phi[below]) : NAN;
    fig_claim(c, "the uniform sheet at f = 0.65 collapses once phi passes about 0.35",
              "phi_c ~ 0.35", 0.3, 0.4, pc, res, "",
              "the phi where Rg has fallen half way from phi = 0.1 to 0.5, linear between the "
              "points; the interval is half the grid's step there");
    return ANET_OK;
}

/* ---- Fig. 3c: relaxation -------------------------------------------------------- */

/* The relaxation time of one run's Rg(t): the first t at which
 * Rg - Rg_end has fallen to 1/e of Rg(0) - Rg_end, Rg_end the mean over
 * the last tenth of the run; NAN if it has not before that tenth. */
static double relaxation_time(const anet_table *t, int ct, int cr)
{
    const double t_end = anet_table_get(t, t->n_rows - 1, ct);
    double sum = 0.0;
    int n = 0;
    for (int r = 0; r < t->n_rows; r++)
        if (anet_table_get(t, r, ct) >= 0.9 * t_end) {
            sum += anet_table_get(t, r, cr);
            n++;
        }
    if (n == 0)
        return NAN;
    const double end = sum / n, start = anet_table_get(t, 0, cr);
    const double target = end + (start - end) / M_E;
    for (int r = 1; r < t->n_rows; r++) {
        const double tr = anet_table_get(t, r, ct);
        if (tr >= 0.9 * t_end)
            break;
        const double a = anet_table_get(t, r - 1, cr), b = anet_table_get(t, r, cr);
        if ((start - end) * (b - target) <= 0) {
            const double ta = anet_table_get(t, r - 1, ct);
            return b == a ? tr : ta + (tr - ta) * (a - target) / (a - b);
        }
    }
    return NAN;
}

/* How far a run's Rg still moves in its second half: the mean of its
 * last tenth minus that of the tenth around its middle, over its whole
 * change Rg(0) - Rg_end. (Between its last two tenths is too short a
 * look for a sheet creeping on in log time: the uniform sheet at f = 1
 * moves 3 % of its change over its last fifth, and 15 % over its last
 * half.) */
static double end_drift(const anet_table *t, int ct, int cr)
{
    const double t_end = anet_table_get(t, t->n_rows - 1, ct);
    double s1 = 0.0, s2 = 0.0;
    int n1 = 0, n2 = 0;
    for (int r = 0; r < t->n_rows; r++) {
        const double tr = anet_table_get(t, r, ct), v = anet_table_get(t, r, cr);
        if (tr >= 0.9 * t_end) {
            s1 += v;
            n1++;
        } else if (tr >= 0.45 * t_end && tr < 0.55 * t_end) {
            s2 += v;
            n2++;
        }
    }
    if (n1 == 0 || n2 == 0)
        return NAN;
    return (s1 / n1 - s2 / n2) / (anet_table_get(t, 0, cr) - s1 / n1);
}

typedef struct {
    char names[2][160];
} fig3c_ctx;

static void fig3c_chart(FILE *f, int chart, const void *vctx)
{
    (void)chart;
    const fig3c_ctx *x = vctx;
    csv_chart(f);
    fprintf(f,
            "set title 'Fig. 3c: relaxation of R_g(t) from the flat sheet at f = 1 K b (each "
            "sample)'\nset xlabel 't (gamma/K)'\nset ylabel 'R_g (b)'\nset logscale x\n"
            "set key inside bottom left\n"
            "plot '3c.csv' index 0 using ($2>0?$2:1/0):3:4 with lines lc variable lw 1 title "
            "\"%s\", '3c.csv' index 1 using ($2>0?$2:1/0):3:4 with lines lc variable lw 1 title "
            "\"%s\"\n",
            x->names[0], x->names[1]);
}

static int draw_3c(fig_ctx *c, anet_error *err)
{
    const fig_part *parts[2] = {&relax_core, &relax_uniform};
    const char *labels[2] = {"core", "uniform"};
    double tau[2] = {NAN, NAN}, half[2] = {NAN, NAN}, drift[2] = {0, 0}, t_run[2] = {0, 0};
    int n_tau[2] = {0, 0}, n_samples[2] = {0, 0};
    anet_atomic a;
    int rc = fig_open(c, ".csv", &a, err);
    if (rc != ANET_OK)
        return rc;
    fputs("pattern,t,rg,color,sample,tau\n", a.f);
    for (int k = 0; k < 2 && rc == ANET_OK; k++) {
        static double taus[1000];
        if (k > 0)
            next_block(a.f);
        for (int s = 0; s < 1000 && rc == ANET_OK; s++) {
            char file[64];
            snprintf(file, sizeof file, "runs/p0000-s%03d/observables.csv", s);
            char dir[ANET_PATH_MAX + 300];
            snprintf(dir, sizeof dir, "%s/parts/%s/runs/p0000-s%03d/done", c->d->outdir,
                     parts[k]->name, s);
            FILE *probe = fopen(dir, "r");
            if (probe == NULL)
                break;
            fclose(probe);
            anet_table t;
            if ((rc = fig_read(c, parts[k], file, &t, err)) != ANET_OK)
                break;
            int ct, cr;
            if ((rc = fig_column(&t, file, "t", &ct, err)) == ANET_OK)
                rc = fig_column(&t, file, "rg", &cr, err);
            const double ts = rc == ANET_OK ? relaxation_time(&t, ct, cr) : NAN;
            if (rc == ANET_OK) {
                const double dr = fabs(end_drift(&t, ct, cr));
                drift[k] = dr > drift[k] || !isfinite(dr) ? dr : drift[k];
                t_run[k] = anet_table_get(&t, t.n_rows - 1, ct);
            }
            /* a point every 1 % of a decade is enough for the chart */
            double next = 0.0;
            for (int r = 0; rc == ANET_OK && r < t.n_rows; r++) {
                const double tr = anet_table_get(&t, r, ct);
                if (r > 0 && tr < next && r + 1 < t.n_rows)
                    continue;
                next = tr > 0 ? tr * 1.01 : 0.0;
                fprintf(a.f, "%s,%g,%.6g,%d,%d,%.6g\n", labels[k], tr, anet_table_get(&t, r, cr),
                        k == 0 ? 0xd91a1a : 0x1f59d9, s, ts);
            }
            anet_table_free(&t);
            n_samples[k]++;
            if (isfinite(ts))
                taus[n_tau[k]++] = ts;
        }
        if (n_tau[k] > 0)
            anet_stats_ci95(taus, n_tau[k], &tau[k], &half[k]);
    }
    if (rc != ANET_OK) {
        anet_atomic_abort(&a);
        return rc;
    }
    if ((rc = anet_atomic_commit(&a, err)) != ANET_OK)
        return rc;
    fig3c_ctx x;
    for (int k = 0; k < 2; k++)
        snprintf(x.names[k], sizeof x.names[k], "%s: tau = %.3g +- %.2g (%d of %d samples relaxed)",
                 labels[k], tau[k], half[k], n_tau[k], n_samples[k]);
    const char *names[1] = {"3c"};
    if ((rc = fig_charts(c, "3c", names, 1, fig3c_chart, &x, err)) != ANET_OK)
        return rc;
    const double ratio = tau[1] / tau[0];
    const double rh = ratio * hypot(isfinite(half[1]) ? half[1] / tau[1] : NAN, half[0] / tau[0]);
    /* settled: every sample relaxed, and its Rg moving by less than 5 % of
     * its change over the run's second half */
    const int core_settled = n_tau[0] == n_samples[0] && drift[0] < 0.05;
    const int uni_settled = n_tau[1] == n_samples[1] && drift[1] < 0.05;
    if (core_settled && !uni_settled) {
        /* against a Rg_end still falling, 1/e is reached early: the
         * uniform sheet's tau (or, unrelaxed, 90 % of its run) is a lower
         * bound */
        const double low = n_tau[1] == n_samples[1] ? tau[1] - half[1] : 0.9 * t_run[1];
        fig_claim_open(c,
                       "the active core relaxes about 1e3 times faster than the uniform sheet "
                       "at f = 1",
                       "tau_uniform / tau_core ~ 1e3", low / (tau[0] + half[0]), NAN, "",
                       "a lower bound: the uniform sheet is still collapsing at t = %g (its Rg "
                       "moves by %.2g of its change over the run's second half; %d of %d samples "
                       "down to 1/e of it), so its tau is at least %.3g, against the core's %.3g "
                       "+- %.2g (settled); a run several times longer would decide it",
                       t_run[1], drift[1], n_tau[1], n_samples[1], low, tau[0], half[0]);
    } else if (!core_settled || !uni_settled)
        fig_claim_open(c,
                       "the active core relaxes about 1e3 times faster than the uniform sheet "
                       "at f = 1",
                       "tau_uniform / tau_core ~ 1e3", ratio, rh, "",
                       "not settled: %d of %d uniform and %d of %d core samples relaxed within "
                       "the first 90 %% of the run, and Rg still moves by %.2g (uniform) and "
                       "%.2g (core) of its change over the run's second half (the ratio of taus "
                       "so measured is low if the uniform sheet's end is still falling); a longer "
                       "run would decide it",
                       n_tau[1], n_samples[1], n_tau[0], n_samples[0], drift[1], drift[0]);
    else
        fig_claim(c,
                  "the active core relaxes about 1e3 times faster than the uniform sheet at f = 1",
                  "tau_uniform / tau_core ~ 1e3", pow(10, 2.5), pow(10, 3.5), ratio, rh, "",
                  "tau: the time Rg - Rg_end takes to fall to 1/e of its start, per sample, "
                  "Rg_end the mean of the last 10 %%; core %.3g +- %.2g, uniform %.3g +- %.2g; "
                  "'~ 1e3' read as within half a decade",
                  tau[0], half[0], tau[1], half[1]);
    return ANET_OK;
}

/* ---- Fig. 6: hysteresis --------------------------------------------------------- */

typedef struct {
    int n;
    char names[12][120];
} fig6_ctx;

/* The loops' look: a colour a pattern, the larger f_max solid, the
 * smaller dashed (and dotted for the uniform sheet's middle one). */
static const char *const loop_color[9] = {"#d91a1a", "#d91a1a", "#1f59d9", "#1f59d9", "#e08a00",
                                          "#e08a00", "#2a9d3a", "#2a9d3a", "#2a9d3a"};
static const int loop_dash[9] = {1, 2, 1, 2, 1, 2, 2, 3, 1};

static void fig6_chart(FILE *f, int chart, const void *vctx)
{
    (void)chart;
    const fig6_ctx *x = vctx;
    csv_chart(f);
    fputs("set terminal pngcairo size 1600,700 font 'DejaVu Sans,11'\n"
          "set multiplot layout 1,2 title 'Fig. 6: hysteresis, f = 0 -> f_{max} -> -f_{max} -> "
          "f_{max} in steps of 0.1'\n"
          "set xlabel 'f (K b)'\nset ylabel '1 - R_g / R_g(f = 0)'\nset key inside top left\n"
          "plot ",
          f);
    for (int k = 0; k < x->n; k++)
        fprintf(f,
                "%s'6.csv' index %d using 4:5 with linespoints pt 7 ps 0.5 lw 1.5 dt %d lc rgb "
                "'%s' title \"%s\"",
                k > 0 ? ", " : "", k, loop_dash[k], loop_color[k], x->names[k]);
    fputs("\nset ylabel 'd_{pl} (b)'\nset key off\nplot ", f);
    for (int k = 0; k < x->n; k++)
        fprintf(f,
                "%s'6.csv' index %d using 4:7 with linespoints pt 7 ps 0.5 lw 1.5 dt %d lc rgb "
                "'%s' notitle",
                k > 0 ? ", " : "", k, loop_dash[k], loop_color[k]);
    fputs("\nunset multiplot\n", f);
}

/* One loop's summary: its rows in order (the leg: 0 up, 1 down, 2 up
 * again; force, Rg, its error, d_pl). */
typedef struct {
    int n;
    int stage[256];
    double f[256], rg[256], sem[256], dpl[256];
} loop;

static int loop_read(const fig_ctx *c, const fig_part *p, loop *l, anet_error *err)
{
    anet_table t;
    const char *file = "runs/p0000-s000/summary.csv";
    int rc = fig_read(c, p, file, &t, err);
    if (rc != ANET_OK)
        return rc;
    int cf, cr, ce, cd;
    if ((rc = fig_column(&t, file, "force", &cf, err)) == ANET_OK &&
        (rc = fig_column(&t, file, "rg_mean", &cr, err)) == ANET_OK &&
        (rc = fig_column(&t, file, "rg_sem", &ce, err)) == ANET_OK)
        rc = fig_column(&t, file, "d_pl", &cd, err);
    l->n = 0;
    int leg = 0; /* 0 the way up, 1 down, 2 up again: where the force turns */
    if (rc == ANET_OK && t.n_rows > 256)
        rc = anet_error_set(err, ANET_EINPUT,
                            "%s/parts/%s/%s: %d force values; a loop has at most 256", c->d->outdir,
                            p->name, file, t.n_rows);
    for (int r = 0; rc == ANET_OK && r < t.n_rows; r++, l->n++) {
        l->f[l->n] = anet_table_get(&t, r, cf);
        if (r > 0 && leg == 0 && l->f[l->n] < l->f[l->n - 1])
            leg = 1;
        else if (r > 0 && leg == 1 && l->f[l->n] > l->f[l->n - 1])
            leg = 2;
        l->stage[l->n] = leg;
        l->rg[l->n] = anet_table_get(&t, r, cr);
        l->sem[l->n] = anet_table_get(&t, r, ce);
        l->dpl[l->n] = anet_table_get(&t, r, cd);
    }
    anet_table_free(&t);
    if (rc == ANET_OK && (l->n == 0 || l->f[0] != 0.0))
        rc = anet_error_set(err, ANET_EINPUT, "%s/parts/%s/%s: the loop does not start at f = 0",
                            c->d->outdir, p->name, file);
    return rc;
}

/* Where the loop's way down (leg 1) departs from its way up (leg 0):
 * the largest f >= 0 on the way down whose 1 - Rg/Rg0 differs from the way
 * up's by more than tol (and 3 of their errors combined), and the next
 * force above it, where they agree. *lo = *hi = NAN when they never
 * differ. */
static void departure(const loop *l, double tol, double *lo, double *hi)
{
    *lo = *hi = NAN;
    const double rg0 = l->rg[0];
    double agree_above = NAN;
    for (int i = 0; i < l->n; i++) {
        if (l->stage[i] != 1 || l->f[i] < -1e-9)
            continue;
        for (int j = 0; j < l->n; j++)
            if (l->stage[j] == 0 && fabs(l->f[j] - l->f[i]) < 1e-9) {
                const double d = fabs(l->rg[i] - l->rg[j]) / rg0;
                const double e = 3.0 * hypot(l->sem[i], l->sem[j]) / rg0;
                if (d > tol && d > e) {
                    *lo = l->f[i];
                    *hi = agree_above;
                    return;
                }
                agree_above = l->f[i];
            }
    }
}

static int draw_6(fig_ctx *c, anet_error *err)
{
    const fig_part *parts[9] = {&hyst_core_12,      &hyst_core_05,     &hyst_periphery_12,
                                &hyst_periphery_05, &hyst_patches_12,  &hyst_patches_05,
                                &hyst_uniform_08,   &hyst_uniform_085, &hyst_uniform_09};
    const char *labels[9] = {"core",    "core",    "periphery", "periphery", "patches",
                             "patches", "uniform", "uniform",   "uniform"};
    const double fmax[9] = {1.2, 0.5, 1.2, 0.5, 1.2, 0.5, 0.8, 0.85, 0.9};
    static loop l[9];
    int rc = ANET_OK;
    for (int k = 0; k < 9 && rc == ANET_OK; k++)
        rc = loop_read(c, parts[k], &l[k], err);
    if (rc != ANET_OK)
        return rc;
    anet_atomic a;
    if ((rc = fig_open(c, ".csv", &a, err)) != ANET_OK)
        return rc;
    fputs("pattern,f_max,stage,f,one_minus_rg_rg0,error,d_pl\n", a.f);
    fig6_ctx x = {.n = 9};
    const double tol = 0.01;
    double lo[9], hi[9], closed[9];
    for (int k = 0; k < 9; k++) {
        if (k > 0)
            next_block(a.f);
        const double rg0 = l[k].rg[0];
        for (int i = 0; i < l[k].n; i++)
            fprintf(a.f, "%s,%g,%d,%g,%.6g,%.3g,%.6g\n", labels[k], fmax[k], l[k].stage[i],
                    l[k].f[i], 1.0 - l[k].rg[i] / rg0, 1.96 * l[k].sem[i] / rg0, l[k].dpl[i]);
        departure(&l[k], tol, &lo[k], &hi[k]);
        /* back at f = 0 on the last way up: does the sheet return? */
        closed[k] = NAN;
        for (int i = 0; i < l[k].n; i++)
            if (l[k].stage[i] == 2 && fabs(l[k].f[i]) < 1e-9)
                closed[k] = fabs(l[k].rg[i] - rg0) / rg0;
        snprintf(x.names[k], sizeof x.names[k], "%s, f_{max} = %g", labels[k], fmax[k]);
    }
    if ((rc = anet_atomic_commit(&a, err)) != ANET_OK)
        return rc;
    const char *names[1] = {"6"};
    if ((rc = fig_charts(c, "6", names, 1, fig6_chart, &x, err)) != ANET_OK)
        return rc;
    /* the onsets: where the way down leaves the way up, on the f_max = 1.2
     * loops; for the uniform sheet which loops close */
    for (int k = 0; k < 6; k += 2) {
        char st[200];
        snprintf(st, sizeof st, "the %s's loop opens (irreversibility onset)", labels[k]);
        const double mid = 0.5 * (lo[k] + hi[k]), h = 0.5 * fabs(hi[k] - lo[k]);
        fig_claim_open(c, st, "onsets 0.6-0.7 and 0.4-0.5 (patterns not named here)", mid, h, "K b",
                       "the way down from f_max = 1.2 leaves the way up between f = %g and %g "
                       "(1 - Rg/Rg0 apart by more than %g and 3 errors); the f_max = 0.5 loop "
                       "returns to %.3g of Rg0 at f = 0",
                       lo[k], hi[k], tol, closed[k + 1]);
    }
    const double open085 = closed[7], open09 = closed[8], open08 = closed[6];
    double onset = NAN, half = NAN;
    if (isfinite(open08) && isfinite(open085) && isfinite(open09)) {
        if (open08 <= tol && open085 <= tol && open09 > tol)
            onset = 0.875, half = 0.025;
        else if (open08 <= tol && open085 > tol)
            onset = 0.825, half = 0.025;
        else if (open08 > tol)
            onset = 0.8, half = NAN;
    }
    fig_claim(c, "the uniform sheet's loop opens between f_max = 0.85 and 0.9", "onset 0.85-0.9",
              0.85, 0.9, onset, half, "K b",
              "|Rg - Rg0|/Rg0 back at f = 0: %.3g (f_max 0.8), %.3g (0.85), %.3g (0.9); open "
              "above %g",
              open08, open085, open09, tol);
    return ANET_OK;
}

/* ---- Fig. 9: switching statistics ---------------------------------------------- */

#define WAIT_BINS 40 /* bins of one time unit; the last takes the tail */
#define COUNT_MAX 16

typedef struct {
    double tau, lambda, window;
} fig9_ctx;

static void fig9_chart(FILE *f, int chart, const void *vctx)
{
    (void)chart;
    const fig9_ctx *x = vctx;
    csv_chart(f);
    fprintf(f,
            "set terminal pngcairo size 1400,600 font 'DejaVu Sans,11'\n"
            "set multiplot layout 1,2 title 'Fig. 9: switching of the active links, tau = 3, P = "
            "1/2'\n"
            "set title \"waiting times between switches: exponential, {/Symbol t}' = %.4g\"\n"
            "set xlabel 'waiting time (gamma/K)'\nset ylabel 'waits in a bin of 1'\n"
            "set logscale y\nset style fill solid 0.5\nset key inside top right\n"
            "plot '9.csv' index 0 every ::1::%d using (($2+$3)/2):4 with boxes lc rgb '#1f59d9' "
            "title 'measured', '' index 0 every ::1::%d using (($2+$3)/2):5 with lines lw 2 lc "
            "rgb '#d91a1a' title 'exponential law'\n"
            "unset logscale y\n"
            "set title \"switches of a link in a window of %g: Poisson, {/Symbol l} = %.4g\"\n"
            "set xlabel 'switches in the window'\nset ylabel 'windows'\n"
            "plot '9.csv' index 1 using 2:3 with boxes lc rgb '#1f59d9' title 'measured', '' "
            "index 1 using 2:4 with linespoints pt 7 lw 2 lc rgb '#d91a1a' title 'Poisson law'\n"
            "unset multiplot\n",
            x->tau, WAIT_BINS - 1, WAIT_BINS - 1, x->window, x->lambda);
}

static int draw_9(fig_ctx *c, anet_error *err)
{
    anet_table t;
    const char *file = "runs/p0000-s000/switches.csv";
    int rc = fig_read(c, &switching, file, &t, err);
    if (rc != ANET_OK)
        return rc;
    int ct, cl;
    if ((rc = fig_column(&t, file, "t", &ct, err)) == ANET_OK)
        rc = fig_column(&t, file, "link", &cl, err);
    /* the run's length and the law's parameters from its resolved scene */
    char path[ANET_PATH_MAX + 300];
    snprintf(path, sizeof path, "%s/parts/%s/runs/p0000-s000/resolved.scene", c->d->outdir,
             switching.name);
    anet_scene *scene = rc == ANET_OK ? anet_scene_load(path, NULL, 0, err) : NULL;
    if (rc == ANET_OK && scene == NULL)
        rc = err->status;
    int links = 0;
    for (int r = 0; rc == ANET_OK && r < t.n_rows; r++)
        if ((int)anet_table_get(&t, r, cl) + 1 > links)
            links = (int)anet_table_get(&t, r, cl) + 1;
    double *last = calloc((size_t)links + 1, sizeof *last);
    double *waits = calloc((size_t)t.n_rows + 1, sizeof *waits);
    if (rc == ANET_OK && (last == NULL || waits == NULL))
        rc = anet_error_set(err, ANET_ENOMEM, "out of memory");
    double t_end = 0.0, dt = 0.01, p = 0.5, tau = 1.0;
    anet_study_sheet sh;
    if (rc == ANET_OK && (rc = anet_study_sheet_of(scene, 0, &sh, err)) == ANET_OK) {
        t_end = sh.total_time;
        dt = scene->dynamics.dt;
        p = scene->activity.p_on;
        tau = scene->activity.tau;
    }
    anet_scene_free(scene);
    /* waits: from each switch of a link to its next (the first rows, the
     * states at t = 0, start each link's clock without a switch) */
    int n_w = 0;
    const double window = 10.0;
    const int n_win = (int)floor(t_end / window);
    int *counts = calloc((size_t)links * (size_t)(n_win > 0 ? n_win : 1) + 1, sizeof *counts);
    if (rc == ANET_OK && counts == NULL)
        rc = anet_error_set(err, ANET_ENOMEM, "out of memory");
    for (int l = 0; rc == ANET_OK && l < links; l++)
        last[l] = NAN;
    for (int r = 0; rc == ANET_OK && r < t.n_rows; r++) {
        const double tr = anet_table_get(&t, r, ct);
        const int l = (int)anet_table_get(&t, r, cl);
        if (r < links) /* the states at t = 0 */
            continue;
        if (isfinite(last[l]))
            waits[n_w++] = tr - last[l];
        last[l] = tr;
        const int w = (int)floor(tr / window);
        if (w < n_win)
            counts[(size_t)l * (size_t)n_win + (size_t)w]++;
    }
    anet_table_free(&t);
    free(last);
    if (rc == ANET_OK && (n_w < 2 || n_win < 2))
        rc = anet_error_set(err, ANET_EINPUT, "%s/parts/%s/%s: too few switches (%d waits)",
                            c->d->outdir, switching.name, file, n_w);
    double tau_w = NAN, tau_h = NAN, lam = NAN, lam_h = NAN, fano = NAN, fano_h = NAN;
    anet_atomic a;
    if (rc == ANET_OK && (rc = fig_open(c, ".csv", &a, err)) == ANET_OK) {
        double sum = 0.0;
        for (int k = 0; k < n_w; k++)
            sum += waits[k];
        tau_w = sum / n_w; /* the exponential law's maximum-likelihood mean */
        tau_h = 1.96 * tau_w / sqrt((double)n_w);
        long hist[WAIT_BINS] = {0};
        for (int k = 0; k < n_w; k++) {
            int b = (int)floor(waits[k]);
            hist[b < WAIT_BINS ? b : WAIT_BINS - 1]++;
        }
        fputs("block,lo,hi,count,law\n", a.f);
        for (int b = 0; b < WAIT_BINS; b++) {
            const double hi = b + 1 < WAIT_BINS ? b + 1.0 : INFINITY;
            const double law = n_w * (exp(-b / tau_w) - (isfinite(hi) ? exp(-hi / tau_w) : 0.0));
            fprintf(a.f, "waits,%d,%g,%ld,%.6g\n", b, isfinite(hi) ? hi : b + 1.0, hist[b], law);
        }
        next_block(a.f);
        /* counts in windows: their mean, their variance over their mean */
        const long m = (long)links * n_win;
        double cs = 0.0, cq = 0.0;
        long ch[COUNT_MAX + 1] = {0};
        for (long k = 0; k < m; k++) {
            cs += counts[k];
            ch[counts[k] < COUNT_MAX ? counts[k] : COUNT_MAX]++;
        }
        lam = cs / m;
        for (long k = 0; k < m; k++)
            cq += (counts[k] - lam) * (counts[k] - lam);
        fano = cq / (m - 1) / lam;
        lam_h = 1.96 * sqrt(lam / m);
        fano_h = 1.96 * sqrt(2.0 / (m - 1));
        double pk = exp(-lam);
        for (int k = 0; k <= COUNT_MAX; k++) {
            fprintf(a.f, "counts,%d,%ld,%.6g\n", k, ch[k], m * pk);
            pk *= lam / (k + 1);
        }
        rc = anet_atomic_commit(&a, err);
    }
    free(waits);
    free(counts);
    if (rc != ANET_OK)
        return rc;
    fig9_ctx x = {tau_w, lam, window};
    const char *names[1] = {"9"};
    if ((rc = fig_charts(c, "9", names, 1, fig9_chart, &x, err)) != ANET_OK)
        return rc;
    /* the exact laws of the discrete process (docs/model.md): a link leaves
     * ON with probability q_on = (1 - P)(1 - e^{-dt/tau}) a step, OFF with
     * q_off = P(1 - e^{-dt/tau}) */
    const double e = 1.0 - exp(-dt / tau), q_on = (1 - p) * e, q_off = p * e;
    const double mean_wait = 0.5 * (dt / q_on + dt / q_off);
    const double rate = 2.0 * q_on * q_off / (q_on + q_off) / dt;
    char study[80];
    snprintf(study, sizeof study, "exponential, mean %.4g", mean_wait);
    fig_claim(c, "waiting times between switches are exponential with mean tau/P = 2 tau", study,
              mean_wait, mean_wait, tau_w, tau_h, "gamma/K",
              "tau' fitted (maximum likelihood: the mean) to %d waits of %d links; the study's "
              "law at P = 1/2, exact for the discrete steps: dt / q",
              n_w, links);
    snprintf(study, sizeof study, "Poisson, lambda = %.4g", rate * window);
    fig_claim(c, "switch counts in a window are Poisson: mean", study, rate * window, rate * window,
              lam, lam_h, "switches",
              "lambda fitted (the mean count) over %d links x %d windows of %g", links, n_win,
              window);
    fig_claim(c, "switch counts in a window are Poisson: variance / mean = 1", "1", 1.0, 1.0, fano,
              fano_h, "",
              "the index of dispersion; its 95 %% interval for Poisson counts, 1.96 sqrt(2 / (m "
              "- 1)), m windows");
    return ANET_OK;
}

/* ---- the movies ----------------------------------------------------------------- */

typedef struct {
    const char *title;
    char data[40];
} movie_ctx;

static void movie_chart(FILE *f, int chart, const void *vctx)
{
    (void)chart;
    const movie_ctx *x = vctx;
    csv_chart(f);
    fprintf(f,
            "set title \"%s\"\nset xlabel 't (gamma/K)'\nset ylabel 'R_g (b)'\n"
            "plot '%s' using 1:2 with lines lw 2 title 'R_g', '' using 1:3 with lines lw 2 title "
            "'R_g^a (active nodes)', '' using 1:4 with lines lw 2 title 'R_g^p (passive)'\n",
            x->title, x->data);
}

static int draw_movie(fig_ctx *c, const fig_part *p, const char *file, const char *title,
                      anet_error *err)
{
    anet_table t;
    int rc = fig_read(c, p, "runs/p0000-s000/observables.csv", &t, err);
    if (rc != ANET_OK)
        return rc;
    int ct, cr, ca, cp;
    const char *of = "observables.csv";
    if ((rc = fig_column(&t, of, "t", &ct, err)) == ANET_OK &&
        (rc = fig_column(&t, of, "rg", &cr, err)) == ANET_OK &&
        (rc = fig_column(&t, of, "rg_a", &ca, err)) == ANET_OK)
        rc = fig_column(&t, of, "rg_p", &cp, err);
    anet_atomic a;
    if (rc == ANET_OK && (rc = fig_open(c, ".csv", &a, err)) == ANET_OK) {
        fputs("t,rg,rg_a,rg_p\n", a.f);
        for (int r = 0; r < t.n_rows; r++)
            fprintf(a.f, "%g,%.6g,%.6g,%.6g\n", anet_table_get(&t, r, ct),
                    anet_table_get(&t, r, cr), anet_table_get(&t, r, ca),
                    anet_table_get(&t, r, cp));
        rc = anet_atomic_commit(&a, err);
    }
    anet_table_free(&t);
    if (rc != ANET_OK)
        return rc;
    /* the movie itself beside the chart */
    char from[ANET_PATH_MAX + 300], to[ANET_PATH_MAX + 300];
    snprintf(from, sizeof from, "%s/parts/%s/runs/p0000-s000/%s", c->d->outdir, p->name, file);
    snprintf(to, sizeof to, "%s/%s", c->d->outdir, file);
    FILE *in = fopen(from, "rb");
    if (in == NULL)
        return anet_error_set(err, ANET_EIO, "%s: cannot read", from);
    if ((rc = anet_atomic_open(&a, to, err)) == ANET_OK) {
        char buf[65536];
        for (size_t n; (n = fread(buf, 1, sizeof buf, in)) > 0;)
            fwrite(buf, 1, n, a.f);
        rc = ferror(in) ? anet_error_set(err, ANET_EIO, "%s: cannot read", from)
                        : anet_atomic_commit(&a, err);
        if (rc != ANET_OK)
            anet_atomic_abort(&a);
    }
    fclose(in);
    if (rc != ANET_OK)
        return rc;
    movie_ctx x = {.title = title};
    snprintf(x.data, sizeof x.data, "%s.csv", c->def->id);
    const char *names[1] = {c->def->id};
    return fig_charts(c, c->def->id, names, 1, movie_chart, &x, err);
}

static int draw_mov1(fig_ctx *c, anet_error *err)
{
    return draw_movie(c, &mov1, "Mov1.mp4", "Mov1: R_g(t) of the active core folding (f = 3 K b)",
                      err);
}

static int draw_mov2(fig_ctx *c, anet_error *err)
{
    return draw_movie(c, &mov2, "Mov2.mp4",
                      "Mov2: R_g(t) of the active periphery folding (f = 3 K b)", err);
}

/* ---- the table ------------------------------------------------------------------ */

const fig_def anet_fig_defs[] = {
    {"1", "the four patterns of active links on the flat sheet, phi ~ 0.2", {&patterns}, draw_fig1},
    {"3a",
     "steady Rg against f (0.1 .. 6) for the four patterns",
     {&sweep_uniform, &sweep_core, &sweep_periphery, &sweep_patches},
     draw_3a},
    {"3d",
     "the core's Rg_a and Rg_p against f, normalised by f = 0.1",
     {&sweep_uniform, &sweep_core, &sweep_periphery, &sweep_patches},
     draw_3d},
    {"3b",
     "the core's Rg against 1 - phi at f = 2, 4, 6 with the fitted power law",
     {&phi_core_high},
     draw_3b},
    {"3c",
     "relaxation of Rg(t) at f = 1, core and uniform, with the relaxation times",
     {&relax_core, &relax_uniform},
     draw_3c},
    {"4a",
     "Rg against phi at f = 1 (core, periphery) and f = 0.65 (uniform)",
     {&phi_core_f1, &phi_periphery_f1, &phi_uniform_f065},
     draw_4a},
    {"4b", "the active core's steady fold at f = 3 (a snapshot)", {&steady_pictures}, draw_4b},
    {"4c", "sigma_mean of the active core at f = 3 (a heat map)", {&steady_pictures}, draw_4c},
    {"4d", "sigma_mean of the uniform sheet at f = 0.8 (a heat map)", {&steady_pictures}, draw_4d},
    {"5a",
     "the periphery's Rg_a and Rg_p against f, normalised by f = 0.1",
     {&sweep_uniform, &sweep_core, &sweep_periphery, &sweep_patches},
     draw_5a},
    {"5b",
     "the periphery's Rg against 1 - phi at f = 3, 4, 6 with the fitted power law",
     {&phi_periphery_high},
     draw_5b},
    {"5c", "the active periphery's steady fold at f = 3 (a snapshot)", {&steady_pictures}, draw_5c},
    {"5d", "sigma_mean of the active periphery at f = 3 (a heat map)", {&steady_pictures}, draw_5d},
    {"6",
     "hysteresis loops of the four patterns, 1 - Rg/Rg(0) and d_pl against f, and the onsets",
     {&hyst_core_12, &hyst_core_05, &hyst_periphery_12, &hyst_periphery_05, &hyst_patches_12,
      &hyst_patches_05, &hyst_uniform_08, &hyst_uniform_085, &hyst_uniform_09},
     draw_6},
    {"7",
     "30 samples of the core at f = 1 and 0.3: mean shape, Rg(t), O per sample",
     {&stoch_f1, &stoch_f03},
     draw_7},
    {"8", "defects, p = 1 .. 0.97: the folds and O from the intact mean shape", {&defects}, draw_8},
    {"9",
     "switching statistics at tau = 3: waiting times and counts in a window",
     {&switching},
     draw_9},
    {"mov1", "Mov1: the active core folding (movie and Rg(t))", {&mov1}, draw_mov1},
    {"mov2", "Mov2: the active periphery folding (movie and Rg(t))", {&mov2}, draw_mov2},
};
const int anet_fig_n_defs = (int)(sizeof anet_fig_defs / sizeof anet_fig_defs[0]);
