#include "sim/sim.h"

#include "core/team.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_rng.h>

#include "core/rng.h"
#include "sim/bond.h"
#include "sim/hessian.h"
#include "sim/observables.h"
#include "sim/stability.h"

void anet_sim_free(anet_sim *sim)
{
    if (sim == NULL)
        return;
    anet_stepper_free(sim->stepper);
    anet_switching_free(sim->sw);
    anet_lattice_free(sim->lat);
    free(sim->slot_active);
    free(sim->link_slot);
    free(sim->node_active);
    free(sim->x);
    free(sim->y);
    free(sim->fa);
    free(sim->segments);
    free(sim->changed);
    free(sim->ev_time);
    free(sim->ev_link);
    free(sim->fa_probe);
    free(sim->probe_work);
    for (int i = 0; i < 4; i++)
        free(sim->stress[i]);
    free(sim);
}

int64_t anet_sim_time_to_step(const anet_sim *sim, double t)
{
    return (int64_t)llround(t / sim->dt);
}

static int build_segments(anet_sim *sim, anet_error *err)
{
    double *forces = NULL;
    int *stage_of = NULL, n = 0;
    if (anet_scene_forces(sim->scene, &forces, &stage_of, &n) != ANET_OK)
        return anet_error_set(err, ANET_ENOMEM, "protocol: out of memory");
    sim->segments = calloc(n > 0 ? n : 1, sizeof *sim->segments);
    if (sim->segments == NULL) {
        free(forces);
        free(stage_of);
        return anet_error_set(err, ANET_ENOMEM, "protocol: out of memory");
    }
    int64_t step = 0;
    for (int k = 0; k < n; k++) {
        const anet_scene_stage *st = &sim->scene->stages[stage_of[k]];
        int64_t len = (int64_t)llround(st->time / sim->dt);
        if (len < 1)
            len = 1;
        int64_t avg = (int64_t)llround(st->average_from / sim->dt);
        if (avg > len)
            avg = len;
        sim->segments[k] = (anet_segment){k, stage_of[k], forces[k], step, step + len, step + avg};
        step += len;
    }
    sim->n_segments = n;
    sim->total_steps = step;
    free(forces);
    free(stage_of);
    return ANET_OK;
}

/* Where fixed-step methods meet a tolerance with events switching: every
 * one of them applies a switch up to dt late, an RMS error at the charts'
 * T = 1 of up to AUTO_SWITCH_ERROR f dt, f the largest force. The error
 * depends on the realisation: over twelve seeds of the 12 x 12 core at
 * f = 0.8, heun at dt = 0.01 gave 0.078 to 0.226 f dt (half of them above
 * the 0.12 once taken from one seed); the bound is the largest, with a
 * third more for the seeds not tried (docs/methods.md; test_physics,
 * auto_meets_its_tolerance, checks five seeds). */
#define AUTO_SWITCH_ERROR 0.3

/* The fit behind anet_sim_fold_lambda (sim.h). */
#define FOLD_A     10.0
#define FOLD_ALPHA 1.08
#define FOLD_BETA  0.74

static int core_share; /* anet_sim_set_core_share; 0: every core */

void anet_sim_set_core_share(int cores)
{
    core_share = cores > 0 ? cores : 0;
}

int anet_sim_auto_threads(int rows, int cols)
{
    if ((long)rows * cols < ANET_THREADS_MIN_NODES)
        return 1;
    int cores = core_share > 0 ? core_share : anet_cpus_available();
    int most = rows / ANET_THREADS_MIN_ROWS;
    int t = cores < most ? cores : most;
    return t > 1 ? t : 1;
}

double anet_sim_fold_lambda(double f, double ls)
{
    if (!(f > 1.0 - ls))
        return 0.0;
    if (!(ls > 0.0))
        return INFINITY;
    return 6.0 + FOLD_A * pow(f, FOLD_ALPHA) / pow(ls, FOLD_BETA);
}

double anet_bond_equilibrium(double f, double ls)
{
    if (!(f > 0.0))
        return 1.0 - f; /* an extensile or passive bond: K (L - 1) = -f */
    if (f >= 1.0 && !(ls > 0.0))
        return 0.0;
    /* the tension K (L - 1) + f s(L) rises with L from its value at 0, so
     * its one root in [0, 1] is found by bisection */
    double lo = 0.0, hi = 1.0;
    for (int i = 0; i < 200 && hi - lo > 1e-15; i++) {
        double mid = 0.5 * (lo + hi);
        if ((mid - 1.0) + f * anet_active_s(mid, ls) > 0.0)
            hi = mid;
        else
            lo = mid;
    }
    return 0.5 * (lo + hi);
}

/* The steady-state rule of auto: a protocol whose every stage averages over
 * a window after a long run (at least AUTO_STEADY_TIME) with telegraph
 * switching is a steady-state sweep; there, with a soft length of at least
 * AUTO_STEADY_MIN_LS, rkc at AUTO_STEADY_DT gave the study's steady-state
 * Rg within its 95 % interval over seeds at every force, 2.5 times faster
 * (docs/methods.md, "Speed-up for the study's sweeps",
 * scripts/speedup_sweep.sh); dt = 0.5 did not. With a smaller soft length
 * the folded sheet is stiffer and rkc at dt = 0.2 needs so many stages that
 * it is slower than heun at dt = 0.01 (1.1 to 1.8 times at the default
 * 0.01, f = 3 and 6: docs/methods.md, "The cost of the default"), so the
 * rule does not apply. */
