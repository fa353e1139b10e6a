#include "run/rerender.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io/csv.h"
#include "io/extxyz.h"
#include "run/images.h"
#include "run/trajectory.h"
#include "sim/lattice.h"

/* A frame kept from the reader: its step, force and the state drawn. */
typedef struct {
    int valid;
    int line;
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

/* Copies the reader's frame fr into k, checked against the network. */
static int keep(const anet_sim *sim, const char *traj, const anet_xyz_frame *fr, kept *k,
                anet_error *err)
{
    const int n = sim->lat->n_nodes;
    if (fr->n != n)
        return anet_error_set(err, ANET_EINPUT,
                              "%s:%d: a frame of %d nodes; the scene's network has %d", traj,
                              fr->line, fr->n, n);
    if (fr->links_on == NULL || strlen(fr->links_on) != (size_t)sim->n_links)
        return anet_error_set(err, ANET_EINPUT,
                              "%s:%d: links_on holds %zu links; the scene's network has %d active "
                              "links",
                              traj, fr->line, fr->links_on ? strlen(fr->links_on) : 0,
                              sim->n_links);
    int64_t step = fr->step >= 0        ? fr->step
                   : isfinite(fr->time) ? anet_sim_time_to_step(sim, fr->time)
                                        : -1;
    if (step < 0 || step > sim->total_steps || (k->valid && step <= k->step))
        return anet_error_set(err, ANET_EINPUT,
                              "%s:%d: a frame at step %lld: frames must come in order, within "
                              "the scene's run (steps 0 to %lld; Time or step missing?)",
                              traj, fr->line, (long long)step, (long long)sim->total_steps);
    memcpy(k->x, fr->x, (size_t)n * sizeof *k->x);
    memcpy(k->y, fr->y, (size_t)n * sizeof *k->y);
    for (int l = 0; l < sim->n_links; l++)
        k->on[l] = fr->links_on[l] == '+';
    k->step = step;
    k->line = fr->line;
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
    /* an H5MD file (HDF5's signature) is not one this reader takes */
    unsigned char sig[8] = {0};
    FILE *probe = fopen(desc->trajectory, "rb");
    if (probe != NULL) {
        size_t got = fread(sig, 1, sizeof sig, probe);
        fclose(probe);
        if (got == sizeof sig && memcmp(sig, "\x89HDF\r\n\x1a\n", 8) == 0)
            return anet_error_set(err, ANET_EINPUT,
                                  "%s: an H5MD (HDF5) trajectory: anet render draws from "
                                  "extended XYZ ones; write the run's trajectory with "
                                  "outputs.trajectory.format = \"extxyz\" to draw from it",
                                  desc->trajectory);
    }
    int rc = check_bonds(sim, desc->trajectory, err);
    if (rc == ANET_OK)
        rc = anet_mkdirs(desc->outdir, err);
    if (rc != ANET_OK)
        return rc;
    const int n = sim->lat->n_nodes, nl = sim->n_links > 0 ? sim->n_links : 1;
    kept a = {0}, b = {0}, *prev = &a, *next = &b;
    for (kept *k = &a; k != NULL; k = k == &a ? &b : NULL) {
        k->x = malloc((size_t)n * sizeof *k->x);
        k->y = malloc((size_t)n * sizeof *k->y);
        k->on = malloc((size_t)nl);
    }
    anet_images *im = NULL;
    anet_xyz_reader *r = NULL;
    anet_xyz_frame fr;
    if (!a.x || !a.y || !a.on || !b.x || !b.y || !b.on)
        rc = anet_error_set(err, ANET_ENOMEM, "out of memory");
    if (rc == ANET_OK &&
        (im = anet_images_alloc(scene, sim, desc->outdir, desc->gl_backend, err)) == NULL)
        rc = err->status;
    if (rc == ANET_OK && (r = anet_xyz_open(desc->trajectory, err)) == NULL)
        rc = err->status;
    int got = 0;
    if (rc == ANET_OK && (got = anet_xyz_next(r, &fr, err)) <= 0)
        rc = got < 0 ? err->status
                     : anet_error_set(err, ANET_EINPUT, "%s: no frames", desc->trajectory);
    if (rc == ANET_OK && (rc = keep(sim, desc->trajectory, &fr, next, err)) == ANET_OK)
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
            if ((got = anet_xyz_next(r, &fr, err)) < 0)
                rc = err->status;
            else if (got > 0) {
                next->valid = 1; /* ordered after prev */
                next->step = prev->step;
                rc = keep(sim, desc->trajectory, &fr, next, err);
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
    anet_xyz_close(r);
    free(a.x);
    free(a.y);
    free(a.on);
    free(b.x);
    free(b.y);
    free(b.on);
    return rc;
}
