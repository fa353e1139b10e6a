#include "run/outputs.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io/csv.h"
#include "run/run.h"
#include "run/trajectory.h"
#include "sim/hessian.h"
#include "sim/stepper.h"

static void out_path(char *buf, size_t cap, const char *dir, const char *file)
{
    if (file[0] == '/')
        snprintf(buf, cap, "%s", file);
    else
        snprintf(buf, cap, "%s/%s", dir, file);
}

/* ---- observables.csv: a row every `every` time units ---- */

typedef struct {
    anet_csv *csv;
    const anet_sim *sim;
    double every;
    int64_t last;  /* last step observed */
    int stability; /* observables: the dt limit columns too */
    int chatter;   /* observables: the n_chatter column too */
    double *work;  /* n_nodes doubles for the Gershgorin bound */
} series_obs;

int64_t run_series_next(const anet_sim *sim, double every, int64_t last, int64_t from)
{
    if (from <= last)
        from = last + 1;
    double dt = sim->dt;
    int64_t k = (int64_t)floor(from * dt / every) - 1;
    if (k < 0)
        k = 0;
    for (;; k++) {
        int64_t s = (int64_t)llround(k * every / dt);
        if (s >= from)
            return s > sim->total_steps ? INT64_MAX : s;
    }
}

static int64_t observables_next(void *ctx, const anet_segment *seg, int64_t from)
{
    (void)seg;
    const series_obs *o = ctx;
    return run_series_next(o->sim, o->every, o->last, from);
}

static int observables_observe(void *ctx, const anet_frame *fr, anet_error *err)
{
    series_obs *o = ctx;
    o->last = fr->step;
    const anet_sim *sim = o->sim;
    char extra[128] = "";
    if (o->stability) {
        /* the limit at these positions with the links ON now */
        const double *fa = sim->n_links > 0 ? sim->fa : NULL;
        double cut = sim->scene->activity.cutoff, lam = 0.0;
        if (anet_hessian_lambda_max(sim->lat, fr->x, fr->y, fa, cut, 200, 1e-6, &lam) != ANET_OK)
            return anet_error_set(err, ANET_ENOMEM, "out of memory for the stability columns");
        double bound = anet_hessian_gershgorin(sim->lat, fr->x, fr->y, fa, cut, o->work);
        double c = anet_stepper_type_of(sim->stepper)->stability;
        snprintf(extra, sizeof extra, ",%.10g,%.10g,%.10g", lam, bound,
                 c > 0.0 && lam > 0.0 ? c / lam : INFINITY);
    }
    if (o->chatter) {
        size_t k = strlen(extra);
        snprintf(extra + k, sizeof extra - k, ",%d", anet_sim_chatter_count(sim));
    }
    return anet_csv_row(o->csv, err, "%.10g,%.10g,%.12g,%.12g,%.12g,%.12g,%d%s", fr->t,
                        fr->segment->force, fr->rg, fr->rg_a, fr->rg_p, fr->energy, fr->n_on,
                        extra);
}

/* ---- summary.csv: one row per force value ---- */

typedef struct {
    anet_csv *csv;
    const anet_sim *sim;
    double every;
    const anet_segment *seg;
    int64_t last;
    int n, cap;
    double *rg, *rg_a, *rg_p, *energy;
} summary_obs;

static int64_t summary_next(void *ctx, const anet_segment *seg, int64_t from)
{
    summary_obs *o = ctx;
    if (from <= o->last)
        from = o->last + 1;
    double dt = o->sim->dt;
    int64_t k = (int64_t)floor((from - seg->step_average) * dt / o->every) - 1;
    if (k < 0)
        k = 0;
    for (;; k++) {
        int64_t s = seg->step_average + (int64_t)llround(k * o->every / dt);
        if (s > seg->step_end)
            return INT64_MAX;
        if (s >= from)
            return s;
    }
}

