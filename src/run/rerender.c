#include "run/rerender.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io/csv.h"
#include "io/extxyz.h"
#include "io/h5md.h"
#include "run/images.h"
#include "run/trajectory.h"
#include "sim/lattice.h"

/* A frame kept from the reader: its step, force and the state drawn. */
typedef struct {
    int valid;
    int64_t step;
    double force;
    double *x, *y;
    unsigned char *on;
} kept;

/* The bonds file beside the trajectory against the scene's network: the
 * same bonds, in the same order, the same active ones. */
static int check_bonds(const anet_sim *sim, const char *traj, anet_error *err)
{
    char path[1200], line[256];
    run_trajectory_bonds_path(traj, path, sizeof path);
    FILE *f = fopen(path, "r");
    if (f == NULL)
        return anet_error_set(err, ANET_EINPUT,
                              "%s: cannot open the trajectory's bonds file %s: it is needed to "
                              "check the trajectory is of the scene's network",
                              traj, path);
    const anet_lattice *lat = sim->lat;
    int rc = ANET_OK, ln = 1;
    if (fgets(line, sizeof line, f) == NULL || strncmp(line, "bond,a,b,active,link", 20) != 0)
        rc =
            anet_error_set(err, ANET_EINPUT, "%s:1: not a bonds file (bond,a,b,active,link)", path);
    for (int s = 0, bond = 0; rc == ANET_OK && s < lat->n_slots; s++) {
        if (lat->slot_kind[s] == ANET_SLOT_PAD)
            continue;
        if (lat->slot_kept[s]) {
            int b, a, c, act, link;
            ln++;
            if (fgets(line, sizeof line, f) == NULL ||
                sscanf(line, "%d,%d,%d,%d,%d", &b, &a, &c, &act, &link) != 5)
                rc = anet_error_set(err, ANET_EINPUT,
                                    "%s:%d: the bonds end, or a row is not bond,a,b,active,link, "
                                    "before the scene's network does: another network",
                                    path, ln);
            else if (b != bond || a != lat->slot_a[s] || c != lat->slot_b[s] ||
                     act != sim->slot_active[s])
                rc = anet_error_set(err, ANET_EINPUT,
                                    "%s:%d: bond %d joins %d and %d (active %d); in the scene's "
                                    "network bond %d joins %d and %d (active %d): the trajectory "
                                    "is of another network (another scene, seed or dilution)",
                                    path, ln, b, a, c, act, bond, lat->slot_a[s], lat->slot_b[s],
                                    sim->slot_active[s]);
        }
        bond++;
    }
    if (rc == ANET_OK && fgets(line, sizeof line, f) != NULL)
        rc = anet_error_set(err, ANET_EINPUT,
                            "%s:%d: more bonds than the scene's network has: another network", path,
                            ln + 1);
    fclose(f);
    return rc;
}

/* A frame as either reader gives it; where names it in messages. */
typedef struct {
    char where[1300];
    int n;
    int64_t step;
    double time, force;
    const double *x, *y;
    const char *links_on;    /* extended XYZ: "+" ON, "-" OFF per active link */
    const unsigned char *on; /* H5MD: 1 ON, 0 OFF per active link (as many as the network's) */
} src_frame;

/* The trajectory being read: extended XYZ or H5MD. */
typedef struct {
    const char *path;
    anet_xyz_reader *xyz;
    anet_h5md *h5;
    int64_t next; /* H5MD: the next frame */
} source;

/* Whether the file at path starts with HDF5's signature. */
static int is_hdf5(const char *path)
{
    unsigned char sig[8] = {0};
    FILE *f = fopen(path, "rb");
    if (f == NULL)
        return 0;
    size_t got = fread(sig, 1, sizeof sig, f);
    fclose(f);
    return got == sizeof sig && memcmp(sig, "\x89HDF\r\n\x1a\n", 8) == 0;
}

/* Opens the trajectory desc names and checks it is of the scene's network
 * (extended XYZ: its bonds file; H5MD: its connectivity). */
static int source_open(source *src, const anet_scene *scene, const anet_sim *sim, const char *path,
                       anet_error *err)
{
    *src = (source){.path = path};
    if (!is_hdf5(path)) {
        int rc = check_bonds(sim, path, err);
        if (rc == ANET_OK && (src->xyz = anet_xyz_open(path, err)) == NULL)
            rc = err->status;
        return rc;
    }
    run_h5md_layout l;
    int rc = run_h5md_layout_make(&l, scene, sim, 0, err);
    if (rc == ANET_OK && (src->h5 = anet_h5md_open_read(path, &l.d, err)) == NULL)
        rc = err->status;
    run_h5md_layout_free(&l);
    return rc;
}

