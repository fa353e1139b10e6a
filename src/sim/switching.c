#include "sim/switching.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include <gsl/gsl_rng.h>
#include <string.h>

#include "core/rng.h"

typedef struct {
    int64_t step;
    int link;
} pending;

/* Pending switches less than WHEEL steps ahead sit in a timing wheel: slot
 * (step mod WHEEL) lists the links due at that step, so a step costs O(1)
 * plus O(1) per switch. Later ones (dwells beyond WHEEL steps: a few per
 * cent at dt/tau = 0.01) wait in a min-heap and move to the wheel when they
 * come within range. Links that never switch (q = 0) are in neither. */
#define WHEEL 1024
#define NEVER (INT64_MAX / 4)

struct anet_switching {
    anet_switching_desc d;
    int64_t step;
    unsigned char *on;
    gsl_rng **rng; /* per link (telegraph only) */
    int *next;     /* per link: the next link in its wheel slot, -1 ends */
    int wheel[WHEEL];
    pending *heap; /* min-heap on (step, link) of switches >= WHEEL steps ahead */
    int n_heap;
    double *t_next;           /* events: per link, the time of its next switch */
    double rate_on, rate_off; /* events: rates of leaving ON, OFF */
    double q_on, q_off;       /* per-step leaving probabilities */
    double rlog_on, rlog_off; /* 1 / log(1 - q) */
    int n_on;
};

static int before(pending a, pending b)
{
    return a.step < b.step || (a.step == b.step && a.link < b.link);
}

static void heap_sift_down(pending *h, int n, int i)
{
    for (;;) {
        int l = 2 * i + 1, r = l + 1, m = i;
        if (l < n && before(h[l], h[m]))
            m = l;
        if (r < n && before(h[r], h[m]))
            m = r;
        if (m == i)
            return;
        pending t = h[i];
        h[i] = h[m];
        h[m] = t;
        i = m;
    }
}

static void heap_push(anet_switching *sw, pending p)
{
    pending *h = sw->heap;
    int i = sw->n_heap++;
    while (i > 0 && before(p, h[(i - 1) / 2])) {
        h[i] = h[(i - 1) / 2];
        i = (i - 1) / 2;
    }
    h[i] = p;
}

static pending heap_pop(anet_switching *sw)
{
    pending top = sw->heap[0];
    sw->heap[0] = sw->heap[--sw->n_heap];
    heap_sift_down(sw->heap, sw->n_heap, 0);
    return top;
}

/* Files link's next switch, due at step `due` (> sw->step). */
static void place(anet_switching *sw, int link, int64_t due)
{
    if (due >= NEVER)
        return;
    if (due - sw->step < WHEEL) {
        int slot = (int)(due & (WHEEL - 1));
        sw->next[link] = sw->wheel[slot];
        sw->wheel[slot] = link;
    } else {
        heap_push(sw, (pending){due, link});
    }
}

/* 1 / log(1 - q), with the limits q = 0 (never leaves: 0) and q = 1 (leaves
 * at once: -0, so that any log(u) < 0 gives k = 0) */
static double reciprocal_log(double q)
{
    if (q <= 0.0)
        return 0.0;
    if (q >= 1.0)
        return -0.0;
    return 1.0 / log1p(-q);
}

/* Steps k >= 1 until a link that leaves its state with probability q per
 * step does so: geometric, Pr(k) = (1-q)^(k-1) q, by inversion of one
 * uniform number u in (0, 1): k = 1 + floor(log(u) / log(1 - q)). */
static int64_t dwell_steps(gsl_rng *r, double q, double rlog)
{
    if (q <= 0.0)
        return NEVER;
    if (q >= 1.0)
        return 1;
    double k = floor(log(gsl_rng_uniform_pos(r)) * rlog);
    if (k > (double)(INT64_MAX / 8))
        return NEVER;
    return 1 + (int64_t)k;
}

/* events: the continuous time of link's next switch after time t:
 * exponential dwell at the rate of leaving its current state. */
