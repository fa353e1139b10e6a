/* Steppers: one step of dr/dt = F(r) (gamma = 1) with the active forces of the
 * step held fixed (switching happens between steps). A type table, selected
 * by name from the scene, as GSL's gsl_odeiv2_step_type.
 *
 *   euler      r1 = r + dt F(r)
 *   heun       the study's scheme: active force evaluated once, at r:
 *              r* = r + dt (Fe(r) + Fa(r))
 *              r1 = r + dt ((Fe(r) + Fe(r*))/2 + Fa(r))
 *              second order for springs alone, first order once ON active
 *              links rotate (Fa(r*) != Fa(r)).
 *   heun-full  the textbook Heun: r1 = r + dt (F(r) + F(r*))/2, both stages
 *              seeing spring and active forces; second order.
 *   rk4        classical fourth-order Runge-Kutta.
 *   rkc        Runge-Kutta-Chebyshev, second order, damped (epsilon = 2/13;
 *              Sommeijer, Shampine and Verwer 1998): s stages whose
 *              stability interval [-beta(s), 0], beta about 0.65 s^2, covers
 *              dt times the spectral radius, bounded anew every step
 *              (anet_hessian_gershgorin at the step's start: it grows as
 *              active bonds shorten), so its dt is limited by accuracy, not
 *              by stiffness. Both the spring and the active force in every
 *              stage, as heun-full.
 *   backward-euler  implicit: r1 = r + dt F(r1), first order, L-stable, so
 *              stable at any dt. r1 minimises Phi(r) = E(r) + |r - r0|^2 /
 *              (2 dt) (E the frozen-state energy), found by Newton's method
 *              with the Hessian I + dt H applied matrix-free
 *              (anet_hessian_apply) inside conjugate gradients (truncated
 *              at negative curvature) and a backtracking line search on
 *              Phi; no matrix is formed.
 *   adaptive   explicit embedded Runge-Kutta with error control (GSL's
 *              gsl_odeiv2 Cash-Karp 4(5)): across each dt, as many steps of
 *              its own as dynamics.tolerance needs; with events switching
 *              the simulation hands it the pieces between switching times,
 *              so it steps exactly onto them (stops_on_switches).
 *   relax      not a time integrator: FIRE (Bitzek et al. 2006), one
 *              iteration per step, descending to the minimum of the
 *              frozen-state energy (for mean-field switching: the
 *              mean-field steady state). Its "time" has no meaning; only
 *              the state it settles in does (docs/methods.md).
 */
#ifndef ANET_STEPPER_H
#define ANET_STEPPER_H

#include "core/blob.h"
#include "sim/forces.h"

/* A stepper: its type, the force work space, scratch arrays and the
 * type's own state (stepper.c). Opaque: read through the accessors below. */
typedef struct anet_stepper anet_stepper;

/* Settings fixed when a stepper is made (anet_stepper_alloc; NULL: all
 * defaults). */
typedef struct {
    double tolerance; /* adaptive: absolute local error tolerance (b), > 0; 0: 1e-6 */
    int threads;      /* threads of a force evaluation (anet_forces_set_threads); 0, 1: one */
} anet_stepper_desc;

/* The method-specific counters (anet_stepper_get_counters); 0 for the
 * methods they do not belong to. */
typedef struct {
    int rkc_stages;               /* rkc: the stages of the last step */
    double rkc_rho;               /* rkc: the spectral-radius bound of the last step */
    int newton_iters, cg_iters;   /* backward-euler: of the last step */
    long ode_steps, ode_failures; /* adaptive: steps taken so far, and intervals it could
                                     not finish */
} anet_stepper_counters;

/* A stepper type, as GSL's gsl_odeiv2_step_type: what callers read (name
 * to stops_on_switches) and the method itself (the function pointers, for
 * stepper.c: a type with private state makes it with alloc and frees it
 * with free; NULL alloc: none). */