static int summary_begin(void *ctx, const anet_segment *seg, anet_error *err)
{
    (void)err;
    summary_obs *o = ctx;
    o->seg = seg;
    o->n = 0;
    o->last = seg->step_begin - 1;
    return ANET_OK;
}

static int summary_observe(void *ctx, const anet_frame *fr, anet_error *err)
{
    summary_obs *o = ctx;
    o->last = fr->step;
    if (o->n == o->cap) {
        int cap = o->cap ? 2 * o->cap : 1024;
        double **arr[4] = {&o->rg, &o->rg_a, &o->rg_p, &o->energy};
        for (int i = 0; i < 4; i++) {
            double *p = realloc(*arr[i], (size_t)cap * sizeof **arr[i]);
            if (p == NULL)
                return anet_error_set(err, ANET_ENOMEM, "summary: out of memory");
            *arr[i] = p;
        }
        o->cap = cap;
    }
    o->rg[o->n] = fr->rg;
    o->rg_a[o->n] = fr->rg_a;
    o->rg_p[o->n] = fr->rg_p;
    o->energy[o->n] = fr->energy;
    o->n++;
    return ANET_OK;
}

static double mean_of(const double *v, int n)
{
    double s = 0.0;
    for (int i = 0; i < n; i++)
        s += v[i];
    return n > 0 ? s / n : NAN;
}

static int summary_end(void *ctx, const anet_frame *fr, anet_error *err)
{
    summary_obs *o = ctx;
    const anet_segment *seg = fr->segment;
    double dt = o->sim->dt;
    /* a force value the run stopped in ends at the stop, its averages over
     * the samples taken (nan when none were) */
    return anet_csv_row(o->csv, err, "%d,%.10g,%.10g,%.10g,%.12g,%.6g,%.12g,%.12g,%.12g,%.12g,%d",
                        seg->stage, seg->force, seg->step_begin * dt,
                        (fr->partial ? fr->step : seg->step_end) * dt, mean_of(o->rg, o->n),
                        anet_block_sem(o->rg, o->n), mean_of(o->rg_a, o->n), mean_of(o->rg_p, o->n),
                        mean_of(o->energy, o->n), fr->d_pl, fr->partial);
}

/* ---- state.csv and <stem>_links.csv at the `at` times ---- */

typedef struct {
    anet_csv *nodes, *links;
    const anet_sim *sim;
    int n;
    int64_t steps[ANET_MAX_STATE_TIMES];
    int64_t last;
} state_obs;

static int64_t state_next(void *ctx, const anet_segment *seg, int64_t from)
{
    (void)seg;
    state_obs *o = ctx;
    int64_t best = INT64_MAX;
    for (int i = 0; i < o->n; i++)
        if (o->steps[i] >= from && o->steps[i] > o->last && o->steps[i] < best)
            best = o->steps[i];
    return best;
}

static int state_observe(void *ctx, const anet_frame *fr, anet_error *err)
{
    state_obs *o = ctx;
    o->last = fr->step;
    const anet_sim *sim = o->sim;
    const anet_lattice *lat = sim->lat;
    int rc = ANET_OK;
    for (int i = 0; i < lat->n_nodes && rc == ANET_OK; i++)
        rc = anet_csv_row(o->nodes, err, "%.10g,%d,%d,%d,%.15g,%.15g,%.12g,%d", fr->t, i,
                          i % lat->cols, i / lat->cols, fr->x[i], fr->y[i], fr->sigma_mean[i],
                          sim->node_active[i]);
    const unsigned char *on = anet_switching_states(sim->sw);
    for (int s = 0, bond = 0, link = 0; s < lat->n_slots && rc == ANET_OK; s++) {
        if (lat->slot_kind[s] == ANET_SLOT_PAD)
            continue;
        if (lat->slot_kept[s]) {
            int act = sim->slot_active[s];
            rc = anet_csv_row(o->links, err, "%.10g,%d,%d,%d,%d,%d", fr->t, bond, lat->slot_a[s],
                              lat->slot_b[s], act, act ? on[link] : 0);
            link += act;
        }
        bond++;
    }
    return rc;
}

