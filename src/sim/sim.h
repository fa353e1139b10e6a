/* A simulation: the network built from a scene (lattice, pattern, dilution,
 * jitter, switching, stepper) and the protocol loop that drives it.
 *
 * Time: step s is at t = s dt. The protocol is a list of force values
 * (scene.h, anet_scene_forces); value k runs round(time/dt) steps from the
 * step where value k-1 ended, the state carrying over. During step s the
 * active links hold their states S_s; switching moves them to S_{s+1} after
 * the step.
 *
 * Observers: the loop knows nothing of files. Each observer says which step
 * it wants next and what it needs computed there; the loop runs the stepper
 * up to the nearest such step, computes the union of what the observers due
 * there need (once), and calls them. Per-step work is only forces and
 * switching.
 */
#ifndef ANET_SIM_H
#define ANET_SIM_H

#include <stdint.h>

#include "core/blob.h"
#include "core/error.h"
#include "scene/scene.h"
#include "sim/lattice.h"
#include "sim/pattern.h"
#include "sim/stepper.h"
#include "sim/switching.h"

/* What an observer needs computed (bit flags). */
enum {
    ANET_NEED_RG = 1u << 0,     /* rg, rg_a, rg_p */
    ANET_NEED_ENERGY = 1u << 1, /* energy */
    ANET_NEED_STRESS = 1u << 2, /* sxx, syy, sxy, sigma_mean */
    ANET_NEED_DPL = 1u << 3     /* d_pl */
};

typedef struct anet_sim anet_sim;

/* One force value of the protocol. */
typedef struct {
    int index; /* 0-based among all force values */
    int stage; /* its protocol stage */
    double force;
    int64_t step_begin, step_end; /* it runs steps step_begin .. step_end-1 */
    int64_t step_average;         /* first step of its averaging window */
} anet_segment;

/* What an observer sees at a step. Arrays are owned by the simulation and
 * valid during the call only. */
typedef struct {
    const anet_sim *sim;
    const anet_segment *segment;
    int64_t step;
    double t;
    const double *x, *y;
    int n_on;
    unsigned computed; /* ANET_NEED_* flags of the fields below that are valid */
    int partial;       /* segment_end of a force value the run stopped in, at the stop */
    double rg, rg_a, rg_p, energy, d_pl;
    const double *sxx, *syy, *sxy, *sigma_mean;
} anet_frame;

typedef struct {
    void *ctx;
    unsigned needs; /* for observe */
    /* smallest step >= from that it wants to observe, or INT64_MAX */
    int64_t (*next_step)(void *ctx, const anet_segment *seg, int64_t from);
    int (*observe)(void *ctx, const anet_frame *frame, anet_error *err);
    /* optional: called when a force value begins / ends (end: with
     * end_needs computed at its last step) */
    int (*segment_begin)(void *ctx, const anet_segment *seg, anet_error *err);
    unsigned end_needs;
    int (*segment_end)(void *ctx, const anet_frame *frame, anet_error *err);
} anet_observer;

/* Called at the start (its result unused) and every few thousand steps
 * with the progress so far; may call anet_sim_rg. Returns nonzero to stop the run: the force value
 * it is in ends there (observers' segment_end with frame->partial set) and anet_sim_run returns
 * ANET_EINTR naming the time and step. */
typedef int (*anet_progress_fn)(void *ctx, const anet_sim *sim, int64_t step, int64_t total);

/* What anet_sim_run calls besides the observers (every field may be 0).
 * checkpoint, when set, is called with everything observed and checked up
 * to the current step (the place the run would go on from:
 * sim->run_segment, run_begun, run_next_check): at every stage boundary
 * but the last (the stage's last force value ended, the next not begun),
 * at the first step at or after each multiple of checkpoint_every
 * simulated time (> 0; within a force value, or at its end, which is then
 * the next boundary's), and when progress asks the run to stop (before
 * the force value is ended as partial). A failure stops the run. */
typedef struct {
    anet_progress_fn progress;
    void *progress_ctx;
    int (*checkpoint)(void *ctx, const anet_sim *sim, anet_error *err);
    void *checkpoint_ctx;
    double checkpoint_every;
    /* after each step whose switching changed links: the links (their
     * indices among the active links) whose state for the switching's
     * step (anet_switching_step(sim->sw)) differs from the step before;
     * NULL: not told */
    void (*switched)(void *ctx, const anet_sim *sim, const int *links, int n);
    void *switched_ctx;
} anet_sim_hooks;