typedef struct {
    const char *name;
    const char *description;
    int force_evals;       /* force evaluations per step; 0: it varies (rkc: its stages) */
    int order;             /* formal order for frozen states (the study's heun: 2, but 1 with
                              rotating ON active links) */
    int n_scratch;         /* node-sized scratch arrays it needs */
    double stability;      /* c of dt_max = c / lambda_max on the negative real axis; 0: none
                              (rkc sizes its stages to the step) */
    int stops_on_switches; /* 1: integrate each piece between the switching times of events
                              switching exactly (the simulation splits the step) */
    /* its state for a network of lat->n_nodes nodes with the settings desc
     * (never NULL here); NULL if out of memory */
    void *(*alloc)(const anet_lattice *lat, const anet_stepper_desc *desc);
    void (*free)(void *state); /* NULL is a no-op */
    /* one step, as anet_stepper_apply; state: what alloc made (NULL without) */
    int (*step)(anet_stepper *st, void *state, const double *fa, double dt, double *x, double *y);
    /* its counters into c, which is zeroed first (NULL: it keeps none) */
    void (*counters)(const void *state, anet_stepper_counters *c);
    /* checkpoints: what it carries from step to step into b, and back from
     * r (0, or nonzero for values out of range); NULL: nothing */
    void (*save)(const anet_stepper *st, const void *state, anet_blob *b);
    int (*restore)(anet_stepper *st, void *state, anet_blob_in *r);
} anet_stepper_type;

/* rkc: the stability interval beta(s) of s >= 1 damped stages, and the
 * fewest stages (>= 2) whose interval holds h_rho = dt * spectral radius
 * (at most ANET_RKC_MAX_STAGES). */
#define ANET_RKC_MAX_STAGES 1000
double anet_rkc_beta(int s);
int anet_rkc_stages(double h_rho);

/* The stepper types, NULL-terminated, in the order they are documented. */
const anet_stepper_type *const *anet_stepper_types(void);

/* The type called name, or NULL. */
const anet_stepper_type *anet_stepper_lookup(const char *name);

/* A stepper of type t on lat (forces with the given cutoff; lat must
 * outlive it), with the settings desc (NULL: the defaults). NULL if out of
 * memory. */
anet_stepper *anet_stepper_alloc(const anet_stepper_type *t, const anet_lattice *lat, double cutoff,
                                 const anet_stepper_desc *desc);

/* Frees; NULL is a no-op. */
void anet_stepper_free(anet_stepper *st);

/* One step of length dt from (x, y) in place, per-slot active forces fa
 * (NULL: none). Returns ANET_OK; ANET_ENOMEM when the method needs memory
 * it cannot get (the positions untouched; none of the types here allocates
 * in a step: alloc makes what they need); or ANET_ENUMERIC when the method
 * could not finish the step (adaptive: a step size underflow, or the
 * evaluation budget spent), the positions then left non-finite. A
 * fixed-step method does not look at its result: a blow-up is for the
 * caller to find (anet_sim_check_finite). */
int anet_stepper_apply(anet_stepper *st, const double *fa, double dt, double *x, double *y);

/* Gives an interval up (ANET_ENUMERIC) once the force evaluations so far
 * pass max_evals; 0: no limit (the default). Only methods whose work per
 * step has no fixed bound look at it (adaptive). */
void anet_stepper_set_eval_budget(anet_stepper *st, long max_evals);

/* The total force (fx, fy) = F(x, y) with per-slot active forces fa (NULL:
 * none), counted as one force evaluation. */
void anet_stepper_eval(anet_stepper *st, const double *fa, const double *x, const double *y,
                       double *fx, double *fy);

/* Its type. */
const anet_stepper_type *anet_stepper_type_of(const anet_stepper *st);

/* Force evaluations so far (steps and anet_stepper_eval; a Hessian-vector
 * product counts as one). */
long anet_stepper_force_evals(const anet_stepper *st);

/* The method-specific counters into c. */
void anet_stepper_get_counters(const anet_stepper *st, anet_stepper_counters *c);

/* Checkpoints: its type's name, its force evaluations and what the type
 * carries from step to step (adaptive: its step size; relax: FIRE's step,
 * mixing and velocities) into b. */
void anet_stepper_save(const anet_stepper *st, anet_blob *b);

/* Reads what anet_stepper_save wrote into st (of the same type, on the
 * same network). ANET_OK, or ANET_EINPUT with why (size why_n) saying
 * what does not fit. */
int anet_stepper_restore(anet_stepper *st, anet_blob_in *r, char *why, size_t why_n);

/* The force work space the stepper evaluates with (for its kernel's name,
 * or evaluations that are not to be counted, as benchmarks time). */
anet_forces *anet_stepper_forces(anet_stepper *st);

#endif