/* ---- switches.csv: every switch of the first links active links ---- */

typedef struct {
    anet_csv *csv;
    int links;  /* the links recorded: 0 .. links - 1 */
    int failed; /* a row could not be written: the error, kept for the close */
    anet_error error;
    char *buf; /* a step's rows */
    size_t cap;
} switches_obs;

static int by_link(const void *a, const void *b)
{
    const int x = *(const int *)a, y = *(const int *)b;
    return (x > y) - (x < y);
}

/* The sim's switched hook: a row "t,link,on" per recorded link that
 * changed, in the order of the links (the switching's own order within a
 * step is not kept across a resume), the step's rows written at once. */
static void switches_log(void *ctx, const anet_sim *sim, const int *links, int n)
{
    switches_obs *o = ctx;
    if (o->failed)
        return;
    const size_t need = (size_t)n * (64 + sizeof(int));
    if (need > o->cap) {
        char *grown = realloc(o->buf, need);
        if (grown == NULL) {
            o->failed = 1;
            anet_error_set(&o->error, ANET_ENOMEM, "out of memory");
            return;
        }
        o->buf = grown;
        o->cap = need;
    }
    int *mine = (int *)(void *)o->buf, m = 0;
    for (int c = 0; c < n; c++)
        if (links[c] < o->links)
            mine[m++] = links[c];
    if (m == 0)
        return;
    qsort(mine, (size_t)m, sizeof *mine, by_link);
    const unsigned char *on = anet_switching_states(sim->sw);
    const double t = (double)anet_switching_step(sim->sw) * sim->dt;
    char *text = o->buf + (size_t)n * sizeof(int);
    const size_t room = o->cap - (size_t)n * sizeof(int);
    size_t k = 0;
    for (int c = 0; c < m; c++)
        k += (size_t)snprintf(text + k, room - k, "%.10g,%d,%d\n", t, mine[c], on[mine[c]] ? 1 : 0);
    if (anet_csv_text(o->csv, text, k, &o->error) != ANET_OK)
        o->failed = 1;
}

struct run_outputs {
    series_obs obs;
    summary_obs sum;
    state_obs st;
    switches_obs sw;
    run_trajectory *traj;
};

/* A CSV opened fresh with its header, or resumed at the place the
 * checkpoint section r gives. */
static anet_csv *open_csv(const char *path, const char *header, anet_blob_in *r, anet_error *err)
{
    if (r == NULL)
        return anet_csv_open(path, header, err);
    anet_csv_cursor at;
    at.size = anet_blob_get_i64(r);
    at.crc = anet_blob_get_u32(r);
    if (r->failed || at.size < 0) {
        anet_error_set(err, ANET_EINPUT, "%s: the checkpoint has no place of it", path);
        return NULL;
    }
    return anet_csv_resume(path, &at, err);
}

static void save_cursor(anet_blob *b, const anet_csv_cursor *at)
{
    anet_blob_i64(b, at->size);
    anet_blob_u32(b, (uint32_t)at->crc);
}

/* The checkpoint's section tag into *r (NULL when not resuming);
 * ANET_EINPUT naming it when missing. */
static int ck_section(const void *ck, size_t ck_n, const char *tag, const char *name,
                      anet_blob_in *r, anet_blob_in **rp, anet_error *err)
{
    *rp = NULL;
    if (ck == NULL)
        return ANET_OK;
    if (!anet_blob_section(ck, ck_n, tag, r))
        return anet_error_set(err, ANET_EINPUT, "%s: corrupt checkpoint: no section '%s'", name,
                              tag);
    *rp = r;
    return ANET_OK;
}

static int bad_section(const char *name, const char *tag, anet_error *err)
{
    return anet_error_set(err, ANET_EINPUT,
                          "%s: checkpoint section '%s' does not fit the scene's outputs", name,
                          tag);
}