#define AUTO_STEADY_TIME   1000.0
#define AUTO_STEADY_DT     0.2
#define AUTO_STEADY_MIN_LS 0.4

static int steady_protocol(const anet_scene *sc)
{
    if (sc->activity.switching != ANET_SWITCH_TELEGRAPH || sc->n_stages < 1 ||
        sc->activity.cutoff < AUTO_STEADY_MIN_LS)
        return 0;
    for (int i = 0; i < sc->n_stages; i++)
        if (sc->stages[i].time < AUTO_STEADY_TIME || !(sc->stages[i].average_from > 0.0))
            return 0;
    return 1;
}

/* dynamics.method = "auto" (docs/methods.md, "Make it the default"): the
 * cheapest method the measured charts say meets dynamics.tolerance for this
 * kind of scene, with the reason in sim->auto_reason. dt stays the scene's
 * here (it is the telegraph law's grid and the outputs' clock); only the
 * steady-state rule (anet_sim_alloc) changes it. */
static const anet_stepper_type *auto_pick(anet_sim *sim, anet_error *err)
{
    const anet_scene *sc = sim->scene;
    const double dt = sim->dt, tol = sc->dynamics.tolerance;
    double lam = 0.0, f_max = 0.0;
    if (anet_sim_lambda_worst(sim, 1e-3, &lam, &f_max, err) != ANET_OK)
        return NULL;
    const anet_stepper_type *heun = anet_stepper_lookup("heun");
    const double ls = sc->activity.cutoff;
    const double lam_fold = anet_sim_fold_lambda(f_max, ls);
    const int folds = lam_fold > 0.0; /* ON bonds reach the soft length */
    const double limit = lam > 0.0 ? heun->stability / fmax(lam, lam_fold) : INFINITY;
    const int heun_ok = dt <= 0.95 * limit;
    const anet_stepper_type *t = NULL;
    char *why = sim->auto_reason;
    const size_t n = sizeof sim->auto_reason;
    int k;
    switch (sc->activity.switching) {
    case ANET_SWITCH_TELEGRAPH:
        t = anet_stepper_lookup(heun_ok ? "heun" : "rkc");
        k = snprintf(why, n,
                     "switching \"telegraph\" switches the links on the dt grid, which makes "
                     "every method first order in dt: a higher order buys nothing, so the "
                     "cheapest stable step at dt = %g: ",
                     dt);
        break;
    case ANET_SWITCH_EVENTS:
        if (tol >= AUTO_SWITCH_ERROR * f_max * dt) {
            t = anet_stepper_lookup(heun_ok ? "heun" : "rkc");
            k = snprintf(why, n,
                         "switching \"events\": fixed-step methods apply a switch up to dt "
                         "late, an error of about %g f dt = %.3g b (f = %g), within the "
                         "tolerance %g: the cheapest stable step at dt = %g: ",
                         AUTO_SWITCH_ERROR, AUTO_SWITCH_ERROR * f_max * dt, f_max, tol, dt);
        } else {
            t = anet_stepper_lookup("adaptive");
            k = snprintf(why, n,
                         "switching \"events\" at tolerance %g, below the %.3g b that applying "
                         "switches at step boundaries costs at dt = %g: adaptive, stepping onto "
                         "every switching time, is five to six orders more accurate at equal "
                         "cost (docs/methods.md)",
                         tol, AUTO_SWITCH_ERROR * f_max * dt, dt);
            return t;
        }
        break;
    default: /* mean-field, frozen: no switching in time */
        t = anet_stepper_lookup("adaptive");
        k = snprintf(why, n,
                     "no switching in time (\"%s\"): adaptive meets the tolerance %g by error "
                     "control, as cheap at equal accuracy as rk4, the cheapest fixed-step "
                     "method, on the frozen-state charts, with no step to choose "
                     "(docs/methods.md)",
                     anet_scene_switching_name(sc->activity.switching), tol);
        return t;
    }
    if (k >= 0 && (size_t)k < n) {
        char basis[200];
        if (folds)
            snprintf(basis, sizeof basis,
                     "lambda_max %.4g at the start and about %.4g once bonds fold to the soft "
                     "length %g, every active link ON at f = %g",
                     lam, lam_fold, ls, f_max);
        else
            snprintf(basis, sizeof basis,
                     "lambda_max %.4g at the start, every active link ON at f = %g", lam, f_max);
        if (heun_ok)
            snprintf(why + k, n - (size_t)k,
                     "heun, the study's scheme (two spring evaluations a step), within 0.95 of "
                     "its limit %.4g (%s)",
                     limit, basis);
        else {
            char stages[80] = "more as the bare law's bonds collapse";
            if (isfinite(lam_fold))
                snprintf(stages, sizeof stages, "about %d a step once folded",
                         anet_rkc_stages(dt * 2.0 * fmax(lam, lam_fold)));
            snprintf(why + k, n - (size_t)k,
                     "rkc, as dt is beyond 0.95 of heun's limit %.4g (%s), where heun's "
                     "collapsed bonds would chatter, and rkc sizes its stages to any dt (%s); "
                     "it follows the model's dynamics, whose folded steady states differ from "
                     "the study's heun at dt = 0.01 by -16 to +3 %% (docs/methods.md, \"What a "
                     "stable method changes\"): name heun for the study's numbers",
                     limit, basis, stages);
        }
    }
    return t;
}

