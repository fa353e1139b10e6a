/* anet info [SCENE] [--set KEY=VALUE]...
 *
 * The scene's network built, not run, and printed as `key: value` lines:
 * the sheet, the method and its stability limits, the run's length, what
 * the run computes, and a warning when dt is beyond the method's limit.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "cli/cli.h"
#include "render/raster.h"
#include "run/images.h"
#include "run/run.h"
#include "sim/hessian.h"
#include "sim/sim.h"
#include "sim/stepper.h"
#include "study/sweep.h"

/* The bound rkc sizes its stages by, in the worst case (every active link
 * ON at fmax); -1 if out of memory. */
static double rkc_bound(const anet_sim *sim, double fmax)
{
    const anet_lattice *lat = sim->lat;
    double *fa = calloc((size_t)(lat->n_slots > 0 ? lat->n_slots : 1), sizeof *fa);
    double *work = malloc((size_t)lat->n_nodes * sizeof *work);
    double rho = -1.0;
    if (fa != NULL && work != NULL) {
        for (int l = 0; l < sim->n_links; l++)
            fa[sim->link_slot[l]] = fmax;
        rho = anet_hessian_gershgorin(lat, sim->x, sim->y, fa, sim->scene->activity.cutoff, work);
    }
    free(fa);
    free(work);
    return rho;
}

/* What folding does to each method, before the run (sim.h,
 * anet_sim_fold_lambda): printed when the protocol's largest force pulls ON
 * bonds to the soft length (f > K b - cutoff). */
static void fold_prediction(const anet_sim *sim, double fmax, double lam, double lam_s)
{
    const double ls = sim->scene->activity.cutoff, dt = sim->dt;
    const double lf = anet_sim_fold_lambda(fmax, ls);
    if (!(lf > 0.0))
        return;
    if (ls > 0.0)
        printf("collapse: f_max = %g > K b - cutoff = %g: ON active links are pulled below the "
               "soft length %g (an isolated ON bond rests at L* = %.3g b), the sheet folds and "
               "its stiffness rises from lambda_max %.4g to about %.4g\n",
               fmax, 1.0 - ls, ls, anet_bond_equilibrium(fmax, ls), lam, lf);
    else
        printf("collapse: f_max = %g >= K b with the bare law (cutoff = 0): ON active links are "
               "pulled through zero length, the sheet folds and a collapsed bond's stiffness "
               "f / L has no limit\n",
               fmax);
    if (isinf(lf))
        printf("lambda_max_folded: unbounded\n");
    else
        printf("lambda_max_folded: %.4g (fit to the study's sheets, within -31 %% .. +35 %%)\n",
               lf);
    /* every method with a stability limit, from the stepper table */
    for (const anet_stepper_type *const *tp = anet_stepper_types(); *tp != NULL; tp++) {
        const anet_stepper_type *t = *tp;
        if (!(t->stability > 0.0))
            continue;
        double lim = t->stability / lf;
        printf("dt_max_%s_folded: %.4g%s\n", t->name, lim,
               dt > lim ? " (dt beyond: collapsed bonds chatter once folded)" : "");
    }
    const anet_stepper_type *mt = anet_stepper_type_of(sim->stepper);
    if (mt->stability > 0.0 && dt > mt->stability / lf)
        printf("folded: %s at dt = %g chatters once the sheet folds: collapsed ON bonds flip "
               "direction every step with an amplitude of about f dt = %.3g b; the spring "
               "network's own limit %.4g is above dt, so this is bounded chatter (`anet run` "
               "warns, it does not stop); rkc follows the folded sheet without chatter, at the "
               "cost of its stages (rkc_stages_folded; docs/methods.md, \"Chatter is not "
               "blow-up\")\n",
               mt->name, dt, fmax * dt, mt->stability / lam_s);
    /* rkc's stages follow its Gershgorin bound, about twice lambda_max on
     * folded sheets */
    if (isfinite(lf))
        printf("rkc_stages_folded: about %d at dt = %g\n", anet_rkc_stages(dt * 2.0 * lf), dt);
    else
        printf("rkc_stages_folded: growing as 1 / sqrt(L) of the shortest ON bond (bare law)\n");
}

