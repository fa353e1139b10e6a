#include "run/trajectory.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io/csv.h"
#include "io/h5md.h"
#include "run/outputs.h"
#include "sim/lattice.h"

struct run_trajectory {
    const anet_sim *sim;
    double every;
    int stress;
    int64_t last;      /* last step observed; -1: none */
    int64_t frames;    /* frames written */
    anet_csv *xyz;     /* extended XYZ */
    anet_h5md *h5;     /* or H5MD */
    unsigned char *on; /* H5MD: the frame's link states */
    char *buf;         /* a frame's text */
    size_t cap;
    char *links_on; /* n_links + 1 */
};

/* Appends printf-formatted text to the frame's buffer; 0, or -1 when out
 * of memory. */
static int put(run_trajectory *t, size_t *len, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

static int put(run_trajectory *t, size_t *len, const char *fmt, ...)
{
    for (;;) {
        va_list ap;
        va_start(ap, fmt);
        int n = vsnprintf(t->buf + *len, t->cap - *len, fmt, ap);
        va_end(ap);
        if (n < 0)
            return -1;
        if (*len + (size_t)n < t->cap) {
            *len += (size_t)n;
            return 0;
        }
        size_t cap = t->cap * 2;
        while (cap <= *len + (size_t)n)
            cap *= 2;
        char *b = realloc(t->buf, cap);
        if (b == NULL)
            return -1;
        t->buf = b;
        t->cap = cap;
    }
}

static int64_t trajectory_next(void *ctx, const anet_segment *seg, int64_t from)
{
    (void)seg;
    const run_trajectory *t = ctx;
    return run_series_next(t->sim, t->every, t->last, from);
}

static int h5md_observe(run_trajectory *t, const anet_frame *fr, anet_error *err)
{
    const anet_sim *sim = t->sim;
    const unsigned char *on = anet_switching_states(sim->sw);
    for (int l = 0; l < sim->n_links; l++)
        t->on[l] = on[l] != 0;
    anet_h5md_frame f = {.step = fr->step,
                         .time = fr->t,
                         .force = fr->segment->force,
                         .rg = fr->rg,
                         .energy = fr->energy,
                         .n_on = fr->n_on,
                         .x = fr->x,
                         .y = fr->y,
                         .on = t->on};
    if (t->stress) {
        f.sigma_mean = fr->sigma_mean;
        f.sxx = fr->sxx;
        f.syy = fr->syy;
        f.sxy = fr->sxy;
    }
    int rc = anet_h5md_append(t->h5, &f, err);
    if (rc == ANET_OK)
        t->frames++;
    return rc;
}

static int trajectory_observe(void *ctx, const anet_frame *fr, anet_error *err)
{
    run_trajectory *t = ctx;
    const anet_sim *sim = t->sim;
    const int n = sim->lat->n_nodes;
    t->last = fr->step;
    if (t->h5 != NULL)
        return h5md_observe(t, fr, err);
    const unsigned char *on = anet_switching_states(sim->sw);
    for (int l = 0; l < sim->n_links; l++)
        t->links_on[l] = on[l] ? '+' : '-';
    t->links_on[sim->n_links] = '\0';
    size_t len = 0;
    int bad =
        put(t, &len,
            "%d\nProperties=species:S:1:pos:R:3:active:I:1%s Time=%.10g step=%lld "
            "force=%.10g rg=%.12g energy=%.12g n_on=%d pbc=\"F F F\" links_on=\"%s\"\n",
            n, t->stress ? ":sigma_mean:R:1:sxx:R:1:syy:R:1:sxy:R:1" : "", fr->t,
            (long long)fr->step, fr->segment->force, fr->rg, fr->energy, fr->n_on, t->links_on);
    for (int i = 0; i < n && !bad; i++) {
        bad = put(t, &len, "X %.17g %.17g 0 %d", fr->x[i], fr->y[i], sim->node_active[i]);
        if (!bad && t->stress)
            bad = put(t, &len, " %.12g %.12g %.12g %.12g", fr->sigma_mean[i], fr->sxx[i],
                      fr->syy[i], fr->sxy[i]);
        if (!bad)
            bad = put(t, &len, "\n");
    }
    if (bad)
        return anet_error_set(err, ANET_ENOMEM, "trajectory: out of memory");
    int rc = anet_csv_text(t->xyz, t->buf, len, err);
    if (rc == ANET_OK)
        t->frames++;
    return rc;
}

void run_trajectory_bonds_path(const char *path, char *out, size_t cap)
{
    size_t n = strlen(path);
    const char *dot = strrchr(path, '.'), *slash = strrchr(path, '/');
    if (dot != NULL && (slash == NULL || dot > slash))
        n = (size_t)(dot - path);
    snprintf(out, cap, "%.*s_bonds.csv", (int)n, path);
}

/* The network, once: <stem>_bonds.csv beside path. */
static int write_bonds(const anet_sim *sim, const char *path, anet_error *err)
{
    char bpath[1200];
    run_trajectory_bonds_path(path, bpath, sizeof bpath);
    anet_atomic a;
    int rc = anet_atomic_open(&a, bpath, err);
    if (rc != ANET_OK)
        return rc;
    const anet_lattice *lat = sim->lat;
    fprintf(a.f, "bond,a,b,active,link\n");
    for (int s = 0, bond = 0, link = 0; s < lat->n_slots; s++) {
        if (lat->slot_kind[s] == ANET_SLOT_PAD)
            continue;
        if (lat->slot_kept[s]) {
            int act = sim->slot_active[s];
            fprintf(a.f, "%d,%d,%d,%d,%d\n", bond, lat->slot_a[s], lat->slot_b[s], act,
                    act ? link : -1);
            link += act;
        }
        bond++;
    }
    return anet_atomic_commit(&a, err);
}

void run_h5md_layout_free(run_h5md_layout *l)
{
    free(l->ba);
    free(l->bb);
    free(l->la);
    free(l->lb);
    free(l->text);
    *l = (run_h5md_layout){0};
}

int run_h5md_layout_make(run_h5md_layout *l, const anet_scene *scene, const anet_sim *sim,
                         int stress, anet_error *err)
{
    const anet_lattice *lat = sim->lat;
    int nb = lat->n_bonds > 0 ? lat->n_bonds : 1, nl = sim->n_links > 0 ? sim->n_links : 1;
    *l = (run_h5md_layout){0};
    l->ba = malloc((size_t)nb * sizeof *l->ba);
    l->bb = malloc((size_t)nb * sizeof *l->bb);
    l->la = malloc((size_t)nl * sizeof *l->la);
    l->lb = malloc((size_t)nl * sizeof *l->lb);
    l->text = anet_scene_text(scene);
    if (!l->ba || !l->bb || !l->la || !l->lb || !l->text) {
        run_h5md_layout_free(l);
        return anet_error_set(err, ANET_ENOMEM, "out of memory");
    }
    int n_bonds = 0, n_links = 0;
    for (int s = 0; s < lat->n_slots; s++) {
        if (lat->slot_kind[s] == ANET_SLOT_PAD || !lat->slot_kept[s])
            continue;
        l->ba[n_bonds] = lat->slot_a[s];
        l->bb[n_bonds++] = lat->slot_b[s];
        if (sim->slot_active[s]) {
            l->la[n_links] = lat->slot_a[s];
            l->lb[n_links++] = lat->slot_b[s];
        }
    }
    l->d = (anet_h5md_desc){lat->n_nodes, n_bonds,          l->ba,  l->bb,   n_links,      l->la,
                            l->lb,        sim->node_active, stress, sim->dt, ANET_VERSION, l->text};
    return ANET_OK;
}

/* The H5MD trajectory, fresh or resumed at `frames`. */
static int open_h5md(run_trajectory *t, const anet_scene *scene, const char *path, int resume,
                     anet_error *err)
{
    t->on = malloc(t->sim->n_links > 0 ? (size_t)t->sim->n_links : 1);
    if (t->on == NULL)
        return anet_error_set(err, ANET_ENOMEM, "%s: out of memory", path);
    run_h5md_layout l;
    int rc = run_h5md_layout_make(&l, scene, t->sim, t->stress, err);
    if (rc == ANET_OK) {
        t->h5 = resume ? anet_h5md_resume(path, &l.d, t->frames, err)
                       : anet_h5md_create(path, &l.d, err);
        if (t->h5 == NULL)
            rc = err->status;
    }
    run_h5md_layout_free(&l);
    return rc;
}

static int bad_section(const char *ck_name, anet_error *err)
{
    return anet_error_set(err, ANET_EINPUT,
                          "%s: checkpoint section 'TRAJ' does not fit the scene's trajectory",
                          ck_name);
}

int run_trajectory_open(run_trajectory **out, const anet_scene *scene, const anet_sim *sim,
                        const char *dir, anet_blob_in *r, const char *ck_name, anet_observer *obs,
                        anet_error *err)
{
    const anet_scene_trajectory *st = &scene->outputs.trajectory;
    run_trajectory *t = *out = calloc(1, sizeof *t);
    if (t == NULL)
        return anet_error_set(err, ANET_ENOMEM, "out of memory");
    t->sim = sim;
    t->every = st->every;
    t->stress = st->stress;
    t->last = -1;
    t->cap = 65536;
    t->buf = malloc(t->cap);
    t->links_on = malloc((size_t)sim->n_links + 1);
    if (t->buf == NULL || t->links_on == NULL)
        return anet_error_set(err, ANET_ENOMEM, "out of memory");
    char path[1100];
    if (st->file[0] == '/')
        snprintf(path, sizeof path, "%s", st->file);
    else
        snprintf(path, sizeof path, "%s/%s", dir, st->file);
    const int h5 = anet_scene_trajectory_format(st) == ANET_TRAJ_H5MD;
    if (r != NULL) {
        t->last = anet_blob_get_i64(r);
        t->frames = anet_blob_get_i64(r);
        if (r->failed || t->last < -1 || t->last > sim->step || t->frames < 0)
            return bad_section(ck_name, err);
    }
    if (h5) {
        if (r != NULL && anet_blob_left(r) != 0)
            return bad_section(ck_name, err);
        int rc = open_h5md(t, scene, path, r != NULL, err);
        if (rc != ANET_OK)
            return rc;
    } else if (r == NULL) {
        int rc = write_bonds(sim, path, err);
        if (rc != ANET_OK)
            return rc;
        t->xyz = anet_csv_open(path, NULL, err);
    } else {
        anet_csv_cursor at;
        at.size = anet_blob_get_i64(r);
        at.crc = anet_blob_get_u32(r);
        if (r->failed || anet_blob_left(r) != 0 || at.size < 0)
            return bad_section(ck_name, err);
        t->xyz = anet_csv_resume(path, &at, err);
    }
    if (t->xyz == NULL && t->h5 == NULL)
        return err->status;
    unsigned needs = ANET_NEED_RG | ANET_NEED_ENERGY | (t->stress ? ANET_NEED_STRESS : 0);
    *obs = (anet_observer){t, needs, trajectory_next, trajectory_observe, NULL, 0, NULL};
    return ANET_OK;
}

int run_trajectory_checkpoint(run_trajectory *t, anet_blob *b, anet_error *err)
{
    anet_csv_cursor at = {0, 0};
    int rc = t->h5 != NULL ? anet_h5md_sync(t->h5, err) : anet_csv_sync(t->xyz, &at, err);
    if (rc != ANET_OK)
        return rc;
    anet_blob_begin(b, "TRAJ");
    anet_blob_i64(b, t->last);
    anet_blob_i64(b, t->frames);
    if (t->h5 == NULL) { /* H5MD: the frames are its place */
        anet_blob_i64(b, at.size);
        anet_blob_u32(b, (uint32_t)at.crc);
    }
    anet_blob_end(b);
    return ANET_OK;
}

int run_trajectory_close(run_trajectory *t, anet_error *err)
{
    if (t == NULL)
        return ANET_OK;
    int rc = anet_csv_close(t->xyz, err);
    int rc2 = anet_h5md_close(t->h5, err);
    if (rc == ANET_OK)
        rc = rc2;
    free(t->on);
    free(t->buf);
    free(t->links_on);
    free(t);
    return rc;
}