static double next_switch_time(anet_switching *sw, int link, double t)
{
    double rate = sw->on[link] ? sw->rate_on : sw->rate_off;
    if (!(rate > 0.0))
        return INFINITY;
    return t - log(gsl_rng_uniform_pos(sw->rng[link])) / rate;
}

/* events: the step at whose start a switch at time t has taken effect. */
static int64_t step_of_time(const anet_switching *sw, double t)
{
    double k = ceil(t / sw->d.dt);
    return k >= (double)NEVER ? NEVER : (int64_t)k;
}

static int64_t schedule(anet_switching *sw, int link)
{
    if (sw->t_next != NULL)
        return step_of_time(sw, sw->t_next[link]);
    if (sw->on[link])
        return sw->step + dwell_steps(sw->rng[link], sw->q_on, sw->rlog_on);
    return sw->step + dwell_steps(sw->rng[link], sw->q_off, sw->rlog_off);
}

anet_switching *anet_switching_alloc(const anet_switching_desc *desc)
{
    anet_switching *sw = calloc(1, sizeof *sw);
    if (sw == NULL)
        return NULL;
    sw->d = *desc;
    int n = desc->n_links;
    sw->on = calloc(n > 0 ? n : 1, 1);
    if (sw->on == NULL)
        goto fail;
    if (desc->kind == ANET_SWITCH_MEAN_FIELD) {
        for (int k = 0; k < n; k++)
            sw->on[k] = 1;
        sw->n_on = n;
        return sw;
    }
    sw->rng = calloc(n > 0 ? n : 1, sizeof *sw->rng);
    if (sw->rng == NULL)
        goto fail;
    for (int k = 0; k < n; k++) {
        sw->rng[k] = anet_rng_alloc(desc->seed, (uint64_t)k);
        if (sw->rng[k] == NULL)
            goto fail;
        sw->on[k] = gsl_rng_uniform(sw->rng[k]) < desc->p_on;
        sw->n_on += sw->on[k];
    }
    if (desc->kind == ANET_SWITCH_FROZEN)
        return sw;
    if (desc->kind == ANET_SWITCH_EVENTS) {
        sw->rate_on = (1.0 - desc->p_on) / desc->tau;
        sw->rate_off = desc->p_on / desc->tau;
        sw->t_next = malloc((n > 0 ? n : 1) * sizeof *sw->t_next);
        if (sw->t_next == NULL)
            goto fail;
        for (int k = 0; k < n; k++)
            sw->t_next[k] = next_switch_time(sw, k, 0.0);
    }
    double leave = -expm1(-desc->dt / desc->tau);
    sw->q_on = (1.0 - desc->p_on) * leave;
    sw->q_off = desc->p_on * leave;
    sw->rlog_on = reciprocal_log(sw->q_on);
    sw->rlog_off = reciprocal_log(sw->q_off);
    sw->heap = malloc((n > 0 ? n : 1) * sizeof *sw->heap);
    sw->next = malloc((n > 0 ? n : 1) * sizeof *sw->next);
    if (sw->heap == NULL || sw->next == NULL)
        goto fail;
    for (int i = 0; i < WHEEL; i++)
        sw->wheel[i] = -1;
    for (int k = 0; k < n; k++)
        place(sw, k, schedule(sw, k));
    return sw;
fail:
    anet_switching_free(sw);
    return NULL;
}

void anet_switching_free(anet_switching *sw)
{
    if (sw == NULL)
        return;
    if (sw->rng != NULL)
        for (int k = 0; k < sw->d.n_links; k++)
            gsl_rng_free(sw->rng[k]);
    free(sw->rng);
    free(sw->heap);
    free(sw->next);
    free(sw->t_next);
    free(sw->on);
    free(sw);
}

const unsigned char *anet_switching_states(const anet_switching *sw)
{
    return sw->on;
}

int64_t anet_switching_step(const anet_switching *sw)
{
    return sw->step;
}

