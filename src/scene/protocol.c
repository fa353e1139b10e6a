/* The protocol's force values (anet_scene_forces): each stage's value, list
 * or sweep expanded in order, sweeps rounded to their step's decimals.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "scene/scene.h"

/* Decimals (at most 12) that represent |x| to 1e-9. */
static int decimals(double x)
{
    x = fabs(x);
    for (int d = 0; d < 12; d++) {
        double p = pow(10.0, d);
        if (fabs(round(x * p) / p - x) <= 1e-9)
            return d;
    }
    return 12;
}

static double round_to(double v, int d)
{
    double p = pow(10.0, d);
    double r = round(v * p) / p;
    return r == 0 ? 0.0 : r; /* no -0 */
}

/* The values of stage st into out (NULL: count only); returns the count. */
static long stage_values(const anet_scene *sc, const anet_scene_stage *st, double *out)
{
    switch (st->kind) {
    case ANET_FORCE_DEFAULT:
        if (out)
            out[0] = sc->activity.force;
        return 1;
    case ANET_FORCE_VALUE:
        if (out)
            out[0] = st->value;
        return 1;
    case ANET_FORCE_LIST:
        if (out)
            memcpy(out, st->list, (size_t)st->n_list * sizeof *out);
        return st->n_list;
    case ANET_FORCE_SWEEP:
        break;
    }
    double span = st->to - st->from;
    double step = fabs(st->step);
    if (!(step > 0) || span == 0) {
        if (out)
            out[0] = st->from;
        return 1;
    }
    double s = span > 0 ? step : -step;
    int d = decimals(st->step);
    int dfrom = decimals(st->from);
    if (dfrom > d)
        d = dfrom;
    long m = (long)floor(fabs(span) / step + 1e-9);
    long count = m + 1;
    double tol = 1e-9 * (step > 1 ? step : 1);
    double last = round_to(st->from + (double)m * s, d);
    if (fabs(last - st->to) > tol)
        count++; /* `to` is not on the grid: it ends the sweep */
    if (out) {
        for (long k = 0; k <= m; k++)
            out[k] = round_to(st->from + (double)k * s, d);
        out[count - 1] = st->to;
    }
    return count;
}

int anet_scene_forces(const anet_scene *scene, double **forces, int **stage_of, int *n)
{
    long total = 0;
    double *f = NULL, *tmp = NULL;
    int *so = NULL;
    *forces = NULL;
    *stage_of = NULL;
    *n = 0;
    long most = 1;
    for (int i = 0; i < scene->n_stages; i++) {
        long c = stage_values(scene, &scene->stages[i], NULL);
        total += c;
        if (c > most)
            most = c;
    }
    f = malloc((size_t)(total > 0 ? total : 1) * sizeof *f);
    so = malloc((size_t)(total > 0 ? total : 1) * sizeof *so);
    tmp = malloc((size_t)most * sizeof *tmp);
    if (f == NULL || so == NULL || tmp == NULL) {
        free(f);
        free(so);
        free(tmp);
        return ANET_ENOMEM;
    }
    long k = 0;
    for (int i = 0; i < scene->n_stages; i++) {
        long c = stage_values(scene, &scene->stages[i], tmp);
        long first = 0;
        /* a stage starting where the previous one ended does not repeat the
         * value, unless it is all the stage has */
        if (k > 0 && c > 1 && tmp[0] == f[k - 1])
            first = 1;
        for (long j = first; j < c; j++) {
            f[k] = tmp[j];
            so[k] = i;
            k++;
        }
    }
    free(tmp);
    *forces = f;
    *stage_of = so;
    *n = (int)k;
    return ANET_OK;
}