static int open_observables(run_outputs *ro, const anet_scene *scene, const anet_sim *sim,
                            const char *dir, anet_blob_in *r, const char *name, anet_observer *obs,
                            int *n_obs, anet_error *err)
{
    const anet_scene_outputs *out = &scene->outputs;
    series_obs *o = &ro->obs;
    char path[1100];
    out_path(path, sizeof path, dir, out->observables.file);
    o->stability = out->stability;
    o->chatter = out->chatter;
    if (o->stability && (o->work = malloc((size_t)sim->lat->n_nodes * sizeof *o->work)) == NULL)
        return anet_error_set(err, ANET_ENOMEM, "out of memory");
    if (r != NULL) {
        o->last = anet_blob_get_i64(r);
        if (r->failed || o->last < -1 || o->last > sim->step)
            return bad_section(name, "OBSV", err);
    }
    char header[160];
    snprintf(header, sizeof header, "t,force,rg,rg_a,rg_p,energy,n_on%s%s",
             o->stability ? ",lambda_max,lambda_bound,dt_max" : "", o->chatter ? ",n_chatter" : "");
    if ((o->csv = open_csv(path, header, r, err)) == NULL)
        return err->status;
    if (r != NULL && anet_blob_left(r) != 0)
        return bad_section(name, "OBSV", err);
    obs[(*n_obs)++] = (anet_observer){
        o, ANET_NEED_RG | ANET_NEED_ENERGY, observables_next, observables_observe, NULL, 0, NULL};
    return ANET_OK;
}

/* The samples of the force value being averaged, from a checkpoint. */
static int restore_samples(summary_obs *o, anet_blob_in *r)
{
    uint32_t n = anet_blob_get_u32(r);
    if (r->failed || (uint64_t)n * 32 > anet_blob_left(r))
        return 0;
    o->cap = n > 0 ? (int)n : 1;
    double **arr[4] = {&o->rg, &o->rg_a, &o->rg_p, &o->energy};
    for (int i = 0; i < 4; i++) {
        if ((*arr[i] = malloc((size_t)o->cap * sizeof **arr[i])) == NULL)
            return 0;
        anet_blob_get_f64s(r, *arr[i], n);
    }
    o->n = (int)n;
    return !r->failed;
}

static int open_summary(run_outputs *ro, const anet_scene *scene, const anet_sim *sim,
                        const char *dir, anet_blob_in *r, const char *name, anet_observer *obs,
                        int *n_obs, anet_error *err)
{
    const anet_scene_outputs *out = &scene->outputs;
    summary_obs *o = &ro->sum;
    o->sim = sim;
    o->every = out->summary.every;
    char path[1100];
    out_path(path, sizeof path, dir, out->summary.file);
    if (r != NULL) {
        o->last = anet_blob_get_i64(r);
        if (r->failed || o->last > sim->step || !restore_samples(o, r))
            return bad_section(name, "SUMM", err);
        o->seg = &sim->segments[sim->run_segment];
    }
    o->csv = open_csv(
        path,
        "stage,force,t_start,t_end,rg_mean,rg_sem,rg_a_mean,rg_p_mean,energy_mean,d_pl,partial", r,
        err);
    if (o->csv == NULL)
        return err->status;
    if (r != NULL && anet_blob_left(r) != 0)
        return bad_section(name, "SUMM", err);
    obs[(*n_obs)++] = (anet_observer){o,
                                      ANET_NEED_RG | ANET_NEED_ENERGY,
                                      summary_next,
                                      summary_observe,
                                      summary_begin,
                                      ANET_NEED_DPL,
                                      summary_end};
    return ANET_OK;
}