anet_sim *anet_sim_alloc(const anet_scene *scene, anet_error *err)
{
    const anet_scene_network *nw = &scene->network;
    const anet_scene_activity *ac = &scene->activity;
    const int is_auto = strcmp(scene->dynamics.method, "auto") == 0;
    const anet_stepper_type *stype =
        is_auto ? anet_stepper_lookup("heun") : anet_stepper_lookup(scene->dynamics.method);
    if (stype == NULL) {
        anet_error_set(err, ANET_EINPUT, "%s: dynamics.method: unknown method '%s'", scene->source,
                       scene->dynamics.method);
        return NULL;
    }
    if (strcmp(stype->name, "relax") == 0 && ac->switching != ANET_SWITCH_MEAN_FIELD &&
        ac->switching != ANET_SWITCH_FROZEN && ac->phi > 0.0) {
        anet_error_set(err, ANET_EINPUT,
                       "%s: dynamics.method: \"relax\" descends to the minimum of a fixed "
                       "energy: it needs activity.switching = \"mean-field\" or \"frozen\" "
                       "(telegraph and events switch the active links in time)",
                       scene->source);
        return NULL;
    }
    anet_sim *sim = calloc(1, sizeof *sim);
    if (sim == NULL)
        goto nomem;
    sim->scene = scene;
    sim->dt = scene->dynamics.dt;
    sim->chatter_t = -1.0;
    sim->chatter_springs_dt = INFINITY;
    if (is_auto && steady_protocol(scene) && sim->dt < AUTO_STEADY_DT) {
        stype = anet_stepper_lookup("rkc");
        sim->dt = AUTO_STEADY_DT;
        snprintf(sim->auto_reason, sizeof sim->auto_reason,
                 "a steady-state protocol (every stage runs %g time units or more and averages "
                 "from a later time) with telegraph switching and a soft length of %g (at least "
                 "%g): rkc at dt = %g (instead of the scene's %g) gave the study's steady-state "
                 "Rg within its 95 %% interval over seeds at f = 0.5 to 6, 2.5 times faster than "
                 "heun at dt = 0.01 (docs/methods.md, scripts/speedup_sweep.sh); output times "
                 "fall on its steps, the nearest where they are not multiples of dt",
                 AUTO_STEADY_TIME, ac->cutoff, AUTO_STEADY_MIN_LS, AUTO_STEADY_DT,
                 scene->dynamics.dt);
    }
    sim->lat = anet_lattice_alloc(nw->rows, nw->cols, err);
    if (sim->lat == NULL)
        goto fail;
    anet_lattice *lat = sim->lat;
    int n = lat->n_nodes, ns = lat->n_slots > 0 ? lat->n_slots : 1;

    /* the pattern is chosen on the intact sheet, then dilution removes bonds */
    sim->pattern = anet_pattern_lookup(ac->pattern);
    sim->slot_active = calloc(ns, 1);
    sim->link_slot = malloc(ns * sizeof *sim->link_slot);
    sim->node_active = calloc(n, 1);
    sim->x = malloc(n * sizeof *sim->x);
    sim->y = malloc(n * sizeof *sim->y);
    sim->fa = calloc(ns, sizeof *sim->fa);
    sim->changed = malloc(ns * sizeof *sim->changed);
    if (!sim->slot_active || !sim->link_slot || !sim->node_active || !sim->x || !sim->y ||
        !sim->fa || !sim->changed)
        goto nomem;
    if (anet_pattern_apply(sim->pattern, lat, ac->phi, ac->pattern_seed, sim->slot_active,
                           &sim->pattern_param) != ANET_OK)
        goto nomem;
    for (int s = 0; s < lat->n_slots; s++)
        sim->n_active_intact += sim->slot_active[s];
    anet_lattice_dilute(lat, nw->keep, nw->seed);
    for (int s = 0; s < lat->n_slots; s++) {
        if (sim->slot_active[s] && !lat->slot_kept[s])
            sim->slot_active[s] = 0;
        if (sim->slot_active[s]) {
            sim->link_slot[sim->n_links++] = s;
            sim->node_active[lat->slot_a[s]] = 1;
            sim->node_active[lat->slot_b[s]] = 1;
        }
    }
    for (int i = 0; i < n; i++)
        sim->n_active_nodes += sim->node_active[i];

    memcpy(sim->x, lat->x0, n * sizeof *sim->x);
    memcpy(sim->y, lat->y0, n * sizeof *sim->y);
    if (nw->jitter > 0.0) {
        gsl_rng *r = anet_rng_alloc(nw->jitter_seed, ANET_STREAM_JITTER);
        if (r == NULL)
            goto nomem;
        for (int i = 0; i < n; i++) {
            sim->x[i] += nw->jitter * (2.0 * gsl_rng_uniform(r) - 1.0);
            sim->y[i] += nw->jitter * (2.0 * gsl_rng_uniform(r) - 1.0);
        }
        gsl_rng_free(r);
    }

    anet_switching_desc sd = {ac->switching, sim->n_links, ac->p_on, ac->tau, sim->dt, ac->seed};
    sim->sw = anet_switching_alloc(&sd);
    if (sim->sw == NULL)
        goto nomem;
    if (build_segments(sim, err) != ANET_OK)
        goto fail;
    if (is_auto && sim->auto_reason[0] == '\0' && (stype = auto_pick(sim, err)) == NULL)
        goto fail;
    anet_stepper_desc stdesc = {.tolerance = scene->dynamics.tolerance,
                                .threads = scene->dynamics.threads > 0
                                               ? scene->dynamics.threads
                                               : anet_sim_auto_threads(lat->rows, lat->cols)};
    sim->stepper = anet_stepper_alloc(stype, lat, ac->cutoff, &stdesc);
    if (stype->stops_on_switches && ac->switching == ANET_SWITCH_EVENTS) {
        sim->ev_cap = 4 * sim->n_links + 64;
        sim->ev_time = malloc((size_t)sim->ev_cap * sizeof *sim->ev_time);
        sim->ev_link = malloc((size_t)sim->ev_cap * sizeof *sim->ev_link);
        if (sim->ev_time == NULL || sim->ev_link == NULL)
            goto nomem;
    }
    if (sim->stepper == NULL)
        goto nomem;
    anet_sim_set_force(sim, sim->n_segments > 0 ? sim->segments[0].force : ac->force);
    return sim;
nomem:
    anet_error_set(err, ANET_ENOMEM, "building the network: out of memory");
fail:
    anet_sim_free(sim);
    return NULL;
}

