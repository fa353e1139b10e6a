/* Lattice geometry, dilution and patterns, checked against independent
 * computation (brute-force neighbour search, binomial statistics). */
#include "testutil.h"

#include "sim/lattice.h"
#include "sim/pattern.h"

static void reference_sheet_counts(void **state)
{
    (void)state;
    anet_error err;
    anet_error_reset(&err);
    anet_lattice *lat = anet_lattice_alloc(50, 50, &err);
    assert_non_null(lat);
    assert_int_equal(lat->n_nodes, 2500);
    assert_int_equal(lat->n_bonds, 7301);
    assert_int_equal(lat->n_bonds_intact, 7301);
    assert_close(2.0 * lat->n_bonds / lat->n_nodes, 5.8408, 1e-12);
    anet_lattice_free(lat);
}

/* Every pair of nodes at distance 1 in the reference sheet is exactly one
 * real slot, and every real slot is such a pair (brute force over pairs). */
static void bonds_are_the_unit_neighbours(void **state)
{
    (void)state;
    int sizes[][2] = {{1, 2}, {2, 2}, {3, 5}, {6, 7}, {7, 6}, {9, 4}};
    for (size_t c = 0; c < sizeof sizes / sizeof *sizes; c++) {
        anet_error err;
        anet_error_reset(&err);
        int rows = sizes[c][0], cols = sizes[c][1];
        anet_lattice *lat = anet_lattice_alloc(rows, cols, &err);
        assert_non_null(lat);
        int n = lat->n_nodes;
        int *count = calloc((size_t)n * n, sizeof *count);
        int pairs = 0;
        for (int a = 0; a < n; a++)
            for (int b = a + 1; b < n; b++) {
                double dx = lat->x0[b] - lat->x0[a], dy = lat->y0[b] - lat->y0[a];
                if (fabs(sqrt(dx * dx + dy * dy) - 1.0) < 1e-9)
                    pairs++;
            }
        for (int s = 0; s < lat->n_slots; s++) {
            if (lat->slot_kind[s] == ANET_SLOT_PAD) {
                assert_true(lat->km[s] == 0.0);
                continue;
            }
            int a = lat->slot_a[s], b = lat->slot_b[s];
            assert_true(a >= 0 && a < n && b >= 0 && b < n);
            double dx = lat->x0[b] - lat->x0[a], dy = lat->y0[b] - lat->y0[a];
            assert_close(sqrt(dx * dx + dy * dy), 1.0, 1e-12);
            if (lat->slot_kind[s] == ANET_SLOT_HORIZONTAL)
                assert_true(b == a + 1 && a / cols == b / cols);
            else
                assert_true(b / cols == a / cols + 1);
            int lo = a < b ? a : b, hi = a < b ? b : a;
            count[lo * n + hi]++;
            assert_int_equal(count[lo * n + hi], 1);
        }
        assert_int_equal(lat->n_bonds, pairs);
        assert_int_equal(pairs, rows * (cols - 1) + (rows - 1) * (2 * cols - 1));
        /* the runs tile the slots, and every node a run reads or writes
         * (a0 .. a0+len-1+off) exists */
        int next = 0;
        for (int r = 0; r < lat->n_runs; r++) {
            const anet_run *run = &lat->runs[r];
            assert_int_equal(run->s0, next);
            next += run->len;
            assert_true(run->a0 >= 0 && run->a0 + run->len - 1 + run->off < n);
            for (int k = 0; k < run->len; k++) {
                assert_int_equal(lat->slot_a[run->s0 + k], run->a0 + k);
                assert_int_equal(lat->slot_b[run->s0 + k], run->a0 + k + run->off);
            }
        }
        assert_int_equal(next, lat->n_slots);
        free(count);
        anet_lattice_free(lat);
    }
}

static void bad_sizes_are_refused(void **state)
{
    (void)state;
    anet_error err;
    anet_error_reset(&err);
    assert_null(anet_lattice_alloc(1, 1, &err));
    assert_int_equal(err.status, ANET_EINPUT);
    anet_error_reset(&err);
    assert_null(anet_lattice_alloc(0, 5, &err));
    assert_int_equal(err.status, ANET_EINPUT);
}