static int open_state(run_outputs *ro, const anet_scene *scene, const anet_sim *sim,
                      const char *dir, anet_blob_in *r, const char *name, anet_observer *obs,
                      int *n_obs, anet_error *err)
{
    const anet_scene_outputs *out = &scene->outputs;
    state_obs *o = &ro->st;
    o->sim = sim;
    o->last = -1;
    for (int i = 0; i < out->state.n_at; i++)
        o->steps[o->n++] =
            out->state.at[i] < 0 ? sim->total_steps : anet_sim_time_to_step(sim, out->state.at[i]);
    if (r != NULL) {
        o->last = anet_blob_get_i64(r);
        if (r->failed || o->last < -1 || o->last > sim->step)
            return bad_section(name, "STAT", err);
    }
    char path[1100], lpath[1200];
    out_path(path, sizeof path, dir, out->state.file);
    size_t len = strlen(path);
    if (len > 4 && strcmp(path + len - 4, ".csv") == 0)
        snprintf(lpath, sizeof lpath, "%.*s_links.csv", (int)(len - 4), path);
    else
        snprintf(lpath, sizeof lpath, "%s_links.csv", path);
    if ((o->nodes = open_csv(path, "t,node,i,j,x,y,sigma_mean,active", r, err)) == NULL ||
        (o->links = open_csv(lpath, "t,bond,a,b,active,on", r, err)) == NULL)
        return err->status;
    if (r != NULL && anet_blob_left(r) != 0)
        return bad_section(name, "STAT", err);
    obs[(*n_obs)++] =
        (anet_observer){o, ANET_NEED_STRESS, state_next, state_observe, NULL, 0, NULL};
    return ANET_OK;
}

/* switches.csv, its first rows the states at t = 0 of the links it records. */
static int open_switches(run_outputs *ro, const anet_scene *scene, const anet_sim *sim,
                         const char *dir, anet_blob_in *r, const char *name, anet_error *err)
{
    const anet_scene_switches *w = &scene->outputs.switches;
    switches_obs *o = &ro->sw;
    o->links = w->links == 0 || w->links > sim->n_links ? sim->n_links : w->links;
    char path[1100];
    out_path(path, sizeof path, dir, w->file);
    if ((o->csv = open_csv(path, "t,link,on", r, err)) == NULL)
        return err->status;
    if (r != NULL)
        return anet_blob_left(r) != 0 ? bad_section(name, "SWCH", err) : ANET_OK;
    const unsigned char *on = anet_switching_states(sim->sw);
    int rc = ANET_OK;
    for (int l = 0; l < o->links && rc == ANET_OK; l++)
        rc = anet_csv_row(o->csv, err, "%.10g,%d,%d",
                          (double)anet_switching_step(sim->sw) * sim->dt, l, on[l] ? 1 : 0);
    return rc;
}

void run_outputs_switch_hook(run_outputs *ro, anet_sim_hooks *h)
{
    if (ro != NULL && ro->sw.csv != NULL) {
        h->switched = switches_log;
        h->switched_ctx = &ro->sw;
    }
}

int run_outputs_open(run_outputs **out, const anet_scene *scene, const anet_sim *sim,
                     const char *dir, const void *ck, size_t ck_n, const char *ck_name,
                     anet_observer *obs, int *n_obs, anet_error *err)
{
    const anet_scene_outputs *so = &scene->outputs;
    run_outputs *ro = *out = calloc(1, sizeof *ro);
    if (ro == NULL)
        return anet_error_set(err, ANET_ENOMEM, "out of memory");
    ro->obs = (series_obs){NULL, sim, so->observables.every, -1, 0, 0, NULL};
    anet_blob_in sec, *r;
    int rc = ANET_OK;
    if (so->observables.enabled &&
        (rc = ck_section(ck, ck_n, "OBSV", ck_name, &sec, &r, err)) == ANET_OK)
        rc = open_observables(ro, scene, sim, dir, r, ck_name, obs, n_obs, err);
    if (rc == ANET_OK && so->summary.enabled &&
        (rc = ck_section(ck, ck_n, "SUMM", ck_name, &sec, &r, err)) == ANET_OK)
        rc = open_summary(ro, scene, sim, dir, r, ck_name, obs, n_obs, err);
    if (rc == ANET_OK && so->state.enabled &&
        (rc = ck_section(ck, ck_n, "STAT", ck_name, &sec, &r, err)) == ANET_OK)
        rc = open_state(ro, scene, sim, dir, r, ck_name, obs, n_obs, err);
    if (rc == ANET_OK && so->switches.enabled &&
        (rc = ck_section(ck, ck_n, "SWCH", ck_name, &sec, &r, err)) == ANET_OK)
        rc = open_switches(ro, scene, sim, dir, r, ck_name, err);
    if (rc == ANET_OK && so->trajectory.enabled &&
        (rc = ck_section(ck, ck_n, "TRAJ", ck_name, &sec, &r, err)) == ANET_OK &&
        (rc = run_trajectory_open(&ro->traj, scene, sim, dir, r, ck_name, &obs[*n_obs], err)) ==
            ANET_OK)
        ++*n_obs;
    return rc;
}