void anet_sim_set_force(anet_sim *sim, double f)
{
    sim->force = f;
    for (int l = 0; l < sim->n_links; l++)
        sim->fa[sim->link_slot[l]] = f * anet_switching_weight(sim->sw, l);
}

double anet_sim_rg(const anet_sim *sim)
{
    double rg;
    anet_obs_rg(sim->lat->n_nodes, sim->x, sim->y, NULL, &rg, NULL, NULL);
    return rg;
}

int anet_sim_frame(anet_sim *sim, unsigned needs, const anet_segment *seg, anet_frame *fr,
                   anet_error *err)
{
    const anet_lattice *lat = sim->lat;
    memset(fr, 0, sizeof *fr);
    fr->sim = sim;
    fr->segment = seg;
    fr->step = sim->step;
    fr->t = sim->step * sim->dt;
    fr->x = sim->x;
    fr->y = sim->y;
    fr->n_on = anet_switching_count_on(sim->sw);
    if (needs & ANET_NEED_RG)
        anet_obs_rg(lat->n_nodes, sim->x, sim->y, sim->node_active, &fr->rg, &fr->rg_a, &fr->rg_p);
    if (needs & ANET_NEED_ENERGY)
        fr->energy = anet_obs_energy(lat, sim->x, sim->y);
    if (needs & ANET_NEED_DPL)
        fr->d_pl = anet_obs_dpl(lat, sim->x, sim->y);
    if (needs & ANET_NEED_STRESS) {
        for (int i = 0; i < 4; i++)
            if (sim->stress[i] == NULL &&
                (sim->stress[i] = malloc(lat->n_nodes * sizeof(double))) == NULL)
                return anet_error_set(err, ANET_ENOMEM, "stress: out of memory");
        anet_obs_stress(lat, sim->x, sim->y, sim->fa, sim->scene->activity.cutoff, sim->stress[0],
                        sim->stress[1], sim->stress[2], sim->stress[3]);
        fr->sxx = sim->stress[0];
        fr->syy = sim->stress[1];
        fr->sxy = sim->stress[2];
        fr->sigma_mean = sim->stress[3];
    }
    fr->computed = needs;
    return ANET_OK;
}

/* Calls every observer that wants the current step. */
static int observe_due(anet_sim *sim, anet_observer *obs, int n_obs, const anet_segment *seg,
                       anet_error *err)
{
    unsigned needs = 0;
    int due = 0;
    for (int i = 0; i < n_obs; i++)
        if (obs[i].next_step(obs[i].ctx, seg, sim->step) == sim->step) {
            needs |= obs[i].needs;
            due = 1;
        }
    if (!due)
        return ANET_OK;
    anet_frame fr;
    int rc = anet_sim_frame(sim, needs, seg, &fr, err);
    for (int i = 0; rc == ANET_OK && i < n_obs; i++)
        if (obs[i].next_step(obs[i].ctx, seg, sim->step) == sim->step)
            rc = obs[i].observe(obs[i].ctx, &fr, err);
    return rc;
}

int anet_sim_check_finite(const anet_sim *sim, anet_error *err)
{
    const anet_lattice *lat = sim->lat;
    double bound = 10.0 * (lat->rows + lat->cols) + 100.0;
    for (int i = 0; i < lat->n_nodes; i++) {
        double dx = sim->x[i] - lat->x0[i], dy = sim->y[i] - lat->y0[i];
        if (!(fabs(dx) < bound && fabs(dy) < bound)) /* false for NaN too */
            return anet_error_set(
                err, ANET_ENUMERIC,
                "numerical failure at t = %.10g (step %lld): node %d %s; dynamics.dt = %g is "
                "probably beyond the stability limit of '%s' (see `anet info`)",
                sim->step * sim->dt, (long long)sim->step, i,
                isfinite(dx) && isfinite(dy) ? "moved beyond any physical distance"
                                             : "has a non-finite position",
                sim->dt, anet_stepper_type_of(sim->stepper)->name);
    }
    return ANET_OK;
}