/* *f with the values both readers give (no link states yet). */
static void frame_of(src_frame *f, int n, int64_t step, double time, double force, const double *x,
                     const double *y)
{
    *f = (src_frame){.n = n, .step = step, .time = time, .force = force, .x = x, .y = y};
}

/* The next frame into *f: 1, 0 at the end, or -1 with err set. */
static int source_next(source *src, src_frame *f, anet_error *err)
{
    if (src->xyz != NULL) {
        anet_xyz_frame fr;
        int got = anet_xyz_next(src->xyz, &fr, err);
        if (got <= 0)
            return got;
        frame_of(f, fr.n, fr.step, fr.time, fr.force, fr.x, fr.y);
        f->links_on = fr.links_on;
        snprintf(f->where, sizeof f->where, "%s:%d", src->path, fr.line);
        return 1;
    }
    if (src->next >= anet_h5md_frames(src->h5))
        return 0;
    anet_h5md_frame fr;
    if (anet_h5md_read(src->h5, src->next, &fr, err) != ANET_OK)
        return -1;
    frame_of(f, -1, fr.step, fr.time, fr.force, fr.x, fr.y);
    f->on = fr.on;
    snprintf(f->where, sizeof f->where, "%s: frame %lld", src->path, (long long)src->next);
    src->next++;
    return 1;
}

static void source_close(source *src)
{
    anet_xyz_close(src->xyz);
    anet_h5md_close(src->h5, NULL);
}

/* Copies frame fr into k, checked against the network (an H5MD reader
 * has checked its size and links already: n < 0). */
static int keep(const anet_sim *sim, const src_frame *fr, kept *k, anet_error *err)
{
    const int n = sim->lat->n_nodes;
    if (fr->n >= 0 && fr->n != n)
        return anet_error_set(err, ANET_EINPUT,
                              "%s: a frame of %d nodes; the scene's network has %d", fr->where,
                              fr->n, n);
    if (fr->n >= 0 && (fr->links_on == NULL || strlen(fr->links_on) != (size_t)sim->n_links))
        return anet_error_set(err, ANET_EINPUT,
                              "%s: links_on holds %zu links; the scene's network has %d active "
                              "links",
                              fr->where, fr->links_on ? strlen(fr->links_on) : 0, sim->n_links);
    int64_t step = fr->step >= 0        ? fr->step
                   : isfinite(fr->time) ? anet_sim_time_to_step(sim, fr->time)
                                        : -1;
    if (step < 0 || step > sim->total_steps || (k->valid && step <= k->step))
        return anet_error_set(err, ANET_EINPUT,
                              "%s: a frame at step %lld: frames must come in order, within "
                              "the scene's run (steps 0 to %lld; Time or step missing?)",
                              fr->where, (long long)step, (long long)sim->total_steps);
    memcpy(k->x, fr->x, (size_t)n * sizeof *k->x);
    memcpy(k->y, fr->y, (size_t)n * sizeof *k->y);
    for (int l = 0; l < sim->n_links; l++)
        k->on[l] = fr->on != NULL ? fr->on[l] != 0 : fr->links_on[l] == '+';
    k->step = step;
    k->force = fr->force;
    k->valid = 1;
    return ANET_OK;
}

/* The force value a run observes step s in: the first holding it (a step
 * that ends one value and begins the next is observed as the end of the
 * first, as anet_sim_run does). */
static const anet_segment *segment_at(const anet_sim *sim, int64_t s)
{
    for (int k = 0; k < sim->n_segments; k++)
        if (sim->segments[k].step_end >= s)
            return &sim->segments[k];
    return &sim->segments[sim->n_segments - 1];
}

/* The simulation set to kept frame k at step s. */
static void apply(anet_sim *sim, const kept *k, const anet_segment *seg, int64_t s)
{
    const int n = sim->lat->n_nodes;
    memcpy(sim->x, k->x, (size_t)n * sizeof *sim->x);
    memcpy(sim->y, k->y, (size_t)n * sizeof *sim->y);
    anet_switching_set_states(sim->sw, k->on);
    anet_sim_set_force(sim, isfinite(k->force) ? k->force : seg->force);
    sim->step = s;
}

