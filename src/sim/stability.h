/* Where explicit methods fail, detected (docs/methods.md, "Stability").
 *
 * With the ON/OFF states frozen the dynamics is the gradient flow of
 *   E = H + sum over slots of fa_s v(|r_i - r_j|)
 * (fa_s the slot's active force w f, v(L) = L above the soft length up to
 * a constant; bond.h), so along the exact flow E never
 * rises. A method inside its stability region inherits that for small
 * enough steps; beyond it the stiffest mode grows, as a blow-up or as a
 * bounded but wrong oscillation, and E rises in some step. The probe runs
 * a copy of the simulation's state with a stepper of its own, so the
 * simulation is not touched.
 */
#ifndef ANET_STABILITY_H
#define ANET_STABILITY_H

#include "core/error.h"
#include "sim/sim.h"

/* E at (x, y) with per-slot active forces fa (NULL: none) and soft length
 * ls: v(L) = L - ls/2 above ls, its smooth continuation below (bond.h). */
double anet_frozen_energy(const anet_lattice *lat, const double *x, const double *y,
                          const double *fa, double ls);

typedef struct {
    int rose;         /* E rose by more than 1e-12 relative in some step */
    int first_step;   /* the first such step (1-based), 0 if none */
    double max_rise;  /* largest relative rise (E_{k+1} - E_k) / |E_k| */
    int finite;       /* every position stayed finite */
    double e0, e_end; /* E at the start and after the last step */
} anet_stability_probe;

/* Runs `steps` steps of method (a stepper name) with step dt from sim's
 * current positions, the active forces frozen as sim->fa holds them, and
 * reports on E. ANET_OK, ANET_EINPUT (unknown method), ANET_ENOMEM. */
int anet_stability_run(const anet_sim *sim, const char *method, double dt, int steps,
                       anet_stability_probe *probe, anet_error *err);

/* As anet_stability_run from positions (x0, y0) (n_nodes each; NULL: sim's)
 * instead of sim's, stopping after the first rise when stop_at_rise is
 * nonzero, and writing the positions after the last step taken into
 * (x_end, y_end) (n_nodes each, caller-owned; NULL: not wanted). Same
 * returns. */
int anet_stability_trace(const anet_sim *sim, const double *x0, const double *y0,
                         const char *method, double dt, int steps, int stop_at_rise,
                         anet_stability_probe *probe, double *x_end, double *y_end,
                         anet_error *err);

#endif