int anet_sim_chatter_count(const anet_sim *sim)
{
    const double c = anet_stepper_type_of(sim->stepper)->stability;
    if (!(c > 0.0) || sim->n_links == 0)
        return 0;
    const anet_lattice *lat = sim->lat;
    const double ls = sim->scene->activity.cutoff, k_max = c / (2.0 * sim->dt);
    int n = 0;
    for (int l = 0; l < sim->n_links; l++) {
        int s = sim->link_slot[l];
        double fa = sim->fa[s]; /* extensile links (fa < 0) add no positive stiffness */
        if (!(fa > 0.0))
            continue;
        int a = lat->slot_a[s], b = lat->slot_b[s];
        double dx = sim->x[b] - sim->x[a], dy = sim->y[b] - sim->y[a];
        double r2 = dx * dx + dy * dy, len = sqrt(r2);
        double k = fmax(anet_active_q(len, anet_bond_il(r2, len), ls), anet_active_ds(len, ls));
        /* at L = 0 exactly the bare law's 1/L is taken as 0: such a bond
         * is as stiff as a bond can be */
        if (fa * k > k_max || (r2 <= ANET_BOND_TINY2 && ls == 0.0))
            n++;
    }
    return n;
}

/* The report of a step that failed with status rc (anet_sim_advance), at
 * the step it stopped at: ANET_ENUMERIC with the message
 * anet_sim_check_finite gives for the non-finite positions it left (as
 * when a check finds them), ANET_ENOMEM as out of memory. */
static int step_failed(const anet_sim *sim, int rc, anet_error *err)
{
    const char *name = anet_stepper_type_of(sim->stepper)->name;
    const double t = sim->step * sim->dt;
    if (rc == ANET_ENOMEM)
        return anet_error_set(err, ANET_ENOMEM,
                              "out of memory at t = %.10g (step %lld) in a step of '%s'", t,
                              (long long)sim->step, name);
    if (rc == ANET_ENUMERIC && anet_sim_check_finite(sim, err) != ANET_OK)
        return ANET_ENUMERIC;
    return anet_error_set(err, rc, "%s at t = %.10g (step %lld): '%s' could not finish its step",
                          anet_status_message(rc), t, (long long)sim->step, name);
}

/* The instability check: a first step, PROBE_MORE more when E rose in it,
 * PROBE_RISES rises in all to look further, and the relative rise of E that
 * counts (rounding in the sum of E is far below it). A blow-up raises E in
 * every step; the bounded chatter of collapsed bonds beyond the limit
 * raises it by percents in every other step or so. */
#define PROBE_MORE  4
#define PROBE_RISES 2
#define PROBE_RISE  1e-12

/* The springs' limit c / lambda at the current positions: c / (Gershgorin
 * bound of the spring Hessian's positive part) when dt is within that (the
 * common case, one pass over the bonds), else by Lanczos. */
static int springs_limit(anet_sim *sim, double c, double *limit, anet_error *err)
{
    const anet_lattice *lat = sim->lat; /* sim->probe_work: from check_stable */
    const double ls = sim->scene->activity.cutoff;
    double bound = anet_hessian_gershgorin(lat, sim->x, sim->y, NULL, ls, sim->probe_work);
    *limit = bound > 0.0 ? c / bound : INFINITY;
    if (sim->dt <= *limit)
        return ANET_OK;
    double lam = NAN;
    if (anet_hessian_lambda_max(lat, sim->x, sim->y, NULL, ls, 2000, 1e-6, &lam) != ANET_OK)
        return anet_error_set(err, ANET_ENOMEM, "out of memory for the instability check");
    *limit = lam > 0.0 ? c / lam : INFINITY;
    return ANET_OK;
}

/* An upper bound on the positive eigenvalues of the spring Hessian in every
 * state: a bond's block has longitudinal stiffness K and transverse
 * K (1 - 1/L) < K, so each node's Gershgorin row is at most 2 times the sum
 * of its bonds' K. */
static double springs_bound_ever(const anet_lattice *lat, double *row)
{
    memset(row, 0, (size_t)lat->n_nodes * sizeof *row);
    for (int s = 0; s < lat->n_slots; s++) {
        row[lat->slot_a[s]] += 2.0 * lat->km[s];
        row[lat->slot_b[s]] += 2.0 * lat->km[s];
    }
    double b = 0.0;
    for (int i = 0; i < lat->n_nodes; i++)
        b = fmax(b, row[i]);
    return b;
}

/* The run-time instability check (sim.h). The steps are the run's own, so
 * the trajectory is unchanged; they go no further than step `last`
 * (skipped when fewer than 1 + PROBE_MORE are left). */