int anet_rerender(const anet_scene *scene, anet_sim *sim, anet_rerender_desc *desc, anet_error *err)
{
    desc->inexact = 0;
    desc->worst_gap = 0.0;
    desc->frames_read = 0;
    if (scene->n_snapshots == 0 && scene->n_heatmaps == 0 && !scene->outputs.movie.enabled)
        return anet_error_set(err, ANET_EINPUT,
                              "%s: no pictures to draw: the scene has no outputs.snapshot, "
                              "outputs.heatmap or outputs.movie",
                              scene->source);
    source src;
    int rc = source_open(&src, scene, sim, desc->trajectory, err);
    if (rc == ANET_OK)
        rc = anet_mkdirs(desc->outdir, err);
    const int n = sim->lat->n_nodes, nl = sim->n_links > 0 ? sim->n_links : 1;
    kept a = {0}, b = {0}, *prev = &a, *next = &b;
    for (kept *k = &a; k != NULL; k = k == &a ? &b : NULL) {
        k->x = malloc((size_t)n * sizeof *k->x);
        k->y = malloc((size_t)n * sizeof *k->y);
        k->on = malloc((size_t)nl);
    }
    anet_images *im = NULL;
    src_frame fr;
    if (!a.x || !a.y || !a.on || !b.x || !b.y || !b.on)
        rc = anet_error_set(err, ANET_ENOMEM, "out of memory");
    if (rc == ANET_OK &&
        (im = anet_images_alloc(scene, sim, desc->outdir, desc->gl_backend, err)) == NULL)
        rc = err->status;
    int got = 0;
    if (rc == ANET_OK && (got = source_next(&src, &fr, err)) <= 0)
        rc = got < 0 ? err->status
                     : anet_error_set(err, ANET_EINPUT, "%s: no frames", desc->trajectory);
    if (rc == ANET_OK && (rc = keep(sim, &fr, next, err)) == ANET_OK)
        desc->frames_read = 1;
    anet_observer obs[2];
    int n_obs = 0;
    if (rc == ANET_OK) {
        obs[n_obs++] = anet_images_observer(im);
        if (scene->n_heatmaps > 0)
            obs[n_obs++] = anet_images_heat_observer(im);
    }
    for (int64_t from = 0; rc == ANET_OK;) {
        const anet_segment *seg = segment_at(sim, from);
        int64_t s = INT64_MAX;
        for (int i = 0; i < n_obs; i++) {
            int64_t w = obs[i].next_step(obs[i].ctx, seg, from);
            s = w < s ? w : s;
        }
        if (s == INT64_MAX)
            break;
        /* the frames around s: prev before it, next at or after it */
        while (rc == ANET_OK && got > 0 && next->step < s) {
            kept *t = prev;
            prev = next;
            next = t;
            next->valid = 0;
            if ((got = source_next(&src, &fr, err)) < 0)
                rc = err->status;
            else if (got > 0) {
                next->valid = 1; /* ordered after prev */
                next->step = prev->step;
                rc = keep(sim, &fr, next, err);
                next->valid = rc == ANET_OK;
                desc->frames_read += rc == ANET_OK;
            }
        }
        if (rc != ANET_OK)
            break;
        const kept *k = !next->valid                                       ? prev
                        : !prev->valid || next->step - s <= s - prev->step ? next
                                                                           : prev;
        const int64_t gap = k->step > s ? k->step - s : s - k->step;
        if (gap > 0) {
            desc->inexact++;
            desc->worst_gap = fmax(desc->worst_gap, gap * sim->dt);
        }
        seg = segment_at(sim, s);
        apply(sim, k, seg, s);
        unsigned needs = 0;
        for (int i = 0; i < n_obs; i++)
            if (obs[i].next_step(obs[i].ctx, seg, s) == s)
                needs |= obs[i].needs;
        anet_frame frame;
        rc = anet_sim_frame(sim, needs, seg, &frame, err);
        for (int i = 0; i < n_obs && rc == ANET_OK; i++)
            if (obs[i].next_step(obs[i].ctx, seg, s) == s)
                rc = obs[i].observe(obs[i].ctx, &frame, err);
        from = s + 1;
    }
    if (rc == ANET_OK)
        rc = anet_images_finish(im, err);
    anet_images_free(im);
    source_close(&src);
    free(a.x);
    free(a.y);
    free(a.on);
    free(b.x);
    free(b.y);
    free(b.on);
    return rc;
}