int run_outputs_checkpoint(run_outputs *ro, anet_blob *b, anet_error *err)
{
    anet_csv_cursor at;
    int rc = ANET_OK;
    if (ro->obs.csv != NULL && (rc = anet_csv_sync(ro->obs.csv, &at, err)) == ANET_OK) {
        anet_blob_begin(b, "OBSV");
        anet_blob_i64(b, ro->obs.last);
        save_cursor(b, &at);
        anet_blob_end(b);
    }
    const summary_obs *s = &ro->sum;
    if (rc == ANET_OK && s->csv != NULL && (rc = anet_csv_sync(s->csv, &at, err)) == ANET_OK) {
        anet_blob_begin(b, "SUMM");
        anet_blob_i64(b, s->last);
        anet_blob_u32(b, (uint32_t)s->n);
        anet_blob_f64s(b, s->rg, (size_t)s->n);
        anet_blob_f64s(b, s->rg_a, (size_t)s->n);
        anet_blob_f64s(b, s->rg_p, (size_t)s->n);
        anet_blob_f64s(b, s->energy, (size_t)s->n);
        save_cursor(b, &at);
        anet_blob_end(b);
    }
    anet_csv_cursor links;
    if (rc == ANET_OK && ro->st.nodes != NULL &&
        (rc = anet_csv_sync(ro->st.nodes, &at, err)) == ANET_OK &&
        (rc = anet_csv_sync(ro->st.links, &links, err)) == ANET_OK) {
        anet_blob_begin(b, "STAT");
        anet_blob_i64(b, ro->st.last);
        save_cursor(b, &at);
        save_cursor(b, &links);
        anet_blob_end(b);
    }
    if (rc == ANET_OK && ro->sw.failed)
        rc = err != NULL ? (*err = ro->sw.error, ro->sw.error.status) : ro->sw.error.status;
    if (rc == ANET_OK && ro->sw.csv != NULL &&
        (rc = anet_csv_sync(ro->sw.csv, &at, err)) == ANET_OK) {
        anet_blob_begin(b, "SWCH");
        save_cursor(b, &at);
        anet_blob_end(b);
    }
    if (rc == ANET_OK && ro->traj != NULL)
        rc = run_trajectory_checkpoint(ro->traj, b, err);
    return rc;
}

int run_outputs_close(run_outputs *ro, anet_error *err)
{
    if (ro == NULL)
        return ANET_OK;
    int rc = anet_csv_close(ro->obs.csv, err);
    rc |= anet_csv_close(ro->sum.csv, err);
    rc |= anet_csv_close(ro->st.nodes, err);
    rc |= anet_csv_close(ro->st.links, err);
    rc |= run_trajectory_close(ro->traj, err);
    rc |= anet_csv_close(ro->sw.csv, err);
    if (ro->sw.failed && rc == ANET_OK && err != NULL) {
        *err = ro->sw.error;
        rc = ro->sw.error.status;
    }
    free(ro->sw.buf);
    free(ro->obs.work);
    free(ro->sum.rg);
    free(ro->sum.rg_a);
    free(ro->sum.rg_p);
    free(ro->sum.energy);
    free(ro);
    return rc != ANET_OK ? err->status : ANET_OK;
}
