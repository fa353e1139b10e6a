#include "run/run.h"

#include "sim/hessian.h"
#include "sim/stepper.h"

#include <dirent.h>
#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>

#include "io/csv.h"
#include "run/images.h"

static void out_path(char *buf, size_t cap, const char *dir, const char *file)
{
    if (file[0] == '/')
        snprintf(buf, cap, "%s", file);
    else
        snprintf(buf, cap, "%s/%s", dir, file);
}

double anet_block_sem(const double *v, int n)
{
    if (n < 2)
        return NAN;
    double *b = malloc((size_t)n * sizeof *b);
    if (b == NULL)
        return NAN;
    memcpy(b, v, (size_t)n * sizeof *b);
    double best = 0.0;
    for (int m = n, level = 0; m >= 2; level++) {
        if (level == 0 || m >= 16) {
            double mean = 0.0, var = 0.0;
            for (int i = 0; i < m; i++)
                mean += b[i];
            mean /= m;
            for (int i = 0; i < m; i++)
                var += (b[i] - mean) * (b[i] - mean);
            double sem = sqrt(var / ((double)m * (m - 1)));
            if (sem > best)
                best = sem;
        }
        int h = m / 2;
        for (int i = 0; i < h; i++)
            b[i] = 0.5 * (b[2 * i] + b[2 * i + 1]);
        m = h;
    }
    free(b);
    return best;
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

/* smallest step llround(k*every/dt) >= from and > last */
static int64_t series_next(const series_obs *o, int64_t from)
{
    if (from <= o->last)
        from = o->last + 1;
    double dt = o->sim->dt;
    int64_t k = (int64_t)floor(from * dt / o->every) - 1;
    if (k < 0)
        k = 0;
    for (;; k++) {
        int64_t s = (int64_t)llround(k * o->every / dt);
        if (s >= from)
            return s > o->sim->total_steps ? INT64_MAX : s;
    }
}

static int64_t observables_next(void *ctx, const anet_segment *seg, int64_t from)
{
    (void)seg;
    return series_next(ctx, from);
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

/* An output time (absolute; < 0: "end") must fall within the run. key names
 * it for the message ("outputs.state.at", "outputs.snapshot.[2].at"). */
static int check_time(const anet_scene *scene, const anet_sim *sim, const char *key, double t,
                      anet_error *err)
{
    if (t >= 0 && anet_sim_time_to_step(sim, t) > sim->total_steps)
        return anet_error_set(err, ANET_EINPUT,
                              "%s: %s: time %g is after the end of the run (t = %g)", scene->source,
                              key, t, sim->total_steps * sim->dt);
    return ANET_OK;
}

/* A dt beyond the method's predicted limit c / lambda_max (worst case at
 * the start) is refused unless dynamics.allow_unstable; rkc has no limit. */
int anet_run_check_stability(const anet_scene *scene, const anet_sim *sim, anet_error *err)
{
    const anet_stepper_type *t = anet_stepper_type_of(sim->stepper);
    if (t->stability <= 0.0 || scene->dynamics.allow_unstable)
        return ANET_OK;
    double lam = 0.0, fmax = 0.0;
    int rc = anet_sim_lambda_worst(sim, 1e-6, &lam, &fmax, err);
    if (rc != ANET_OK || !(lam > 0.0))
        return rc;
    double limit = t->stability / lam;
    if (sim->dt <= limit)
        return ANET_OK;
    return anet_error_set(err, ANET_EINPUT,
                          "%s: dynamics.dt = %g exceeds the stability limit of %s, %.4g / "
                          "lambda_max = %.6g (lambda_max = %.6g at the start, every active link "
                          "ON at f = %g): use dt <= %.6g, a method without the limit "
                          "(dynamics.method = \"rkc\"), or dynamics.allow_unstable = true to run "
                          "it anyway",
                          scene->source, sim->dt, t->name, t->stability, limit, lam, fmax, limit);
}

int anet_run_validate(const anet_scene *scene, const anet_sim *sim, anet_error *err)
{
    const anet_scene_state *st = &scene->outputs.state;
    const anet_scene_movie *mv = &scene->outputs.movie;
    char key[64];
    int rc = ANET_OK;
    for (int i = 0; rc == ANET_OK && st->enabled && i < st->n_at; i++)
        rc = check_time(scene, sim, "outputs.state.at", st->at[i], err);
    if (rc == ANET_OK && mv->enabled)
        rc = check_time(scene, sim, "outputs.movie.from", mv->from, err);
    for (int i = 0; rc == ANET_OK && i < scene->n_heatmaps; i++) {
        snprintf(key, sizeof key, "outputs.heatmap.[%d].at", i);
        rc = check_time(scene, sim, key, scene->heatmaps[i].at, err);
    }
    for (int i = 0; rc == ANET_OK && i < scene->n_snapshots; i++) {
        snprintf(key, sizeof key, "outputs.snapshot.[%d].at", i);
        rc = check_time(scene, sim, key, scene->snapshots[i].at, err);
    }
    return rc;
}

/* Removes the temporaries an earlier run left in dir when it was killed
 * (io/csv.h's "<file>.tmp-<pid>", the movie's too) whose process is gone;
 * a run still going keeps its own. */
static void remove_stale_temporaries(const char *dir)
{
    DIR *d = opendir(dir);
    for (struct dirent *e; d != NULL && (e = readdir(d)) != NULL;) {
        const char *t = strstr(e->d_name, ".tmp-");
        if (t == NULL || t[5] == '\0' || strspn(t + 5, "0123456789") != strlen(t + 5))
            continue;
        long pid = strtol(t + 5, NULL, 10);
        if (pid > 0 && kill((pid_t)pid, 0) != 0 && errno == ESRCH) {
            char path[2048];
            snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
            remove(path);
        }
    }
    if (d != NULL)
        closedir(d);
}

/* DIR/run.status, written whole: what the folder's outputs are. "running"
 * from the start (a run killed outright leaves it so), then "complete",
 * "interrupted: ..." or "failed: ...". */
static int mark(const char *dir, const char *state, const char *why, anet_error *err)
{
    char path[2048];
    snprintf(path, sizeof path, "%s/run.status", dir);
    anet_atomic a;
    int rc = anet_atomic_open(&a, path, err);
    if (rc != ANET_OK)
        return rc;
    fprintf(a.f, "%s%s%s\n", state, why != NULL ? ": " : "", why != NULL ? why : "");
    return anet_atomic_commit(&a, err);
}

static int write_resolved(const anet_scene *scene, const anet_sim *sim, const anet_run_desc *desc,
                          anet_error *err)
{
    char path[1100];
    out_path(path, sizeof path, desc->outdir, "resolved.scene");
    anet_atomic a;
    int rc = anet_atomic_open(&a, path, err);
    if (rc != ANET_OK)
        return rc;
    fprintf(a.f,
            "# Resolved scene written by anet %s: every key, defaults filled in.\n"
            "# source: %s\n# command: %s\n"
            "# seeds: network.seed = %llu, network.jitter_seed = %llu, activity.seed = %llu, "
            "activity.pattern_seed = %llu\n"
            "# built: %d nodes, %d bonds, %d active links (phi = %.6g), %d active nodes; "
            "force kernel %s\n"
            "# reproduce: anet run resolved.scene -o DIR\n",
            ANET_VERSION, scene->source, desc->command_line ? desc->command_line : "",
            (unsigned long long)scene->network.seed, (unsigned long long)scene->network.jitter_seed,
            (unsigned long long)scene->activity.seed,
            (unsigned long long)scene->activity.pattern_seed, sim->lat->n_nodes, sim->lat->n_bonds,
            sim->n_links, sim->lat->n_bonds > 0 ? (double)sim->n_links / sim->lat->n_bonds : 0.0,
            sim->n_active_nodes, anet_forces_kernel(anet_stepper_forces(sim->stepper)));
    if (sim->auto_reason[0] != '\0')
        fprintf(a.f, "# dynamics.method = \"auto\" picked %s at dt = %g: %s\n",
                anet_stepper_type_of(sim->stepper)->name, sim->dt, sim->auto_reason);
    fputc('\n', a.f);
    if (anet_scene_write(scene, a.f) != ANET_OK) {
        anet_atomic_abort(&a);
        return anet_error_set(err, ANET_EIO, "%s: cannot write", path);
    }
    return anet_atomic_commit(&a, err);
}

int anet_run_scene(const anet_scene *scene, anet_sim *sim, const anet_run_desc *desc,
                   anet_error *err)
{
    const anet_scene_outputs *out = &scene->outputs;
    series_obs obs_o = {NULL, sim, out->observables.every, -1, 0, 0, NULL};
    summary_obs sum_o = {0};
    state_obs st_o = {0};
    anet_observer obs[5];
    anet_images *images = NULL;
    int n_obs = 0;
    char path[1100];

    int rc = anet_run_validate(scene, sim, err);
    if (rc == ANET_OK)
        rc = anet_run_check_stability(scene, sim, err);
    if (rc == ANET_OK)
        rc = anet_mkdirs(desc->outdir, err);
    if (rc == ANET_OK)
        remove_stale_temporaries(desc->outdir);
    const int marked = rc == ANET_OK && (rc = mark(desc->outdir, "running", NULL, err)) == ANET_OK;
    /* the images first: their fonts are opened now, so a missing one fails
     * before any other output is created */
    if (rc == ANET_OK && (scene->n_snapshots > 0 || out->movie.enabled || scene->n_heatmaps > 0)) {
        images = anet_images_alloc(scene, sim, desc->outdir, desc->gl_backend, err);
        if (images == NULL)
            rc = err->status;
    }
    if (rc == ANET_OK)
        rc = write_resolved(scene, sim, desc, err);
    if (rc == ANET_OK && out->observables.enabled) {
        out_path(path, sizeof path, desc->outdir, out->observables.file);
        obs_o.stability = scene->outputs.stability;
        obs_o.chatter = scene->outputs.chatter;
        if (obs_o.stability &&
            (obs_o.work = malloc((size_t)sim->lat->n_nodes * sizeof *obs_o.work)) == NULL)
            rc = anet_error_set(err, ANET_ENOMEM, "out of memory");
        char header[160];
        snprintf(header, sizeof header, "t,force,rg,rg_a,rg_p,energy,n_on%s%s",
                 obs_o.stability ? ",lambda_max,lambda_bound,dt_max" : "",
                 obs_o.chatter ? ",n_chatter" : "");
        if (rc == ANET_OK)
            obs_o.csv = anet_csv_open(path, header, err);
        if (obs_o.csv == NULL)
            rc = err->status;
        else
            obs[n_obs++] = (anet_observer){&obs_o,
                                           ANET_NEED_RG | ANET_NEED_ENERGY,
                                           observables_next,
                                           observables_observe,
                                           NULL,
                                           0,
                                           NULL};
    }
    if (rc == ANET_OK && out->summary.enabled) {
        sum_o.sim = sim;
        sum_o.every = out->summary.every;
        out_path(path, sizeof path, desc->outdir, out->summary.file);
        sum_o.csv = anet_csv_open(
            path,
            "stage,force,t_start,t_end,rg_mean,rg_sem,rg_a_mean,rg_p_mean,energy_mean,d_pl,partial",
            err);
        if (sum_o.csv == NULL)
            rc = err->status;
        else
            obs[n_obs++] = (anet_observer){&sum_o,        ANET_NEED_RG | ANET_NEED_ENERGY,
                                           summary_next,  summary_observe,
                                           summary_begin, ANET_NEED_DPL,
                                           summary_end};
    }
    if (rc == ANET_OK && out->state.enabled) {
        st_o.sim = sim;
        st_o.last = -1;
        for (int i = 0; i < out->state.n_at; i++)
            st_o.steps[st_o.n++] = out->state.at[i] < 0
                                       ? sim->total_steps
                                       : anet_sim_time_to_step(sim, out->state.at[i]);
        out_path(path, sizeof path, desc->outdir, out->state.file);
        st_o.nodes = anet_csv_open(path, "t,node,i,j,x,y,sigma_mean,active", err);
        char lpath[1200];
        size_t len = strlen(path);
        if (len > 4 && strcmp(path + len - 4, ".csv") == 0)
            snprintf(lpath, sizeof lpath, "%.*s_links.csv", (int)(len - 4), path);
        else
            snprintf(lpath, sizeof lpath, "%s_links.csv", path);
        if (st_o.nodes != NULL)
            st_o.links = anet_csv_open(lpath, "t,bond,a,b,active,on", err);
        if (st_o.nodes == NULL || st_o.links == NULL)
            rc = err->status;
        else
            obs[n_obs++] =
                (anet_observer){&st_o, ANET_NEED_STRESS, state_next, state_observe, NULL, 0, NULL};
    }
    if (rc == ANET_OK && images != NULL) {
        obs[n_obs++] = anet_images_observer(images);
        if (scene->n_heatmaps > 0)
            obs[n_obs++] = anet_images_heat_observer(images);
    }
    if (rc == ANET_OK)
        rc = anet_sim_run(sim, obs, n_obs, desc->progress, desc->progress_ctx, err);
    if (rc == ANET_OK) {
        rc = anet_images_finish(images, err);
    } else if (rc == ANET_EINTR) { /* interrupted: the movie so far, playable */
        anet_error e;
        anet_error_reset(&e);
        anet_images_finish(images, &e);
    }
    anet_images_free(images);
    int rc2 = anet_csv_close(obs_o.csv, err);
    rc2 |= anet_csv_close(sum_o.csv, err);
    rc2 |= anet_csv_close(st_o.nodes, err);
    rc2 |= anet_csv_close(st_o.links, err);
    free(obs_o.work);
    free(sum_o.rg);
    free(sum_o.rg_a);
    free(sum_o.rg_p);
    free(sum_o.energy);
    if (rc == ANET_OK && rc2 != ANET_OK)
        rc = err->status;
    if (marked) {
        anet_error scratch;
        anet_error_reset(&scratch);
        mark(desc->outdir,
             rc == ANET_OK      ? "complete"
             : rc == ANET_EINTR ? "interrupted"
                                : "failed",
             rc == ANET_OK ? NULL : err->text, &scratch);
    }
    return rc;
}