/* The sheet's stiffness in the worst case (every active link ON at the
 * largest force of the protocol). */
typedef struct {
    double fmax;  /* the protocol's largest force */
    double lam;   /* lambda_max, the springs and the ON links */
    double lam_s; /* lambda_max of the springs alone */
    double rho;   /* the bound rkc sizes its stages by */
} stiffness;

/* The scene's run checked (anet_run_validate) and its stiffness into s:
 * ANET_OK, or the failure with err set. */
static int measure(const anet_scene *scene, const anet_sim *sim, stiffness *s, anet_error *err)
{
    const anet_lattice *lat = sim->lat;
    *s = (stiffness){0};
    int rc = anet_run_validate(scene, sim, err);
    if (rc == ANET_OK)
        rc = anet_sim_lambda_worst(sim, 1e-8, &s->lam, &s->fmax, err);
    if (rc == ANET_OK)
        rc = anet_hessian_lambda_max(lat, sim->x, sim->y, NULL, 0.0, 2000, 1e-8, &s->lam_s);
    if (rc == ANET_OK && (s->rho = rkc_bound(sim, s->fmax)) < 0.0)
        rc = anet_error_set(err, ANET_ENOMEM, "out of memory");
    return rc;
}

/* The sheet, its active links and the force on them. */
static void print_sheet(const anet_scene *scene, const anet_sim *sim, const stiffness *s)
{
    const anet_lattice *lat = sim->lat;
    printf("scene: %s\n", scene->source);
    printf("nodes: %d\n", lat->n_nodes);
    printf("bonds: %d\n", lat->n_bonds);
    printf("bonds_intact: %d\n", lat->n_bonds_intact);
    printf("mean_coordination: %.6g\n", 2.0 * lat->n_bonds / lat->n_nodes);
    printf("pattern: %s\n", sim->pattern->name);
    if (sim->pattern->param_name)
        printf("pattern_%s: %.6g\n", sim->pattern->param_name, sim->pattern_param);
    printf("phi_target: %.6g\n", scene->activity.phi);
    printf("active_links: %d\n", sim->n_links);
    printf("active_links_intact: %d\n", sim->n_active_intact);
    printf("phi: %.6g\n", lat->n_bonds > 0 ? (double)sim->n_links / lat->n_bonds : 0.0);
    printf("active_nodes: %d\n", sim->n_active_nodes);
    printf("passive_nodes: %d\n", lat->n_nodes - sim->n_active_nodes);
    printf("force: %.6g\n", scene->activity.force);
    printf("force_max: %.6g\n", s->fmax);
    printf("switching: %s\n", anet_scene_switching_name(scene->activity.switching));
}

/* The method, its step and the stability limits, folding's included. */
static void print_method(const anet_sim *sim, const stiffness *s)
{
    const char *name = anet_stepper_type_of(sim->stepper)->name;
    printf("method: %s\n", name);
    if (sim->auto_reason[0] != '\0')
        printf("method_auto: picked %s at dt = %g because %s\n", name, sim->dt, sim->auto_reason);
    printf("dt: %.6g\n", sim->dt);
    printf("lambda_max: %.10g\n", s->lam);
    printf("lambda_max_springs: %.10g\n", s->lam_s);
    printf("dt_max_euler: %.6g\n", ANET_STABILITY_EULER / s->lam);
    printf("dt_max_heun: %.6g\n", ANET_STABILITY_HEUN / s->lam);
    printf("dt_max_rk4: %.6g\n", ANET_STABILITY_RK4 / s->lam);
    fold_prediction(sim, s->fmax, s->lam, s->lam_s);
}

