#include "sim/stability.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "sim/bond.h"
#include "sim/observables.h"
#include "sim/stepper.h"

double anet_frozen_energy(const anet_lattice *lat, const double *x, const double *y,
                          const double *fa, double ls)
{
    double e = anet_obs_energy(lat, x, y);
    if (fa != NULL)
        for (int s = 0; s < lat->n_slots; s++)
            if (fa[s] != 0.0)
                e += fa[s] * anet_active_v(hypot(x[lat->slot_b[s]] - x[lat->slot_a[s]],
                                                 y[lat->slot_b[s]] - y[lat->slot_a[s]]),
                                           ls);
    return e;
}

int anet_stability_run(const anet_sim *sim, const char *method, double dt, int steps,
                       anet_stability_probe *probe, anet_error *err)
{
    return anet_stability_trace(sim, NULL, NULL, method, dt, steps, 0, probe, NULL, NULL, err);
}

int anet_stability_trace(const anet_sim *sim, const double *x0, const double *y0,
                         const char *method, double dt, int steps, int stop_at_rise,
                         anet_stability_probe *probe, double *x_end, double *y_end, anet_error *err)
{
    memset(probe, 0, sizeof *probe);
    const anet_stepper_type *t = anet_stepper_lookup(method);
    if (t == NULL)
        return anet_error_set(err, ANET_EINPUT, "stability: unknown method '%s'", method);
    const anet_lattice *lat = sim->lat;
    size_t n = (size_t)lat->n_nodes;
    int rc = ANET_OK;
    anet_stepper *st = anet_stepper_alloc(t, lat, sim->scene->activity.cutoff, NULL);
    double *x = malloc(n * sizeof *x), *y = malloc(n * sizeof *y);
    if (st == NULL || x == NULL || y == NULL)
        goto nomem;
    memcpy(x, x0 != NULL ? x0 : sim->x, n * sizeof *x);
    memcpy(y, y0 != NULL ? y0 : sim->y, n * sizeof *y);
    const double *fa = sim->n_links > 0 ? sim->fa : NULL;
    double e = anet_frozen_energy(lat, x, y, fa, sim->scene->activity.cutoff);
    probe->e0 = e;
    probe->finite = 1;
    for (int k = 1; k <= steps; k++) {
        /* a step the method could not finish left the positions non-finite */
        int step_rc = anet_stepper_apply(st, fa, dt, x, y);
        if (step_rc == ANET_ENOMEM)
            goto nomem;
        double e1 = anet_frozen_energy(lat, x, y, fa, sim->scene->activity.cutoff);
        if (step_rc != ANET_OK || !isfinite(e1)) {
            probe->finite = 0;
            probe->rose = 1;
            if (probe->first_step == 0)
                probe->first_step = k;
            probe->max_rise = INFINITY;
            e = e1;
            break;
        }
        double rise = (e1 - e) / fabs(e);
        if (rise > probe->max_rise)
            probe->max_rise = rise;
        if (rise > 1e-12 && probe->first_step == 0) {
            probe->rose = 1;
            probe->first_step = k;
        }
        e = e1;
        if (stop_at_rise && probe->rose)
            break;
    }
    probe->e_end = e;
    if (x_end != NULL)
        memcpy(x_end, x, n * sizeof *x);
    if (y_end != NULL)
        memcpy(y_end, y, n * sizeof *y);
    goto done;
nomem:
    rc = anet_error_set(err, ANET_ENOMEM, "stability: out of memory");
done:
    anet_stepper_free(st);
    free(x);
    free(y);
    return rc;
}
