/* Checkpoints of a simulation (sim.h: anet_sim_save, anet_sim_restore). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "sim/sim.h"

int anet_sim_save(const anet_sim *sim, anet_blob *b)
{
    const anet_lattice *lat = sim->lat;
    anet_blob_begin(b, "SIM ");
    anet_blob_u64(b, (uint64_t)lat->n_nodes);
    anet_blob_u64(b, (uint64_t)lat->n_slots);
    anet_blob_u64(b, (uint64_t)sim->n_links);
    anet_blob_u64(b, (uint64_t)sim->n_segments);
    anet_blob_i64(b, sim->total_steps);
    anet_blob_f64(b, sim->dt);
    anet_blob_i64(b, sim->step);
    anet_blob_u32(b, (uint32_t)sim->run_segment);
    anet_blob_u8(b, (unsigned)sim->run_begun);
    anet_blob_i64(b, sim->run_next_check);
    anet_blob_f64(b, sim->force);
    anet_blob_f64s(b, sim->x, (size_t)lat->n_nodes);
    anet_blob_f64s(b, sim->y, (size_t)lat->n_nodes);
    anet_blob_f64s(b, sim->fa, (size_t)lat->n_slots);
    anet_blob_f64(b, sim->chatter_t);
    anet_blob_i64(b, sim->chatter_step);
    anet_blob_u64(b, (uint64_t)sim->chatter_max);
    anet_blob_u64(b, (uint64_t)sim->chatter_rises);
    anet_blob_f64(b, sim->chatter_springs_dt);
    anet_blob_end(b);
    anet_blob_begin(b, "SWIT");
    int rc = anet_switching_save(sim->sw, b);
    anet_blob_end(b);
    anet_blob_begin(b, "STEP");
    anet_stepper_save(sim->stepper, b);
    anet_blob_end(b);
    return rc == ANET_OK && !b->failed ? ANET_OK : ANET_ENOMEM;
}

/* The section tag of the record at p, n bytes, into *r; ANET_EINPUT naming
 * it when missing. */
static int section(const void *p, size_t n, const char *tag, anet_blob_in *r, const char *name,
                   anet_error *err)
{
    if (anet_blob_section(p, n, tag, r))
        return ANET_OK;
    return anet_error_set(err, ANET_EINPUT, "%s: corrupt checkpoint: no section '%s'", name, tag);
}

static int all_finite(const double *v, int n)
{
    for (int i = 0; i < n; i++)
        if (!isfinite(v[i]))
            return 0;
    return 1;
}

/* The place the run goes on from is one anet_sim_run can stand at: in a
 * force value (begun) between its first and last step, or at the first
 * step of one not begun. */
static int place_ok(const anet_sim *sim, uint32_t k, unsigned begun, int64_t step)
{
    if (k >= (uint32_t)sim->n_segments || begun > 1)
        return 0;
    const anet_segment *seg = &sim->segments[k];
    return begun ? step >= seg->step_begin && step <= seg->step_end : step == seg->step_begin;
}