/* The run's length: its force values, steps, end time and force
 * evaluations (rkc's from its stages at the start). */
static void print_run(const anet_sim *sim, const stiffness *s)
{
    const anet_stepper_type *mt = anet_stepper_type_of(sim->stepper);
    printf("force_values: %d\n", sim->n_segments);
    printf("steps: %lld\n", (long long)sim->total_steps);
    printf("t_end: %.10g\n", sim->total_steps * sim->dt);
    int evals = mt->force_evals;
    if (strcmp(mt->name, "rkc") == 0) {
        /* its stages at the start (they follow the sheet as it deforms) */
        evals = anet_rkc_stages(sim->dt * s->rho);
        printf("rkc_spectral_bound: %.6g\n", s->rho);
        printf("rkc_stages: %d\n", evals);
    }
    if (evals > 0)
        printf("force_evaluations: %lld\n", (long long)sim->total_steps * evals);
    else
        printf("force_evaluations: varies (the method chooses its own steps or iterations)\n");
}

static const char *const shows[] = {"the links", "the stress on the network",
                                    "the stress on the network with the links"};

/* The movie's line and its note, if the scene makes one. */
static void print_movie(const anet_scene *scene, const anet_sim *sim)
{
    const anet_scene_movie *mv = &scene->outputs.movie;
    if (!mv->enabled)
        return;
    long frames = (long)anet_images_movie_frames(scene, sim);
    int w = mv->pic.width & ~1, h = mv->pic.height & ~1;
    printf("computes: %s: %ld frames of %d x %d showing %s (every %g from t = %g), %.1f s "
           "at %d fps\n",
           mv->file, frames, w, h, shows[mv->color], mv->every, mv->from, (double)frames / mv->fps,
           mv->fps);
    char note[256];
    if (anet_images_movie_note(scene, note, sizeof note))
        printf("note: %s\n", note);
}

/* A line per snapshot and per heat map. */
static void print_pictures(const anet_scene *scene, const anet_lattice *lat)
{
    for (int i = 0; i < scene->n_snapshots; i++) {
        const anet_scene_snapshot *sn = &scene->snapshots[i];
        char at[64];
        snprintf(at, sizeof at, sn->at < 0 ? "the end" : "t = %g", sn->at);
        printf("computes: %s: a %d x %d PNG of %s at %s\n", sn->file, sn->pic.width, sn->pic.height,
               shows[sn->color], at);
    }
    for (int i = 0; i < scene->n_heatmaps; i++) {
        const anet_scene_heatmap *hm = &scene->heatmaps[i];
        char at[64];
        snprintf(at, sizeof at, hm->at < 0 ? "the end" : "t = %g", hm->at);
        if (hm->layout == ANET_LAYOUT_NETWORK)
            printf("computes: %s: a heat map of sigma_mean on the deformed network (%d x %d "
                   "px) at %s\n",
                   hm->file, hm->pic.width, hm->pic.height, at);
        else
            printf("computes: %s: a heat map of sigma_mean on the lattice (%d x %d cells of %d "
                   "px) at %s\n",
                   hm->file, lat->cols, lat->rows,
                   hm->scale > 0 ? hm->scale : anet_raster_lattice_scale(lat->rows, lat->cols), at);
    }
}

/* Where the run keeps its checkpoints, and how many it writes: one at
 * each stage's end but the last, one at each multiple of every before the
 * end (at the next force value's start when it falls on a force value's
 * end, so once where it meets a stage's end). */