int64_t anet_switching_next_event(const anet_switching *sw)
{
    if (sw->next == NULL) /* mean-field, frozen */
        return INT64_MAX;
    for (int64_t s = sw->step + 1; s < sw->step + WHEEL; s++)
        if (sw->wheel[s & (WHEEL - 1)] >= 0)
            return s;
    return sw->n_heap > 0 ? sw->heap[0].step : INT64_MAX;
}

/* Records one switch of link at time t in the log, if there is room. */
static void log_event(double t, int link, double *ev_time, int *ev_link, int ev_cap, int *n_ev)
{
    if (n_ev == NULL || *n_ev < 0)
        return;
    if (*n_ev >= ev_cap) {
        *n_ev = -1;
        return;
    }
    ev_time[*n_ev] = t;
    ev_link[*n_ev] = link;
    ++*n_ev;
}

int anet_switching_advance_log(anet_switching *sw, int *changed, double *ev_time, int *ev_link,
                               int ev_cap, int *n_ev)
{
    if (n_ev != NULL)
        *n_ev = 0;
    sw->step++;
    if (sw->next == NULL)
        return 0;
    while (sw->n_heap > 0 && sw->heap[0].step - sw->step < WHEEL) {
        pending p = heap_pop(sw);
        place(sw, p.link, p.step);
    }
    int slot = (int)(sw->step & (WHEEL - 1)), n_changed = 0;
    int link = sw->wheel[slot];
    sw->wheel[slot] = -1;
    while (link >= 0) {
        int following = sw->next[link];
        unsigned char was = sw->on[link];
        sw->on[link] ^= 1;
        /* events: every further switch before this boundary too (an even
         * number of them cancels) */
        while (sw->t_next != NULL) {
            log_event(sw->t_next[link], link, ev_time, ev_link, ev_cap, n_ev);
            sw->t_next[link] = next_switch_time(sw, link, sw->t_next[link]);
            if (step_of_time(sw, sw->t_next[link]) > sw->step)
                break;
            sw->on[link] ^= 1;
        }
        if (sw->on[link] != was) {
            sw->n_on += sw->on[link] ? 1 : -1;
            changed[n_changed++] = link;
        }
        place(sw, link, schedule(sw, link));
        link = following;
    }
    return n_changed;
}

int anet_switching_advance(anet_switching *sw, int *changed)
{
    return anet_switching_advance_log(sw, changed, NULL, NULL, 0, NULL);
}

int anet_switching_count_on(const anet_switching *sw)
{
    return sw->n_on;
}

double anet_switching_next_time(const anet_switching *sw, int link)
{
    return sw->t_next != NULL ? sw->t_next[link] : INFINITY;
}

double anet_switching_weight(const anet_switching *sw, int link)
{
    if (sw->d.kind == ANET_SWITCH_MEAN_FIELD)
        return sw->d.p_on;
    return sw->on[link] ? 1.0 : 0.0;
}

/* The step a pending switch of link is due at, from the wheel and the heap
 * (NEVER when it has none): due[] for every link. */
static void pending_steps(const anet_switching *sw, int64_t *due)
{
    int n = sw->d.n_links;
    for (int k = 0; k < n; k++)
        due[k] = NEVER;
    for (int i = 0; i < WHEEL; i++) {
        /* slot i holds the switches due at the one step in (step, step + WHEEL) it stands for */
        int64_t at = sw->step + ((i - sw->step) & (WHEEL - 1));
        for (int link = sw->wheel[i]; link >= 0; link = sw->next[link])
            due[link] = at;
    }
    for (int h = 0; h < sw->n_heap; h++)
        due[sw->heap[h].link] = sw->heap[h].step;
}