int anet_sim_restore(anet_sim *sim, const void *p, size_t n, const char *name, anet_error *err)
{
    const anet_lattice *lat = sim->lat;
    anet_blob_in r;
    int rc = section(p, n, "SIM ", &r, name, err);
    if (rc != ANET_OK)
        return rc;
    uint64_t nodes = anet_blob_get_u64(&r), slots = anet_blob_get_u64(&r);
    uint64_t links = anet_blob_get_u64(&r), segments = anet_blob_get_u64(&r);
    int64_t total = anet_blob_get_i64(&r);
    double dt = anet_blob_get_f64(&r);
    if (r.failed || nodes != (uint64_t)lat->n_nodes || slots != (uint64_t)lat->n_slots ||
        links != (uint64_t)sim->n_links || segments != (uint64_t)sim->n_segments ||
        total != sim->total_steps || dt != sim->dt)
        return anet_error_set(err, ANET_EINPUT,
                              "%s: a checkpoint of another run: %llu nodes, %llu active links, "
                              "%llu force values over %lld steps of dt = %g; the scene makes %d, "
                              "%d, %d over %lld of dt = %g",
                              name, (unsigned long long)nodes, (unsigned long long)links,
                              (unsigned long long)segments, (long long)total, dt, lat->n_nodes,
                              sim->n_links, sim->n_segments, (long long)sim->total_steps, sim->dt);
    int64_t step = anet_blob_get_i64(&r);
    uint32_t k = anet_blob_get_u32(&r);
    unsigned begun = anet_blob_get_u8(&r);
    int64_t next_check = anet_blob_get_i64(&r);
    double force = anet_blob_get_f64(&r);
    /* the force is the value's own once it has begun; before (at a stage's
     * end) still the value before's, which the run changes at the start */
    const double want = begun || k == 0 ? sim->segments[k % (uint32_t)sim->n_segments].force
                                        : sim->segments[(k - 1) % (uint32_t)sim->n_segments].force;
    if (r.failed || !place_ok(sim, k, begun, step) || next_check < 0 || force != want)
        return anet_error_set(err, ANET_EINPUT,
                              "%s: corrupt checkpoint: step %lld, force value %u (%s), force %g "
                              "do not fit the protocol",
                              name, (long long)step, (unsigned)k, begun ? "begun" : "not begun",
                              force);
    anet_blob_get_f64s(&r, sim->x, (size_t)lat->n_nodes);
    anet_blob_get_f64s(&r, sim->y, (size_t)lat->n_nodes);
    anet_blob_get_f64s(&r, sim->fa, (size_t)lat->n_slots);
    double chatter_t = anet_blob_get_f64(&r);
    int64_t chatter_step = anet_blob_get_i64(&r);
    uint64_t chatter_max = anet_blob_get_u64(&r), chatter_rises = anet_blob_get_u64(&r);
    double springs_dt = anet_blob_get_f64(&r);
    if (r.failed || anet_blob_left(&r) != 0)
        return anet_error_set(err, ANET_EINPUT,
                              "%s: corrupt checkpoint: section 'SIM ' of %zu bytes, not the "
                              "size this network's state takes",
                              name, r.len);
    if (!all_finite(sim->x, lat->n_nodes) || !all_finite(sim->y, lat->n_nodes) ||
        !all_finite(sim->fa, lat->n_slots) || isnan(chatter_t) || chatter_step < 0 ||
        chatter_max > (uint64_t)sim->n_links || chatter_rises > (uint64_t)INT32_MAX ||
        !(springs_dt > 0.0))
        return anet_error_set(err, ANET_EINPUT,
                              "%s: corrupt checkpoint: non-finite positions or forces, or "
                              "counters out of range",
                              name);
    sim->step = step;
    sim->run_segment = (int)k;
    sim->run_begun = (int)begun;
    sim->run_next_check = next_check;
    sim->force = force;
    sim->chatter_t = chatter_t;
    sim->chatter_step = chatter_step;
    sim->chatter_max = (int)chatter_max;
    sim->chatter_rises = (int)chatter_rises;
    sim->chatter_springs_dt = springs_dt;

    char why[200];
    if ((rc = section(p, n, "SWIT", &r, name, err)) != ANET_OK)
        return rc;
    if (anet_switching_restore(sim->sw, &r, why, sizeof why) != ANET_OK || anet_blob_left(&r))
        return anet_error_set(err, ANET_EINPUT, "%s: checkpoint section 'SWIT': %s", name,
                              anet_blob_left(&r) ? "bytes left over" : why);
    if (anet_switching_step(sim->sw) != step)
        return anet_error_set(err, ANET_EINPUT,
                              "%s: corrupt checkpoint: switching at step %lld, the run at %lld",
                              name, (long long)anet_switching_step(sim->sw), (long long)step);
    if ((rc = section(p, n, "STEP", &r, name, err)) != ANET_OK)
        return rc;
    if (anet_stepper_restore(sim->stepper, &r, why, sizeof why) != ANET_OK || anet_blob_left(&r))
        return anet_error_set(err, ANET_EINPUT, "%s: checkpoint section 'STEP': %s", name,
                              anet_blob_left(&r) ? "bytes left over" : why);
    return ANET_OK;
}