struct anet_sim {
    const anet_scene *scene;
    anet_lattice *lat;
    const anet_pattern_type *pattern;
    double pattern_param;       /* square side or periphery width (b) */
    unsigned char *slot_active; /* per slot: active link that survived dilution */
    int n_active_intact;        /* active links chosen on the intact sheet */
    int n_links;                /* active links after dilution */
    int *link_slot;             /* slot of each active link */
    unsigned char *node_active;
    int n_active_nodes;
    anet_switching *sw;
    anet_stepper *stepper;
    double *x, *y;
    double *fa; /* per slot active force this step */
    double dt;
    int64_t step;
    double force;
    int n_segments;
    anet_segment *segments;
    int64_t total_steps;
    int *changed; /* scratch for switching */
    /* anet_sim_run's hooks' switched, for its duration (NULL otherwise) */
    void (*switched)(void *ctx, const anet_sim *sim, const int *links, int n);
    void *switched_ctx;
    double *ev_time; /* events with a stepper that stops on switches: the step's switches */
    int *ev_link, ev_cap;
    double *stress[4];  /* sxx, syy, sxy, sigma_mean, allocated on first need */
    double *fa_probe;   /* the instability check's copy of fa, allocated on first need */
    double *probe_work; /* its n_nodes scratch for the springs' bound, likewise */
    /* Bounded chatter (anet_sim_run): ON links whose active stiffness is
     * beyond the method's step (anet_sim_chatter_count), seen at checks. */
    double chatter_t;          /* time of the first check that found one; < 0: none yet */
    int64_t chatter_step;      /* its step */
    int chatter_max;           /* most found at one check */
    int chatter_rises;         /* checks whose energy rise was told to be chatter */
    double chatter_springs_dt; /* the smallest springs' limit c / lambda at those checks */
    double springs_ever;       /* bound on the spring Hessian in every state (0: not yet) */
    char
        auto_reason[1024]; /* dynamics.method = "auto": why the stepper was picked ("" otherwise) */
    /* Where anet_sim_run goes on from: force value run_segment, begun
     * (its segment_begin and first observations done) or not, the next
     * check at step run_next_check (0: check_every from the start). 0, 0, 0
     * after anet_sim_alloc; set at each checkpoint and by anet_sim_restore. */
    int run_segment, run_begun;
    int64_t run_next_check;
};

/* Builds the network of a scene, ready at step 0 (scene must outlive sim).
 * Returns NULL with err set (ANET_EINPUT: unknown method; ANET_ENOMEM). */
anet_sim *anet_sim_alloc(const anet_scene *scene, anet_error *err);

/* Frees; NULL is a no-op. */
void anet_sim_free(anet_sim *sim);

/* Step nearest to absolute time t. */
int64_t anet_sim_time_to_step(const anet_sim *sim, double t);

/* Sets the force of every active link to f (weights from switching). */
void anet_sim_set_force(anet_sim *sim, double f);

/* Runs the whole protocol, calling the observers. Returns ANET_OK, an
 * observer's failure, or ANET_ENUMERIC (with time and step in err) when the
 * positions stop being finite or blow up, or, for a method with a stability
 * limit and unless dynamics.allow_unstable, when the run blows up: at every
 * check (dynamics.check_every) one step is taken with the frozen-state
 * energy E measured before and after it (the step's own ON links); E never
 * rises along the exact flow, so a rise is measured on four more steps, and
 * two rises tell that the method is beyond its limit somewhere. Then the
 * springs decide: if dt is within the limit of the spring network alone
 * (c / lambda of the Hessian without active terms), the rise is bounded
 * chatter of active bonds (their force has the bounded magnitude |f|, so a
 * stable spring network keeps them bounded) and the run goes on, counting
 * it in chatter_*; otherwise the run stops with the springs' limit at that
 * state (docs/methods.md, "Chatter is not blow-up"). Where dt is within
 * the limit of the spring network in every state (c over 2 max over nodes
 * of the sum of their bonds' K: 0.167 for heun on the intact lattice) the
 * springs cannot blow up, so one rise is chatter and the first one ends
 * the probing for the run. At every check the ON
 * links beyond the method's step are counted into chatter_t, chatter_max.
 * A step the stepper itself could not finish (anet_stepper_apply) stops
 * the run at once, at that step: ANET_ENUMERIC, with the message
 * anet_sim_check_finite gives for the non-finite positions it leaves, or
 * ANET_ENOMEM, told as out of memory. When the run stops with ANET_ENUMERIC,
 * observers with segment_end get the unfinished force value with
 * frame->partial set. */
int anet_sim_run(anet_sim *sim, anet_observer *obs, int n_obs, const anet_sim_hooks *hooks,
                 anet_error *err);

/* Checkpoints of a simulation: the sections "SIM " (the place the run
 * goes on from, positions, active forces, the instability check's
 * findings), "SWIT" (switching) and "STEP" (the stepper) into b, as they
 * are at a checkpoint call (anet_sim_hooks). ANET_OK or ANET_ENOMEM. */