int anet_switching_save(const anet_switching *sw, anet_blob *b)
{
    int n = sw->d.n_links;
    anet_blob_u32(b, (uint32_t)sw->d.kind);
    anet_blob_u64(b, (uint64_t)n);
    anet_blob_i64(b, sw->step);
    anet_blob_bytes(b, sw->on, (size_t)n);
    if (sw->rng != NULL)
        for (int k = 0; k < n; k++) {
            anet_blob_u32(b, (uint32_t)gsl_rng_size(sw->rng[k]));
            anet_blob_bytes(b, gsl_rng_state(sw->rng[k]), gsl_rng_size(sw->rng[k]));
        }
    if (sw->t_next != NULL)
        anet_blob_f64s(b, sw->t_next, (size_t)n);
    else if (sw->next != NULL) {
        int64_t *due = malloc((n > 0 ? n : 1) * sizeof *due);
        if (due == NULL)
            return ANET_ENOMEM;
        pending_steps(sw, due);
        for (int k = 0; k < n; k++)
            anet_blob_i64(b, due[k]);
        free(due);
    }
    return ANET_OK;
}

int anet_switching_restore(anet_switching *sw, anet_blob_in *r, char *why, size_t why_n)
{
    int n = sw->d.n_links;
    uint32_t kind = anet_blob_get_u32(r);
    uint64_t links = anet_blob_get_u64(r);
    int64_t step = anet_blob_get_i64(r);
    if (r->failed || kind != (uint32_t)sw->d.kind || links != (uint64_t)n) {
        snprintf(why, why_n, "switching of kind %u over %llu links, the scene's is %u over %d",
                 (unsigned)kind, (unsigned long long)links, (unsigned)sw->d.kind, n);
        return ANET_EINPUT;
    }
    if (step < 0 || step >= NEVER) {
        snprintf(why, why_n, "switching at step %lld", (long long)step);
        return ANET_EINPUT;
    }
    anet_blob_get(r, sw->on, (size_t)n);
    int n_on = 0;
    for (int k = 0; k < n; k++) {
        if (sw->on[k] > 1) {
            snprintf(why, why_n, "link %d in state %u (0 or 1)", k, sw->on[k]);
            return ANET_EINPUT;
        }
        n_on += sw->on[k];
    }
    if (sw->rng != NULL)
        for (int k = 0; k < n && !r->failed; k++) {
            uint32_t size = anet_blob_get_u32(r);
            if (size != gsl_rng_size(sw->rng[k])) {
                snprintf(why, why_n, "a random stream of %u bytes, this anet's have %zu",
                         (unsigned)size, gsl_rng_size(sw->rng[k]));
                return ANET_EINPUT;
            }
            anet_blob_get(r, gsl_rng_state(sw->rng[k]), size);
        }
    sw->step = step;
    if (sw->d.kind == ANET_SWITCH_MEAN_FIELD && n_on != n) {
        snprintf(why, why_n, "mean-field links not all ON");
        return ANET_EINPUT;
    }
    sw->n_on = n_on;
    if (sw->next == NULL)
        return r->failed ? ANET_EINPUT : ANET_OK;
    /* the pending switches, filed anew */
    for (int i = 0; i < WHEEL; i++)
        sw->wheel[i] = -1;
    sw->n_heap = 0;
    for (int k = 0; k < n && !r->failed; k++) {
        int64_t due;
        if (sw->t_next != NULL) {
            double t = anet_blob_get_f64(r);
            sw->t_next[k] = t;
            due = !(t >= 0.0) ? step : schedule(sw, k);
            /* the next switch takes effect after the step */
            if (!(due > step) && !r->failed) {
                snprintf(why, why_n, "link %d switching next at t = %g, by step %lld", k, t,
                         (long long)step);
                return ANET_EINPUT;
            }
        } else {
            due = anet_blob_get_i64(r);
            if (!(due > step && due <= NEVER) && !r->failed) {
                snprintf(why, why_n, "link %d switching next at step %lld, not after step %lld", k,
                         (long long)due, (long long)step);
                return ANET_EINPUT;
            }
        }
        place(sw, k, due);
    }
    return r->failed ? ANET_EINPUT : ANET_OK;
}

void anet_switching_set_states(anet_switching *sw, const unsigned char *on)
{
    sw->n_on = 0;
    for (int k = 0; k < sw->d.n_links; k++) {
        sw->on[k] = sw->d.kind == ANET_SWITCH_MEAN_FIELD ? 1 : on[k] != 0;
        sw->n_on += sw->on[k];
    }
}