static void dilution_keeps_the_expected_fraction(void **state)
{
    (void)state;
    double keeps[] = {0.99, 0.97, 0.9, 0.5};
    for (size_t c = 0; c < sizeof keeps / sizeof *keeps; c++) {
        double p = keeps[c];
        long kept = 0, total = 0;
        for (uint64_t seed = 1; seed <= 10; seed++) {
            anet_error err;
            anet_error_reset(&err);
            anet_lattice *lat = anet_lattice_alloc(50, 50, &err);
            anet_lattice_dilute(lat, p, seed);
            int k = 0;
            for (int s = 0; s < lat->n_slots; s++)
                k += lat->slot_kept[s] && lat->km[s] == 1.0;
            assert_int_equal(k, lat->n_bonds);
            kept += lat->n_bonds;
            total += lat->n_bonds_intact;
            anet_lattice_free(lat);
        }
        double frac = (double)kept / total, sigma = sqrt(p * (1 - p) / total);
        assert_true(fabs(frac - p) < 4.0 * sigma);
    }
    /* same seed, same bonds; another seed, others */
    anet_error err;
    anet_error_reset(&err);
    anet_lattice *a = anet_lattice_alloc(20, 20, &err), *b = anet_lattice_alloc(20, 20, &err),
                 *c = anet_lattice_alloc(20, 20, &err);
    anet_lattice_dilute(a, 0.9, 5);
    anet_lattice_dilute(b, 0.9, 5);
    anet_lattice_dilute(c, 0.9, 6);
    int same_ab = 1, same_ac = 1;
    for (int s = 0; s < a->n_slots; s++) {
        same_ab &= a->slot_kept[s] == b->slot_kept[s];
        same_ac &= a->slot_kept[s] == c->slot_kept[s];
    }
    assert_true(same_ab);
    assert_false(same_ac);
    anet_lattice_free(a);
    anet_lattice_free(b);
    anet_lattice_free(c);
}

/* phi of the geometric patterns on the reference sheet is the nearest
 * reachable value, and membership follows the geometric rule. */
static void geometric_patterns(void **state)
{
    (void)state;
    struct {
        const char *pattern;
        double phi, lo, hi;
    } cases[] = {{"core", 0.202, 0.195, 0.2045},
                 {"periphery", 0.195, 0.185, 0.205},
                 {"patches", 0.2, 0.185, 0.215}};
    for (size_t c = 0; c < sizeof cases / sizeof *cases; c++) {
        char p[64], f[64];
        snprintf(p, sizeof p, "activity.pattern=\"%s\"", cases[c].pattern);
        snprintf(f, sizeof f, "activity.phi=%g", cases[c].phi);
        const char *sets[] = {p, f};
        anet_sim *sim = make_sim(sets, 2);
        const anet_lattice *lat = sim->lat;
        double phi = (double)sim->n_links / lat->n_bonds;
        if (!(phi >= cases[c].lo && phi <= cases[c].hi && fabs(phi - cases[c].phi) < 0.01))
            fail_msg("pattern %s at phi %g: realised %g, expected [%g, %g] and within 0.01",
                     cases[c].pattern, cases[c].phi, phi, cases[c].lo, cases[c].hi);
        double xmax = 49.5, ymax = 49 * sqrt(3) / 2, cx = xmax / 2, cy = ymax / 2;
        double half = 0.5 * sim->pattern_param, w = sim->pattern_param;
        for (int s = 0; s < lat->n_slots; s++) {
            if (lat->slot_kind[s] == ANET_SLOT_PAD)
                continue;
            int a = lat->slot_a[s], b = lat->slot_b[s];
            int in;
            if (c == 0) {
                in = fmax(fabs(lat->x0[a] - cx), fabs(lat->y0[a] - cy)) <= half + 1e-9 &&
                     fmax(fabs(lat->x0[b] - cx), fabs(lat->y0[b] - cy)) <= half + 1e-9;
            } else if (c == 1) {
                double ea =
                    fmin(fmin(lat->x0[a], xmax - lat->x0[a]), fmin(lat->y0[a], ymax - lat->y0[a]));
                double eb =
                    fmin(fmin(lat->x0[b], xmax - lat->x0[b]), fmin(lat->y0[b], ymax - lat->y0[b]));
                in = fmin(ea, eb) <= w + 1e-9;
            } else {
                double qx[5] = {cx, xmax / 4, 3 * xmax / 4, xmax / 4, 3 * xmax / 4};
                double qy[5] = {cy, ymax / 4, ymax / 4, 3 * ymax / 4, 3 * ymax / 4};
                in = 0;
                for (int q = 0; q < 5; q++)
                    in |= fmax(fabs(lat->x0[a] - qx[q]), fabs(lat->y0[a] - qy[q])) <= half + 1e-9 &&
                          fmax(fabs(lat->x0[b] - qx[q]), fabs(lat->y0[b] - qy[q])) <= half + 1e-9;
            }
            assert_int_equal(in, sim->slot_active[s]);
        }
        /* active nodes are exactly the ends of active links */
        int na = 0;
        for (int i = 0; i < lat->n_nodes; i++)
            na += sim->node_active[i];
        assert_int_equal(na, sim->n_active_nodes);
        free_sim(sim);
    }
}