static int check_stable(anet_sim *sim, int64_t last, anet_error *err)
{
    const anet_stepper_type *t = anet_stepper_type_of(sim->stepper);
    if (t->stability <= 0.0 || sim->scene->dynamics.allow_unstable || sim->ev_time != NULL)
        return ANET_OK;
    if (sim->step + 1 + PROBE_MORE > last)
        return ANET_OK;
    const anet_lattice *lat = sim->lat;
    if (sim->probe_work == NULL &&
        (sim->probe_work = malloc((size_t)lat->n_nodes * sizeof *sim->probe_work)) == NULL)
        return anet_error_set(err, ANET_ENOMEM, "out of memory for the instability check");
    if (!(sim->springs_ever > 0.0))
        sim->springs_ever = springs_bound_ever(lat, sim->probe_work);
    /* a spring network that is within the limit in every state (the
     * study's dt and any dt below c / springs_ever) cannot blow up: a rise
     * can only be chatter, and once one was seen there is nothing more to
     * learn (the probe costs up to ten energy evaluations a check) */
    const int springs_safe = sim->dt * sim->springs_ever <= t->stability;
    if (springs_safe && sim->chatter_rises > 0)
        return ANET_OK;
    if (sim->fa_probe == NULL) {
        sim->fa_probe = malloc((size_t)(lat->n_slots > 0 ? lat->n_slots : 1) * sizeof(double));
        if (sim->fa_probe == NULL)
            return anet_error_set(err, ANET_ENOMEM, "out of memory for the instability check");
    }
    const double ls = sim->scene->activity.cutoff;
    const int64_t step0 = sim->step;
    double worst = 0.0;
    int rises = 0;
    for (int k = 0; k < 1 + PROBE_MORE; k++) {
        const double *fa = NULL;
        if (sim->n_links > 0) {
            memcpy(sim->fa_probe, sim->fa, (size_t)lat->n_slots * sizeof(double));
            fa = sim->fa_probe;
        }
        double e0 = anet_frozen_energy(lat, sim->x, sim->y, fa, ls);
        int rc = anet_sim_advance(sim, sim->step + 1);
        if (rc != ANET_OK)
            return step_failed(sim, rc, err);
        double e1 = anet_frozen_energy(lat, sim->x, sim->y, fa, ls);
        double rise = (e1 - e0) / fmax(fabs(e0), 1e-300);
        if (rise > PROBE_RISE) {
            rises++;
            worst = fmax(worst, rise);
            if (springs_safe) {
                sim->chatter_rises++;
                sim->chatter_springs_dt =
                    fmin(sim->chatter_springs_dt, t->stability / sim->springs_ever);
                return ANET_OK;
            }
        } else if (k == 0) {
            return ANET_OK;
        }
    }
    if (rises < PROBE_RISES)
        return ANET_OK;
    double limit = INFINITY;
    int rc = springs_limit(sim, t->stability, &limit, err);
    if (rc != ANET_OK)
        return rc;
    if (sim->dt <= limit) {
        /* the springs are stable: the rise is the bounded chatter of active
         * bonds the method cannot follow */
        sim->chatter_rises++;
        sim->chatter_springs_dt = fmin(sim->chatter_springs_dt, limit);
        return ANET_OK;
    }
    return anet_error_set(
        err, ANET_ENUMERIC,
        "numerical blow-up at t = %.10g (step %lld): the frozen-state energy E rose in %d of %d "
        "steps (by up to %.3g relative), which the exact dynamics never does, and dynamics.dt = "
        "%g is beyond the limit of '%s' for the spring network alone at this state, %g / "
        "lambda = %.6g; use a smaller dt, dynamics.method = \"rkc\" or \"backward-euler\", or "
        "dynamics.allow_unstable = true to run on",
        step0 * sim->dt, (long long)step0, rises, 1 + PROBE_MORE, worst, sim->dt, t->name,
        t->stability, limit);
}

/* Counts the chattering links at a check (sim.h, chatter_*). */
static void note_chatter(anet_sim *sim)
{
    int n = anet_sim_chatter_count(sim);
    if (n == 0)
        return;
    if (sim->chatter_t < 0.0) {
        sim->chatter_t = sim->step * sim->dt;
        sim->chatter_step = sim->step;
    }
    if (n > sim->chatter_max)
        sim->chatter_max = n;
}

/* Orders the step's switches by time (insertion sort on the few of a step). */
static void sort_events(double *t, int *l, int n)
{
    for (int i = 1; i < n; i++) {
        double ti = t[i];
        int li = l[i], j = i - 1;
        for (; j >= 0 && t[j] > ti; j--) {
            t[j + 1] = t[j];
            l[j + 1] = l[j];
        }
        t[j + 1] = ti;
        l[j + 1] = li;
    }
}

/* One step of a stepper that stops on switches, with events switching: the
 * switches of the step are taken first (with their times), then the step
 * is integrated piece by piece between them, each link's force changing at
 * its own switching time. Sets *logged to 0 when the log overflowed (the
 * caller then applies the switches at the boundary, as for other methods).
 * Returns the stepper's status (the step counted either way once tried). */
