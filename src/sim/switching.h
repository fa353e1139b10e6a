/* Switching of active links between ON (force f) and OFF (force 0).
 *
 * telegraph: the study's per-step law. Per step dt a link that is OFF stays
 *   OFF with probability (1-P) + P e^{-dt/tau}, one that is ON stays ON with
 *   probability P + (1-P) e^{-dt/tau}; at step 0 each link is ON with
 *   probability P. Rather than one random number per link per step, each
 *   link draws the length of its dwell directly: the number of steps k >= 1
 *   until it leaves a state it left with probability q per step is geometric,
 *   Pr(k) = (1-q)^{k-1} q, with q_on = (1-P)(1 - e^{-dt/tau}) and
 *   q_off = P(1 - e^{-dt/tau}). This is the same Markov chain in law, link
 *   by link, and costs one random number per switch. Pending switches sit in
 *   a timing wheel of 1024 steps (later ones in a heap until they come
 *   within range), so a step costs O(1) plus O(1) per switch.
 * mean-field: no switching; every active link carries P*f (state reads ON).
 * frozen: states drawn once at step 0 with probability P, never switched.
 * events: the continuous-time telegraph process itself: link k leaves ON at
 *   rate (1-P)/tau and OFF at rate P/tau, its switching times drawn once
 *   from its stream (exponential dwells in continuous time), so the
 *   realisation is the same for every dt. A fixed-step method sees, during
 *   step k, the state at t_k = k dt: a switch at time t takes effect at step
 *   ceil(t / dt), and two switches before the same boundary cancel. Sampled
 *   on the grid this is the telegraph law above, in law; against the
 *   continuous process it moves each switch by less than dt (an O(dt)
 *   error of the trajectory, docs/methods.md).
 *
 * Link k draws from its own stream (seed, k): results do not depend on the
 * order links are visited in.
 */
#ifndef ANET_SWITCHING_H
#define ANET_SWITCHING_H

#include <stddef.h>
#include <stdint.h>

#include "core/blob.h"

#include "scene/scene.h"

typedef struct anet_switching anet_switching;

typedef struct {
    anet_switching_kind kind;
    int n_links;   /* number of active links, >= 0 */
    double p_on;   /* P in [0, 1] */
    double tau;    /* > 0 */
    double dt;     /* > 0 */
    uint64_t seed; /* activity.seed */
} anet_switching_desc;

/* Draws the states at step 0 and schedules each link's first switch.
 * Returns NULL if out of memory. */
anet_switching *anet_switching_alloc(const anet_switching_desc *desc);

/* Frees; NULL is a no-op. */
void anet_switching_free(anet_switching *sw);

/* Per-link states (1 = ON, 0 = OFF) valid for the current step. Read-only;
 * owned by sw. For mean-field, all 1. */
const unsigned char *anet_switching_states(const anet_switching *sw);

/* The step whose states anet_switching_states holds (0 after alloc). */
int64_t anet_switching_step(const anet_switching *sw);

/* Advances the states by one step (from step s to s+1). The links that
 * switched are written to changed[0..return-1] (changed must hold n_links
 * entries); returns their number. */
int anet_switching_advance(anet_switching *sw, int *changed);

/* As anet_switching_advance, and for events also every individual switch
 * of the step in the order processed: ev_time[k] (absolute time, within
 * (t_step, t_step + dt]) and ev_link[k] for k < *n_ev (the arrays must hold
 * ev_cap entries; beyond that the log stops, *n_ev = -1). Two switches of
 * one link in the step both appear. For other kinds *n_ev = 0. */
int anet_switching_advance_log(anet_switching *sw, int *changed, double *ev_time, int *ev_link,
                               int ev_cap, int *n_ev);

/* Step at which the next switch of any link happens (INT64_MAX if none), so a
 * caller can skip the steps in between without calling advance for each. */
int64_t anet_switching_next_event(const anet_switching *sw);

/* Number of links currently ON. */
int anet_switching_count_on(const anet_switching *sw);

/* events: the time of link's next switch (INFINITY if none): for methods
 * that stop on switching times. */
double anet_switching_next_time(const anet_switching *sw, int link);

/* The weight of a link's force for the current step: 1 or 0 (ON/OFF) for
 * telegraph and frozen, P for mean-field. */
double anet_switching_weight(const anet_switching *sw, int link);

/* Sets the states of the current step to on[0..n_links-1] (nonzero: ON)
 * without switching (for drawing a stored frame: `anet render`); the
 * pending switches are left as they are. Mean-field links stay ON. */
void anet_switching_set_states(anet_switching *sw, const unsigned char *on);

/* Checkpoints: the whole state (states, random streams, pending switches)
 * into b; ANET_OK or ANET_ENOMEM. */
int anet_switching_save(const anet_switching *sw, anet_blob *b);

/* Reads what anet_switching_save wrote into sw, made from the same desc.
 * ANET_OK, or ANET_EINPUT with why (size why_n) saying what does not fit
 * (another kind or number of links, a state out of range, a switch not
 * after the step, bytes missing). sw is then not to be used. */
int anet_switching_restore(anet_switching *sw, anet_blob_in *r, char *why, size_t why_n);

#endif