int anet_sim_save(const anet_sim *sim, anet_blob *b);

/* Puts the state anet_sim_save wrote (in the record of n bytes at p, its
 * sections checked: io/ckpt.h) into sim, made by anet_sim_alloc from the
 * same scene, so that anet_sim_run goes on from there exactly. ANET_OK, or
 * ANET_EINPUT naming `name` and what does not fit (another network,
 * protocol or method, values out of range, a section missing); sim is then
 * not to be run. */
int anet_sim_restore(anet_sim *sim, const void *p, size_t n, const char *name, anet_error *err);

/* ANET_OK if every node is finite and within 10 (rows + cols) + 100 b of
 * its undeformed place; otherwise ANET_ENUMERIC with the time, step, node
 * and method in err (the check anet_sim_run makes every
 * dynamics.check_every). */
int anet_sim_check_finite(const anet_sim *sim, anet_error *err);

/* Steps from the current step up to step `to` (no observers, no checks),
 * switching between steps. Returns ANET_OK, or the status of a step that
 * failed (anet_stepper_apply: ANET_ENOMEM, or ANET_ENUMERIC with the
 * positions left non-finite), stopping there: sim->step then counts the
 * failed step, and the state is not one to go on from. */
int anet_sim_advance(anet_sim *sim, int64_t to);

/* The largest eigenvalue of the frozen-state Hessian at the current
 * positions in the worst case of the protocol: every active link ON at its
 * largest force (f_max = max(0, largest f of the protocol), into *f_max if
 * not NULL), by Lanczos iteration to rel_tol (hessian.h). ANET_OK or
 * ANET_ENOMEM with err set. */
int anet_sim_lambda_worst(const anet_sim *sim, double rel_tol, double *lambda, double *f_max,
                          anet_error *err);

/* The ON active links whose active stiffness the method cannot follow at
 * dt: 2 fa max(s(L)/L, s'(L)) dt > c (bond.h; c the stepper's stability
 * constant, the factor 2 as the bond's two ends both move). Such a bond
 * flips direction every step with an amplitude of about |f| dt: with the
 * bare law every ON bond shorter than |f| dt (2 / c). 0 for methods
 * without a stability limit. */
int anet_sim_chatter_count(const anet_sim *sim);

/* The largest eigenvalue of the frozen-state Hessian once a sheet has
 * folded under ON links of force f with soft length ls (activity.cutoff):
 * 0 when f <= K b - ls (no ON bond reaches ls), INFINITY for the bare law
 * (ls = 0: the stiffness f / L grows without limit), else the fit
 *   6 K + 10 f^1.08 / ls^0.74
 * to the largest lambda_max over 1000 time units of the study's four
 * 50 x 50 sheets at phi ~ 0.2, f = 1.2, 3 and 6, ls = 0.01, 0.02, 0.05,
 * 0.1 (and 0.4 at f = 2, 6) (docs/methods.md, "The limit once folded"):
 * within -31 % and +35 % of every measured value. */
double anet_sim_fold_lambda(double f, double ls);

/* Threads for one run (dynamics.threads = "auto"). A sheet smaller than
 * ANET_THREADS_MIN_NODES nodes runs on one: below it a step is too short
 * for the threads' hand-over to pay (docs/benchmarks.md, "Threads"). A
 * larger one takes the cores its run may use (anet_sim_set_core_share),
 * at most one per ANET_THREADS_MIN_ROWS rows. */
#define ANET_THREADS_MIN_NODES 10000
#define ANET_THREADS_MIN_ROWS  16
int anet_sim_auto_threads(int rows, int cols);

/* The cores a run of this process may use for its threads: cores > 0 sets
 * it (a sweep running J runs at once gives each run's process its cores
 * over J, at least 1); 0, the start, means every core the process may run
 * on (core/team.h, anet_cpus_available). */
void anet_sim_set_core_share(int cores);

/* The length at which an isolated bond with active force f (ON) and soft
 * length ls is at rest: K (L - 1) + f s(L) = 0 (bond.h); 0 for the bare
 * law at f >= K b (the bond collapses), 1 - f for f <= 0. */
double anet_bond_equilibrium(double f, double ls);

/* The frame observers would see at the current state, in force value seg,
 * with needs (ANET_NEED_*) computed (for drawing stored frames: `anet
 * render`). ANET_OK, or ANET_ENOMEM with err set. */
int anet_sim_frame(anet_sim *sim, unsigned needs, const anet_segment *seg, anet_frame *fr,
                   anet_error *err);

/* Current Rg (for progress lines). */
double anet_sim_rg(const anet_sim *sim);

#endif