static int advance_piecewise(anet_sim *sim, int *logged)
{
    double t0 = sim->step * sim->dt;
    /* the forces as they are during the step's first piece */
    int n_ev = 0;
    int nc = anet_switching_advance_log(sim->sw, sim->changed, sim->ev_time, sim->ev_link,
                                        sim->ev_cap, &n_ev);
    if (sim->switched != NULL && nc > 0) /* the states of the step to come */
        sim->switched(sim->switched_ctx, sim, sim->changed, nc);
    *logged = n_ev >= 0;
    if (n_ev < 0)
        return ANET_OK;
    sort_events(sim->ev_time, sim->ev_link, n_ev);
    double t = t0;
    const double *fa = sim->n_links > 0 ? sim->fa : NULL;
    int rc = ANET_OK;
    for (int k = 0; k < n_ev && rc == ANET_OK; k++) {
        double te = fmin(fmax(sim->ev_time[k], t), t0 + sim->dt);
        if (te > t)
            rc = anet_stepper_apply(sim->stepper, fa, te - t, sim->x, sim->y);
        t = te;
        int s = sim->link_slot[sim->ev_link[k]];
        sim->fa[s] = sim->fa[s] != 0.0 ? 0.0 : sim->force; /* the link switches */
    }
    if (rc == ANET_OK && t0 + sim->dt > t)
        rc = anet_stepper_apply(sim->stepper, fa, t0 + sim->dt - t, sim->x, sim->y);
    sim->step++;
    return rc;
}

int anet_sim_advance(anet_sim *sim, int64_t to)
{
    while (sim->step < to) {
        int rc;
        if (sim->ev_time != NULL) {
            int logged;
            rc = advance_piecewise(sim, &logged);
            if (rc != ANET_OK)
                return rc;
            if (logged)
                continue;
            /* the log overflowed: the switches were taken; their forces
             * take effect at the boundary */
            rc = anet_stepper_apply(sim->stepper, sim->n_links > 0 ? sim->fa : NULL, sim->dt,
                                    sim->x, sim->y);
            sim->step++;
            if (rc != ANET_OK)
                return rc;
            for (int l = 0; l < sim->n_links; l++)
                sim->fa[sim->link_slot[l]] = sim->force * anet_switching_weight(sim->sw, l);
            continue;
        }
        rc = anet_stepper_apply(sim->stepper, sim->n_links > 0 ? sim->fa : NULL, sim->dt, sim->x,
                                sim->y);
        sim->step++;
        if (rc != ANET_OK)
            return rc;
        int nc = anet_switching_advance(sim->sw, sim->changed);
        for (int c = 0; c < nc; c++) {
            int l = sim->changed[c];
            sim->fa[sim->link_slot[l]] = sim->force * anet_switching_weight(sim->sw, l);
        }
        if (sim->switched != NULL && nc > 0)
            sim->switched(sim->switched_ctx, sim, sim->changed, nc);
    }
    return ANET_OK;
}

static int64_t min64(int64_t a, int64_t b)
{
    return a < b ? a : b;
}

/* Calls the observers' segment_end with their end_needs computed now. */
static int segment_end(anet_sim *sim, anet_observer *obs, int n_obs, const anet_segment *seg,
                       int partial, anet_error *err)
{
    unsigned end_needs = 0;
    int any_end = 0;
    for (int i = 0; i < n_obs; i++)
        if (obs[i].segment_end) {
            end_needs |= obs[i].end_needs;
            any_end = 1;
        }
    if (!any_end)
        return ANET_OK;
    anet_frame fr;
    int rc = anet_sim_frame(sim, end_needs, seg, &fr, err);
    fr.partial = partial;
    for (int i = 0; i < n_obs && rc == ANET_OK; i++)
        if (obs[i].segment_end)
            rc = obs[i].segment_end(obs[i].ctx, &fr, err);
    return rc;
}

/* The first step after `after` at or beyond a multiple of every (> 0)
 * simulated time; INT64_MAX without. */
static int64_t checkpoint_after(const anet_sim *sim, double every, int64_t after)
{
    if (!(every > 0.0))
        return INT64_MAX;
    int64_t k = (int64_t)floor(after * sim->dt / every) - 1;
    if (k < 0)
        k = 0;
    for (;; k++) {
        double s = ceil(k * every / sim->dt - 1e-9);
        if (s >= (double)INT64_MAX / 2)
            return INT64_MAX;
        if ((int64_t)s > after)
            return (int64_t)s;
    }
}

/* A checkpoint where the run would go on from force value k (begun or
 * not), with the next check at next_check. */
static int take_checkpoint(anet_sim *sim, const anet_sim_hooks *h, int k, int begun,
                           int64_t next_check, anet_error *err)
{
    sim->run_segment = k;
    sim->run_begun = begun;
    sim->run_next_check = next_check;
    return h->checkpoint(h->checkpoint_ctx, sim, err);
}