static void print_checkpoints(const anet_scene *scene, const anet_sim *sim)
{
    const anet_scene_checkpoint *ck = &scene->outputs.checkpoint;
    if (!ck->enabled) {
        printf("keeps: no checkpoints (outputs.checkpoint.enabled = false): a stopped run "
               "starts over\n");
        return;
    }
    long n = 0;
    for (int k = 0; k + 1 < sim->n_segments; k++)
        n += sim->segments[k + 1].stage != sim->segments[k].stage;
    for (long j = 1; ck->every > 0.0 && j * ck->every < sim->total_steps * sim->dt; j++) {
        int64_t s = (int64_t)ceil(j * ck->every / sim->dt - 1e-9);
        int at_stage_end = 0;
        for (int k = 0; k + 1 < sim->n_segments && !at_stage_end; k++)
            at_stage_end = sim->segments[k].step_end == s &&
                           sim->segments[k + 1].stage != sim->segments[k].stage;
        n += !at_stage_end;
    }
    char every[64] = "";
    if (ck->every > 0.0)
        snprintf(every, sizeof every, ", every %g time units", ck->every);
    printf("keeps: checkpoint/state.anet (and the movie's parts): at each stage's end%s and on "
           "a signal, %ld in all; removed when the run completes (anet run --resume DIR goes "
           "on from one)\n",
           every, n);
}

/* A line per output the run writes, or one saying there is none. */
static void print_outputs(const anet_scene *scene, const anet_sim *sim)
{
    const anet_scene_outputs *out = &scene->outputs;
    if (out->observables.enabled)
        printf("computes: %s: rg, rg_a, rg_p, energy, n_on every %g (%lld rows)\n",
               out->observables.file, out->observables.every,
               (long long)(sim->total_steps * sim->dt / out->observables.every) + 1);
    if (out->summary.enabled)
        printf("computes: %s: one row per force value (%d), rg/energy sampled every %g from "
               "average_from, d_pl at the end\n",
               out->summary.file, sim->n_segments, out->summary.every);
    if (out->state.enabled)
        printf("computes: %s: positions, sigma_mean and link states at %d time(s)\n",
               out->state.file, out->state.n_at);
    const anet_scene_trajectory *tr = &out->trajectory;
    if (tr->enabled)
        printf("computes: %s: %s, a frame every %g (%lld frames): positions, active flags%s, "
               "link states; the network once\n",
               tr->file,
               anet_scene_trajectory_format(tr) == ANET_TRAJ_H5MD ? "H5MD" : "extended XYZ",
               tr->every, (long long)(sim->total_steps * sim->dt / tr->every + 1e-9) + 1,
               tr->stress ? ", sigma_mean and the stress tensor" : "");
    print_movie(scene, sim);
    print_pictures(scene, sim->lat);
    if (!out->observables.enabled && !out->summary.enabled && !out->state.enabled && !tr->enabled &&
        scene->n_snapshots == 0 && !out->movie.enabled && scene->n_heatmaps == 0)
        printf("computes: nothing but the resolved scene (no outputs asked for)\n");
    print_checkpoints(scene, sim);
}

/* The warning when dt is beyond the method's own limit (rkc sizes its
 * stages to any dt). */
static void print_warning(const anet_sim *sim, const stiffness *s)
{
    const anet_stepper_type *mt = anet_stepper_type_of(sim->stepper);
    if (mt->stability > 0.0 && sim->dt > mt->stability / s->lam)
        printf("warning: dt = %g exceeds the stability limit of %s, %.6g: `anet run` refuses it "
               "unless dynamics.allow_unstable = true\n",
               sim->dt, mt->name, mt->stability / s->lam);
}

/* CPU microseconds per node and step of this sheet's method: 200 steps
 * timed (the sim is not used after). */
static double us_per_node_step(anet_sim *sim)
{
    struct timespec a, b;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &a);
    int rc = anet_sim_advance(sim, sim->step + 200);
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &b);
    double s = (double)(b.tv_sec - a.tv_sec) + 1e-9 * (double)(b.tv_nsec - a.tv_nsec);
    return rc == ANET_OK ? 1e6 * s / (200.0 * sim->lat->n_nodes) : NAN;
}

