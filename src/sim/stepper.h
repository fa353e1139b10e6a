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

#include "sim/forces.h"

typedef struct anet_stepper anet_stepper;

typedef struct {
    const char *name;
    const char *description;
    int force_evals; /* force evaluations per step; 0: it varies (rkc: its stages) */
    int order;       /* formal order for frozen states (the study's heun: 2, but 1 with
                        rotating ON active links) */
    int n_scratch;   /* node-sized scratch arrays it needs */
    void (*step)(anet_stepper *st, const double *fa, double dt, double *x, double *y);
    double stability;      /* c of dt_max = c / lambda_max on the negative real axis; 0: none
                              (rkc sizes its stages to the step) */
    int stops_on_switches; /* 1: integrate each piece between the switching times of events
                              switching exactly (the simulation splits the step) */
} anet_stepper_type;

struct anet_stepper {
    const anet_stepper_type *type;
    anet_forces *forces;
    int n;                   /* nodes */
    double **s;              /* n_scratch arrays of n doubles */
    long force_evals;        /* evaluations done so far */
    const anet_lattice *lat; /* the network, and the forces' cutoff (rkc's bound) */
    double cutoff;
    int stages;                              /* rkc: the stages of the last step */
    double rho;                              /* rkc: the spectral-radius bound of the last step */
    double fire_dt, fire_dt_max, fire_alpha; /* relax: FIRE's step, its cap, its mixing */
    int fire_positive;                       /* relax: steps since the power was last <= 0 */
    int newton_iters, cg_iters;              /* backward-euler: of the last step */
    double *work; /* backward-euler: 5 interleaved vectors of 2 n doubles (made at alloc) */
    void *ode;    /* adaptive: GSL's stepper, control and evolve state (stepper.c) */
    double tol;   /* adaptive: absolute local error tolerance (b); set by the simulation */
    long ode_steps, ode_failures; /* adaptive: steps taken, and intervals it could not finish */
    long eval_budget;             /* adaptive: give an interval up (non-finite positions) once
                                     force_evals passes this; 0: no limit */
};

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

/* A stepper of type t on lat (forces with the given cutoff). NULL if out of
 * memory. */
anet_stepper *anet_stepper_alloc(const anet_stepper_type *t, const anet_lattice *lat,
                                 double cutoff);

/* Frees; NULL is a no-op. */
void anet_stepper_free(anet_stepper *st);

/* One step of length dt from (x, y) in place, per-slot active forces fa
 * (NULL: none). */
void anet_stepper_apply(anet_stepper *st, const double *fa, double dt, double *x, double *y);

#endif