int anet_sim_run(anet_sim *sim, anet_observer *obs, int n_obs, const anet_sim_hooks *hooks,
                 anet_error *err)
{
    static const anet_sim_hooks no_hooks;
    const anet_sim_hooks *h = hooks != NULL ? hooks : &no_hooks;
    const int64_t chunk = 2048;
    int64_t check = anet_sim_time_to_step(sim, sim->scene->dynamics.check_every);
    if (check < 1)
        check = 1;
    int64_t next_check = sim->run_next_check > sim->step ? sim->run_next_check : sim->step + check;
    int64_t next_progress = sim->step + chunk;
    const double every = h->checkpoint != NULL ? h->checkpoint_every : 0.0;
    int64_t next_ckpt = checkpoint_after(sim, every, sim->step);
    int rc = ANET_OK, probe = 0, begun = sim->run_begun;
    sim->switched = h->switched;
    sim->switched_ctx = h->switched_ctx;
    if (h->progress) /* where it starts (a stop asked for already is seen at the first update) */
        h->progress(h->progress_ctx, sim, sim->step, sim->total_steps);
    for (int k = sim->run_segment; k < sim->n_segments && rc == ANET_OK; k++, begun = 0) {
        const anet_segment *seg = &sim->segments[k];
        if (!begun) {
            if (seg->force != sim->force || k == 0)
                anet_sim_set_force(sim, seg->force);
            for (int i = 0; i < n_obs && rc == ANET_OK; i++)
                if (obs[i].segment_begin)
                    rc = obs[i].segment_begin(obs[i].ctx, seg, err);
            if (rc == ANET_OK)
                rc = observe_due(sim, obs, n_obs, seg, err);
        }
        while (rc == ANET_OK && sim->step < seg->step_end) {
            int64_t next = min64(seg->step_end, min64(next_check, next_progress));
            next = min64(next, next_ckpt);
            for (int i = 0; i < n_obs; i++)
                next = min64(next, obs[i].next_step(obs[i].ctx, seg, sim->step + 1));
            if ((rc = anet_sim_advance(sim, next)) != ANET_OK) {
                rc = step_failed(sim, rc, err);
                break;
            }
            if (sim->step >= next_check || sim->step == seg->step_end) {
                rc = anet_sim_check_finite(sim, err);
                next_check = sim->step + check;
                probe = rc == ANET_OK;
                if (rc != ANET_OK)
                    break;
                note_chatter(sim);
            }
            rc = observe_due(sim, obs, n_obs, seg, err);
            if (rc == ANET_OK && probe) {
                /* the probe's steps stop short of the next observed step and
                 * of the segment's end */
                int64_t last = seg->step_end - 1;
                for (int i = 0; i < n_obs; i++)
                    last = min64(last, obs[i].next_step(obs[i].ctx, seg, sim->step + 1) - 1);
                rc = check_stable(sim, last, err);
                probe = 0;
            }
            if (rc == ANET_OK && sim->step >= next_ckpt && sim->step < seg->step_end) {
                rc = take_checkpoint(sim, h, k, 1, next_check, err);
                next_ckpt = checkpoint_after(sim, every, sim->step);
            }
            if (rc == ANET_OK && sim->step >= next_progress) {
                next_progress = sim->step + chunk;
                if (h->progress && h->progress(h->progress_ctx, sim, sim->step, sim->total_steps)) {
                    /* asked to stop (a signal): a checkpoint to go on from,
                     * then the force value it is in, what it averaged so
                     * far, marked partial */
                    if (h->checkpoint != NULL)
                        rc = take_checkpoint(sim, h, k, 1, next_check, err);
                    if (rc == ANET_OK)
                        rc = segment_end(sim, obs, n_obs, seg, 1, err);
                    if (rc == ANET_OK)
                        rc = anet_error_set(err, ANET_EINTR,
                                            "interrupted at t = %g (step %lld), in force value "
                                            "%d of %d",
                                            (double)sim->step * sim->dt, (long long)sim->step,
                                            k + 1, sim->n_segments);
                    return rc;
                }
            }
        }
        if (rc == ANET_ENUMERIC) {
            /* the force value the run stopped in: what it averaged so far,
             * marked partial (the stop's message stays in err) */
            anet_error end_err;
            anet_error_reset(&end_err);
            segment_end(sim, obs, n_obs, seg, 1, &end_err);
            break;
        }
        if (rc != ANET_OK)
            break;
        rc = segment_end(sim, obs, n_obs, seg, 0, err);
        /* between stages, or where a checkpoint fell at the value's end */
        if (rc == ANET_OK && h->checkpoint != NULL && k + 1 < sim->n_segments &&
            (sim->segments[k + 1].stage != seg->stage || sim->step >= next_ckpt)) {
            rc = take_checkpoint(sim, h, k + 1, 0, next_check, err);
            next_ckpt = checkpoint_after(sim, every, sim->step);
        }
    }
    if (rc == ANET_OK && h->progress)
        h->progress(h->progress_ctx, sim, sim->step, sim->total_steps);
    sim->switched = NULL;
    return rc;
}

int anet_sim_lambda_worst(const anet_sim *sim, double rel_tol, double *lambda, double *f_max,
                          anet_error *err)
{
    const anet_lattice *lat = sim->lat;
    double f = 0.0;
    for (int k = 0; k < sim->n_segments; k++)
        f = fmax(f, sim->segments[k].force);
    if (f_max != NULL)
        *f_max = f;
    double *fa = calloc((size_t)(lat->n_slots > 0 ? lat->n_slots : 1), sizeof *fa);
    if (fa == NULL)
        return anet_error_set(err, ANET_ENOMEM, "out of memory for the stability estimate");
    for (int l = 0; l < sim->n_links; l++)
        fa[sim->link_slot[l]] = f;
    int rc = anet_hessian_lambda_max(lat, sim->x, sim->y, fa, sim->scene->activity.cutoff, 2000,
                                     rel_tol, lambda);
    free(fa);
    if (rc != ANET_OK)
        return anet_error_set(err, rc, "out of memory for the stability estimate");
    return ANET_OK;
}