/* The scene's sweep group: its points, runs and cost (anet sweep). */
static int print_sweep(const anet_cli_scene_opts *o, const anet_scene *scene, anet_sim *sim,
                       anet_error *err)
{
    if (!scene->sweep.enabled)
        return ANET_OK;
    static anet_sweep_axis axes[ANET_SWEEP_MAX_AXES];
    int n = 0;
    int rc = anet_sweep_axes_of_scene(scene, axes, &n, err);
    if (rc != ANET_OK)
        return rc;
    anet_sweep_desc d = {.scene_path = o->scene_path,
                         .sets = o->sets,
                         .n_sets = o->n_sets,
                         .axes = axes,
                         .n_axes = n,
                         .zip = scene->sweep.zip,
                         .samples = scene->sweep.samples,
                         .seed_key = scene->sweep.seed_key,
                         .jobs = 1};
    anet_sweep_plan pl;
    rc = anet_sweep_estimate(&d, &pl, err);
    if (rc == ANET_OK) {
        printf("sweep: %d point%s x %d sample%s = %d runs (anet sweep; seeds: %s + sample)\n",
               pl.points, pl.points == 1 ? "" : "s", pl.samples, pl.samples == 1 ? "" : "s",
               pl.runs, scene->sweep.seed_key);
        for (int a = 0; a < n; a++)
            printf("sweep_vary: %s: %d value%s (%s)%s\n", axes[a].key, axes[a].n,
                   axes[a].n == 1 ? "" : "s", scene->sweep.vary[a].values,
                   scene->sweep.zip ? ", zipped" : "");
        const double us = us_per_node_step(sim);
        printf("sweep_node_steps: %.4g\n", pl.steps);
        printf("sweep_cpu_estimate: %.3g s of steps in all (%.3g us per node-step, timed here "
               "on this sheet's first 200 steps), plus each run's set-up and outputs; divide by "
               "the jobs or ranks\n",
               pl.steps * us * 1e-6, us);
    }
    for (int a = 0; a < n; a++)
        anet_sweep_axis_free(&axes[a]);
    return rc;
}

int anet_cmd_info(int argc, char **argv)
{
    anet_error err;
    anet_error_reset(&err);
    anet_cli_scene_opts o;
    if (anet_cli_parse_scene_opts(argc - 2, argv + 2, 0, &o, &err) != ANET_OK)
        return anet_cli_fail(&err);
    anet_scene *scene;
    anet_sim *sim;
    double bytes = 0;
    if (anet_cli_build_sized(o.scene_path, o.sets, o.n_sets, &scene, &sim, &bytes, &err) != ANET_OK)
        return anet_cli_fail(&err);
    stiffness s;
    int rc = measure(scene, sim, &s, &err);
    if (rc == ANET_OK) {
        print_sheet(scene, sim, &s);
        anet_cli_print_memory(bytes, sim->lat->n_nodes);
        const anet_forces *fw = anet_stepper_forces(sim->stepper);
        if (scene->dynamics.threads > 0)
            printf("threads: %d (dynamics.threads)\n", anet_forces_threads(fw));
        else if (anet_forces_threads(fw) > 1)
            printf("threads: %d (auto: the cores it may use, at most one per %d rows)\n",
                   anet_forces_threads(fw), ANET_THREADS_MIN_ROWS);
        else
            printf("threads: 1 (auto: %s)\n",
                   (long)sim->lat->n_nodes < ANET_THREADS_MIN_NODES
                       ? "a sheet below the size where threads pay (docs/benchmarks.md)"
                       : "one core to use");
        printf("kernel: %s\n", anet_forces_kernel(fw));
        print_method(sim, &s);
        print_run(sim, &s);
        print_outputs(scene, sim);
        print_warning(sim, &s);
        char w[600];
        if (anet_cli_stage_warning(&o, sim, w, sizeof w))
            printf("warning: %s\n", w);
        rc = print_sweep(&o, scene, sim, &err);
    }
    anet_cli_release(scene, sim);
    return rc == ANET_OK ? 0 : anet_cli_fail(&err);
}