static void uniform_pattern_and_dilution_order(void **state)
{
    (void)state;
    const char *sets[] = {"activity.pattern=\"uniform\"", "activity.phi=0.2", "network.keep=0.9",
                          "activity.pattern_seed=4"};
    anet_sim *sim = make_sim(sets, 4);
    /* chosen on the intact sheet: binomial over 7301 bonds */
    double sigma = sqrt(0.2 * 0.8 * 7301);
    assert_true(fabs(sim->n_active_intact - 0.2 * 7301) < 4 * sigma);
    /* dilution then removes about 10% of them */
    double kept = (double)sim->n_links / sim->n_active_intact;
    assert_true(fabs(kept - 0.9) < 4 * sqrt(0.09 / sim->n_active_intact));
    for (int s = 0; s < sim->lat->n_slots; s++)
        if (sim->slot_active[s])
            assert_true(sim->lat->slot_kept[s]);
    /* the same pattern seed gives the same pattern whatever the dilution */
    const char *sets2[] = {"activity.pattern=\"uniform\"", "activity.phi=0.2", "network.keep=1.0",
                           "activity.pattern_seed=4"};
    anet_sim *intact = make_sim(sets2, 4);
    assert_int_equal(intact->n_links, sim->n_active_intact);
    for (int s = 0; s < sim->lat->n_slots; s++)
        if (sim->slot_active[s])
            assert_true(intact->slot_active[s]);
    free_sim(intact);
    free_sim(sim);
}

/* The faces are exactly the triples of mutually bonded nodes (brute force
 * over the kept bonds), each once, counter-clockwise with the area of a
 * unit equilateral triangle; the intact sheet has 2 (rows-1) (cols-1). */
static void faces_are_the_bonded_triangles(void **state)
{
    (void)state;
    int sizes[][2] = {{1, 3}, {2, 2}, {3, 5}, {6, 7}, {7, 6}, {9, 4}};
    double keeps[] = {1.0, 0.8};
    for (size_t c = 0; c < sizeof sizes / sizeof *sizes; c++)
        for (int kk = 0; kk < 2; kk++) {
            anet_error err;
            anet_error_reset(&err);
            int rows = sizes[c][0], cols = sizes[c][1];
            anet_lattice *lat = anet_lattice_alloc(rows, cols, &err);
            assert_non_null(lat);
            if (keeps[kk] < 1.0)
                anet_lattice_dilute(lat, keeps[kk], 11 + c);
            int n = lat->n_nodes;
            unsigned char *bond = calloc((size_t)n * n, 1);
            for (int s = 0; s < lat->n_slots; s++)
                if (lat->slot_kept[s]) {
                    bond[lat->slot_a[s] * n + lat->slot_b[s]] = 1;
                    bond[lat->slot_b[s] * n + lat->slot_a[s]] = 1;
                }
            int expected = 0;
            for (int a = 0; a < n; a++)
                for (int b = a + 1; b < n; b++)
                    for (int d = b + 1; d < n; d++)
                        expected += bond[a * n + b] && bond[b * n + d] && bond[a * n + d];
            int *f = NULL;
            int nf = anet_lattice_faces(lat, &f, &err);
            assert_int_equal(nf, expected);
            if (keeps[kk] == 1.0)
                assert_int_equal(nf, rows > 1 && cols > 1 ? 2 * (rows - 1) * (cols - 1) : 0);
            unsigned char *seen = calloc((size_t)n * n * n, 1);
            for (int t = 0; t < nf; t++) {
                int p = f[3 * t], q = f[3 * t + 1], r = f[3 * t + 2];
                assert_true(bond[p * n + q] && bond[q * n + r] && bond[p * n + r]);
                double area = 0.5 * ((lat->x0[q] - lat->x0[p]) * (lat->y0[r] - lat->y0[p]) -
                                     (lat->x0[r] - lat->x0[p]) * (lat->y0[q] - lat->y0[p]));
                assert_close(area, sqrt(3.0) / 4.0, 1e-12);
                int lo = p < q ? (p < r ? p : r) : (q < r ? q : r);
                int hi = p > q ? (p > r ? p : r) : (q > r ? q : r);
                int mid = p + q + r - lo - hi;
                size_t key = ((size_t)lo * n + mid) * n + hi;
                assert_int_equal(seen[key], 0);
                seen[key] = 1;
            }
            free(seen);
            free(f);
            free(bond);
            anet_lattice_free(lat);
        }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(reference_sheet_counts),
        cmocka_unit_test(bonds_are_the_unit_neighbours),
        cmocka_unit_test(bad_sizes_are_refused),
        cmocka_unit_test(dilution_keeps_the_expected_fraction),
        cmocka_unit_test(geometric_patterns),
        cmocka_unit_test(uniform_pattern_and_dilution_order),
        cmocka_unit_test(faces_are_the_bonded_triangles),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
