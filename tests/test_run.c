/* Protocol semantics of a run, checked on its output files.
 *
 * Each test builds a small sheet (6 x 6, about a hundred steps) from the
 * built-in scene plus --set overrides, runs it with anet_run_scene into its
 * own directory under a mkdtemp directory in /tmp, reads the CSV files back
 * with the small parser below and compares them with expectations computed
 * here by hand or from the model's definitions (never from the code's own
 * helpers): segment timing, the hysteresis dedupe, output times taken at the
 * nearest step, the state carrying over between force values, the averaging
 * window, the state files (indices, bonds, the stress sum rule), the resolved
 * scene, atomic outputs, I/O failure and numerical failure.
 */
#include "testutil.h"

#include "sim/hessian.h"

#include <dirent.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "run/run.h"

/* ---- a scratch directory for the whole test program ---- */

static char root[256];

static int setup_root(void **state)
{
    (void)state;
    return scratch_make(root, "anet_test_run");
}

static int teardown_root(void **state)
{
    (void)state;
    return scratch_remove(root);
}

/* root/name */
static const char *dir_of(const char *name)
{
    static char buf[4][1024];
    static int k;
    k = (k + 1) % 4;
    snprintf(buf[k], sizeof buf[k], "%s/%s", root, name);
    return buf[k];
}

/* dir/file */
static const char *file_in(const char *dir, const char *file)
{
    static char buf[4][1200];
    static int k;
    k = (k + 1) % 4;
    snprintf(buf[k], sizeof buf[k], "%s/%s", dir, file);
    return buf[k];
}

/* Runs sim's scene into dir; returns the status, err filled. */
static int run_into(anet_sim *sim, const char *dir, anet_error *err)
{
    anet_error_reset(err);
    anet_run_desc desc = {dir, "test_run", NULL, NULL, NULL, 0, 0, NULL, NULL};
    return anet_run_scene(sim->scene, sim, &desc, err);
}

/* Builds the default scene with the overrides and runs it into root/name;
 * fails the test unless the run succeeds. */
static void run_ok(const char **sets, int n, const char *name)
{
    anet_sim *sim = make_sim(sets, n);
    anet_error err;
    int rc = run_into(sim, dir_of(name), &err);
    if (rc != ANET_OK)
        fail_msg("run %s: %s", name, err.text);
    free_sim(sim);
}

/* ---- a small CSV reader ---- */

typedef struct {
    char *text;   /* the file, NUL-terminated, commas and newlines replaced by NULs */
    size_t len;   /* bytes read */
    int ends_nl;  /* the file ends with '\n' */
    int n_cols;   /* fields of the header */
    char **head;  /* n_cols names */
    int n_rows;   /* data rows */
    char ***rows; /* n_rows x n_cols fields */
} csv_table;

/* Splits s (ending at a NUL) on commas in place; fills at most cap fields. */
static int split_fields(char *s, char **out, int cap)
{
    int n = 0;
    for (;;) {
        if (n < cap)
            out[n] = s;
        n++;
        char *c = strchr(s, ',');
        if (c == NULL)
            return n;
        *c = '\0';
        s = c + 1;
    }
}

/* Reads a CSV file with a header line; every data row must have exactly as
 * many fields as the header, and every line (the last included) must end in
 * '\n'. */
static csv_table read_csv(const char *path)
{
    csv_table t = {0};
    t.text = slurp(path, &t.len);
    t.ends_nl = t.len > 0 && t.text[t.len - 1] == '\n';
    if (!t.ends_nl)
        fail_msg("%s: the last line does not end in a newline", path);
    int n_lines = 0;
    for (size_t i = 0; i < t.len; i++)
        n_lines += t.text[i] == '\n';
    char **lines = malloc((size_t)n_lines * sizeof *lines);
    assert_non_null(lines);
    char *s = t.text;
    for (int l = 0; l < n_lines; l++) {
        char *nl = strchr(s, '\n');
        *nl = '\0';
        lines[l] = s;
        s = nl + 1;
    }
    if (n_lines < 1)
        fail_msg("%s: no header", path);
    int nc = 1;
    for (const char *c = lines[0]; *c; c++)
        nc += *c == ',';
    t.n_cols = nc;
    t.head = malloc((size_t)nc * sizeof *t.head);
    assert_non_null(t.head);
    split_fields(lines[0], t.head, nc);
    t.n_rows = n_lines - 1;
    t.rows = malloc((size_t)(t.n_rows > 0 ? t.n_rows : 1) * sizeof *t.rows);
    assert_non_null(t.rows);
    for (int r = 0; r < t.n_rows; r++) {
        t.rows[r] = malloc((size_t)nc * sizeof **t.rows);
        assert_non_null(t.rows[r]);
        int got = split_fields(lines[r + 1], t.rows[r], nc);
        if (got != nc)
            fail_msg("%s: row %d has %d fields, the header %d", path, r + 1, got, nc);
    }
    free(lines);
    return t;
}

static void free_csv(csv_table *t)
{
    for (int r = 0; r < t->n_rows; r++)
        free(t->rows[r]);
    free(t->rows);
    free(t->head);
    free(t->text);
}

static int col(const csv_table *t, const char *name)
{
    for (int c = 0; c < t->n_cols; c++)
        if (strcmp(t->head[c], name) == 0)
            return c;
    fail_msg("no column '%s'", name);
    return -1;
}

static const char *cell(const csv_table *t, int r, const char *name)
{
    assert_true(r >= 0 && r < t->n_rows);
    return t->rows[r][col(t, name)];
}

static double num(const csv_table *t, int r, const char *name)
{
    const char *s = cell(t, r, name);
    char *end;
    double v = strtod(s, &end);
    if (end == s || *end != '\0')
        fail_msg("row %d, column %s: '%s' is not a number", r, name, s);
    return v;
}

static long inum(const csv_table *t, int r, const char *name)
{
    const char *s = cell(t, r, name);
    char *end;
    long v = strtol(s, &end, 10);
    if (end == s || *end != '\0')
        fail_msg("row %d, column %s: '%s' is not an integer", r, name, s);
    return v;
}

static void assert_header(const csv_table *t, const char *header)
{
    char buf[512] = "";
    for (int c = 0; c < t->n_cols; c++) {
        strcat(buf, t->head[c]);
        if (c + 1 < t->n_cols)
            strcat(buf, ",");
    }
    assert_string_equal(buf, header);
}

/* |a - b| <= rel * max(|a|, |b|) + abs */
#define assert_rel(a, b, rel, abs_) assert_close((a), (b), (rel)*fmax(fabs(a), fabs(b)) + (abs_))

#define SMALL    "network.rows=6", "network.cols=6"
#define NSETS(a) ((int)(sizeof(a) / sizeof(a)[0]))

/* ---- 1. segment timing ---- */

static void test_segment_timing(void **state)
{
    (void)state;
    const char *sets[] = {
        SMALL,
        "protocol=( { force = 0.5; time = 0.3; },"
        "           { force = [1.0, 1.5]; time = 0.2; average_from = 0.1; },"
        "           { force = { from = 0.0; to = 0.4; step = 0.2; }; time = 0.1; } )",
        "outputs={ summary = { every = 0.01; }; }"};
    run_ok(sets, NSETS(sets), "timing");
    csv_table t = read_csv(file_in(dir_of("timing"), "summary.csv"));
    assert_header(
        &t,
        "stage,force,t_start,t_end,rg_mean,rg_sem,rg_a_mean,rg_p_mean,energy_mean,d_pl,partial");
    /* by hand: each value runs its stage's time, one after the other */
    const int stage[] = {0, 1, 1, 2, 2, 2};
    const double force[] = {0.5, 1.0, 1.5, 0.0, 0.2, 0.4};
    const double len[] = {0.3, 0.2, 0.2, 0.1, 0.1, 0.1};
    assert_int_equal(t.n_rows, 6);
    double t0 = 0.0;
    for (int r = 0; r < 6; r++) {
        assert_int_equal(inum(&t, r, "stage"), stage[r]);
        assert_close(num(&t, r, "force"), force[r], 1e-15);
        assert_close(num(&t, r, "t_start"), t0, 1e-12);
        assert_close(num(&t, r, "t_end"), t0 + len[r], 1e-12);
        if (r > 0) /* printed identically, not only close */
            assert_string_equal(cell(&t, r, "t_start"), cell(&t, r - 1, "t_end"));
        t0 += len[r];
    }
    assert_string_equal(cell(&t, 0, "t_start"), "0");
    assert_string_equal(cell(&t, 5, "t_end"), "1");
    free_csv(&t);
}

/* ---- 2. hysteresis dedupe ---- */

static void test_hysteresis_dedupe(void **state)
{
    (void)state;
    const char *sets[] = {
        SMALL,
        "protocol=( { force = { from = 0.0; to = 0.4; step = 0.2; }; time = 0.05; },"
        "           { force = { from = 0.4; to = -0.4; step = 0.2; }; time = 0.05; },"
        "           { force = { from = -0.4; to = 0.4; step = 0.2; }; time = 0.05; } )",
        "outputs={ summary = { every = 0.01; }; }"};
    run_ok(sets, NSETS(sets), "hysteresis");
    csv_table t = read_csv(file_in(dir_of("hysteresis"), "summary.csv"));
    const char *force[] = {"0",    "0.2",  "0.4", "0.2", "0",  "-0.2",
                           "-0.4", "-0.2", "0",   "0.2", "0.4"};
    const int stage[] = {0, 0, 0, 1, 1, 1, 1, 2, 2, 2, 2};
    assert_int_equal(t.n_rows, 3 + 4 + 4);
    for (int r = 0; r < t.n_rows; r++) {
        assert_string_equal(cell(&t, r, "force"), force[r]);
        assert_int_equal(inum(&t, r, "stage"), stage[r]);
        assert_close(num(&t, r, "t_start"), 0.05 * r, 1e-12);
    }
    free_csv(&t);
}

/* ---- 3. output times at the nearest step ---- */

static void check_output_times(const char *dt, double dtv, const char *name)
{
    char dt_set[64];
    snprintf(dt_set, sizeof dt_set, "dynamics.dt=%s", dt);
    const char *sets[] = {SMALL, dt_set, "protocol=( { time = 1.0; } )",
                          "outputs={ observables = { every = 0.1; }; }"};
    run_ok(sets, NSETS(sets), name);
    csv_table t = read_csv(file_in(dir_of(name), "observables.csv"));
    assert_header(&t, "t,force,rg,rg_a,rg_p,energy,n_on");
    /* the run is round(1.0/dt) steps; row k is at step round(k*0.1/dt) */
    long last = (long)floor(1.0 / dtv + 0.5);
    int k = 0;
    for (;; k++) {
        long s = (long)floor(k * 0.1 / dtv + 0.5);
        if (s > last)
            break;
        assert_true(k < t.n_rows);
        char want[64];
        snprintf(want, sizeof want, "%.10g", s * dtv);
        assert_string_equal(cell(&t, k, "t"), want);
        assert_string_equal(cell(&t, k, "force"), "3");
    }
    assert_int_equal(k, 11); /* k = 0..10 */
    assert_int_equal(t.n_rows, 11);
    free_csv(&t);
}

static void test_output_times_nearest_step(void **state)
{
    (void)state;
    check_output_times("0.03", 0.03, "times_dt003");
    /* spot checks of the rounding: 0.1/0.03 = 3.33 -> step 3, 0.5/0.03 = 16.7 -> 17 */
    csv_table t = read_csv(file_in(dir_of("times_dt003"), "observables.csv"));
    assert_string_equal(cell(&t, 1, "t"), "0.09");
    assert_string_equal(cell(&t, 5, "t"), "0.51");
    assert_string_equal(cell(&t, 10, "t"), "0.99");
    free_csv(&t);
    /* the times are in simulated units: a smaller dt, the same rows */
    check_output_times("0.01", 0.01, "times_dt001");
    t = read_csv(file_in(dir_of("times_dt001"), "observables.csv"));
    assert_string_equal(cell(&t, 5, "t"), "0.5");
    assert_string_equal(cell(&t, 10, "t"), "1");
    free_csv(&t);
}

/* ---- 4. the state carries over between force values ---- */

static void test_state_carries_over(void **state)
{
    (void)state;
    const char *sets[] = {
        SMALL,
        "protocol=( { force = 3.0; time = 1.0; average_from = 0.0; },"
        "           { force = 1.0; time = 1.0; average_from = 0.0; } )",
        "outputs={ observables = { every = 0.5; }; summary = { every = 1.0; }; }"};
    run_ok(sets, NSETS(sets), "carry");
    csv_table o = read_csv(file_in(dir_of("carry"), "observables.csv"));
    csv_table s = read_csv(file_in(dir_of("carry"), "summary.csv"));
    /* rows at 0, 0.5, 1 (the boundary, once, with the force that ended there), 1.5, 2 */
    const char *t_want[] = {"0", "0.5", "1", "1.5", "2"};
    const char *f_want[] = {"3", "3", "3", "1", "1"};
    assert_int_equal(o.n_rows, 5);
    for (int r = 0; r < 5; r++) {
        assert_string_equal(cell(&o, r, "t"), t_want[r]);
        assert_string_equal(cell(&o, r, "force"), f_want[r]);
    }
    /* summary samples every 1.0 from average_from = 0: each value averages its
     * first and its last step, so value 1's first sample is the boundary state
     * recorded as value 0's last row */
    assert_int_equal(s.n_rows, 2);
    double rg0 = num(&o, 0, "rg"), rg1 = num(&o, 2, "rg"), rg2 = num(&o, 4, "rg");
    assert_true(fabs(rg1 - rg0) > 1e-6); /* the sheet moved */
    assert_rel(num(&s, 0, "rg_mean"), 0.5 * (rg0 + rg1), 1e-10, 0.0);
    assert_rel(num(&s, 1, "rg_mean"), 0.5 * (rg1 + rg2), 1e-10, 0.0);

    /* independently: drive a simulation by hand, f = 3 for 100 steps then f = 1
     * for 100 more, from one state */
    anet_sim *sim = make_sim(sets, NSETS(sets));
    assert_true(sim->n_links > 0);
    assert_int_equal(anet_sim_time_to_step(sim, 1.0), 100);
    anet_sim_advance(sim, 100);
    assert_rel(anet_sim_rg(sim), rg1, 1e-10, 0.0);
    anet_sim_set_force(sim, 1.0);
    anet_sim_advance(sim, 200);
    assert_rel(anet_sim_rg(sim), rg2, 1e-10, 0.0);
    free_sim(sim);
    /* and a sheet restarted flat at f = 1 would not give that */
    sim = make_sim(sets, NSETS(sets));
    anet_sim_set_force(sim, 1.0);
    anet_sim_advance(sim, 100);
    assert_true(fabs(anet_sim_rg(sim) - rg2) > 1e-6);
    free_sim(sim);
    free_csv(&o);
    free_csv(&s);
}

/* ---- 5. the averaging window ---- */

static double mean_sel(const double *v, int n)
{
    double s = 0.0;
    for (int i = 0; i < n; i++)
        s += v[i];
    return s / n;
}

static void test_averaging_window(void **state)
{
    (void)state;
    const char *sets[] = {
        SMALL,
        "protocol=( { force = 3.0; time = 1.0; average_from = 0.5; },"
        "           { force = 2.0; time = 1.0; average_from = 0.5; } )",
        "outputs={ observables = { every = 0.1; }; summary = { every = 0.1; }; }"};
    run_ok(sets, NSETS(sets), "average");
    csv_table o = read_csv(file_in(dir_of("average"), "observables.csv"));
    csv_table s = read_csv(file_in(dir_of("average"), "summary.csv"));
    assert_int_equal(o.n_rows, 21);
    assert_int_equal(s.n_rows, 2);
    const char *cols[] = {"rg", "rg_a", "rg_p", "energy"};
    const char *means[] = {"rg_mean", "rg_a_mean", "rg_p_mean", "energy_mean"};
    for (int v = 0; v < 2; v++) {
        /* value v runs [v, v + 1]; its window is [v + 0.5, v + 1] */
        double lo = v + 0.5 - 1e-9, hi = v + 1.0 + 1e-9;
        for (int c = 0; c < 4; c++) {
            double x[32];
            int n = 0;
            for (int r = 0; r < o.n_rows; r++) {
                double t = num(&o, r, "t");
                if (t >= lo && t <= hi)
                    x[n++] = num(&o, r, cols[c]);
            }
            assert_int_equal(n, 6); /* 0.5, 0.6, ..., 1.0 */
            double m = mean_sel(x, n);
            assert_rel(num(&s, v, means[c]), m, 1e-9, 1e-15);
            if (c == 0) {
                /* 6 samples: too few for blocking, so the plain standard error */
                double var = 0.0;
                for (int i = 0; i < n; i++)
                    var += (x[i] - m) * (x[i] - m);
                double sem = sqrt(var / (n * (n - 1.0)));
                double got = num(&s, v, "rg_sem");
                assert_true(isfinite(got) && got >= 0.0);
                assert_rel(got, sem, 1e-4, 1e-11);
            }
        }
    }
    free_csv(&o);
    free_csv(&s);
}

/* ---- 6. state.csv and state_links.csv ---- */

static void test_state_output(void **state)
{
    (void)state;
    const int rows = 6, cols = 6, n = rows * cols;
    const int intact = rows * (cols - 1) + (rows - 1) * (2 * cols - 1); /* 85 */
    const double f = 3.0, ls = 0.01; /* the default soft length (test_scene checks it) */
    const char *sets[] = {SMALL, "network.keep=0.9", "activity.force=3.0",
                          "protocol=( { time = 1.0; } )",
                          "outputs={ state = { at = ( 0.5, \"end\" ); }; }"};
    anet_sim *sim = make_sim(sets, NSETS(sets));
    int kept = sim->lat->n_bonds;
    anet_error err;
    int rc = run_into(sim, dir_of("state"), &err);
    if (rc != ANET_OK)
        fail_msg("run: %s", err.text);
    free_sim(sim);
    assert_true(kept > 0 && kept < intact);

    csv_table s = read_csv(file_in(dir_of("state"), "state.csv"));
    csv_table l = read_csv(file_in(dir_of("state"), "state_links.csv"));
    assert_header(&s, "t,node,i,j,x,y,sigma_mean,active");
    assert_header(&l, "t,bond,a,b,active,on");
    const char *times[] = {"0.5", "1"};
    assert_int_equal(s.n_rows, 2 * n);
    assert_int_equal(l.n_rows, 2 * kept);

    int ii[36], jj[36], act_node[36], act_seen[36];
    for (int k = 0; k < 2; k++) {
        double x[36], y[36], sig = 0.0;
        for (int q = 0; q < n; q++) {
            int r = k * n + q;
            assert_string_equal(cell(&s, r, "t"), times[k]);
            int node = (int)inum(&s, r, "node");
            int i = (int)inum(&s, r, "i"), j = (int)inum(&s, r, "j");
            assert_int_equal(node, q);
            assert_true(i >= 0 && i < cols && j >= 0 && j < rows);
            assert_int_equal(node, j * cols + i);
            ii[q] = i;
            jj[q] = j;
            x[q] = num(&s, r, "x");
            y[q] = num(&s, r, "y");
            sig += num(&s, r, "sigma_mean");
            int a = (int)inum(&s, r, "active");
            assert_true(a == 0 || a == 1);
            if (k == 0)
                act_node[q] = a;
            else
                assert_int_equal(a, act_node[q]);
            act_seen[q] = 0;
        }
        /* bonds: distinct nearest-neighbour pairs of the undeformed lattice;
         * sum over bonds of T L with T = K (L - 1) + f s(L) if ON */
        double tl = 0.0, tl_abs = 0.0;
        unsigned char seen[36][36];
        memset(seen, 0, sizeof seen);
        for (int q = 0; q < kept; q++) {
            int r = k * kept + q;
            assert_string_equal(cell(&l, r, "t"), times[k]);
            int a = (int)inum(&l, r, "a"), b = (int)inum(&l, r, "b");
            assert_true(a >= 0 && a < n && b >= 0 && b < n && a != b);
            double dx0 = (ii[a] + 0.5 * (jj[a] % 2)) - (ii[b] + 0.5 * (jj[b] % 2));
            double dy0 = (jj[a] - jj[b]) * sqrt(3.0) / 2.0;
            assert_close(hypot(dx0, dy0), 1.0, 1e-12);
            int lo = a < b ? a : b, hi = a < b ? b : a;
            assert_false(seen[lo][hi]);
            seen[lo][hi] = 1;
            int act = (int)inum(&l, r, "active"), on = (int)inum(&l, r, "on");
            assert_true((act == 0 || act == 1) && (on == 0 || on == 1));
            assert_true(on <= act);
            if (act)
                act_seen[a] = act_seen[b] = 1;
            double L = hypot(x[a] - x[b], y[a] - y[b]);
            /* the active tension below the soft length ls: f (3 u^2 - 2 u^3), u = L/ls */
            double u = fmin(L / ls, 1.0);
            double T = (L - 1.0) + (on ? f * u * u * (3.0 - 2.0 * u) : 0.0);
            tl += T * L;
            tl_abs += fabs(T * L);
        }
        /* a node is active iff it belongs to an active link */
        for (int q = 0; q < n; q++)
            assert_int_equal(act_node[q], act_seen[q]);
        assert_true(tl_abs > 1e-3);
        assert_close(sig, tl, 1e-6 * tl_abs);
        printf("  [state] t = %s: sum sigma_mean = %.12g, sum T L = %.12g (%d bonds)\n", times[k],
               sig, tl, kept);
    }
    /* bond indices run over the intact lattice, so they are distinct and < intact */
    for (int q = 1; q < kept; q++)
        assert_true(inum(&l, q, "bond") > inum(&l, q - 1, "bond"));
    assert_true(inum(&l, kept - 1, "bond") < intact);
    free_csv(&s);
    free_csv(&l);
}

/* ---- 7. resolved.scene reproduces the run ---- */

static int same_bytes(const char *p, const char *q)
{
    size_t n, m;
    char *a = slurp(p, &n), *b = slurp(q, &m);
    int same = n == m && memcmp(a, b, n) == 0;
    free(a);
    free(b);
    return same;
}

static void test_resolved_scene(void **state)
{
    (void)state;
    const char *sets[] = {
        SMALL,
        "network.keep=0.95",
        "network.jitter=0.05",
        "activity.seed=12345",
        "protocol=( { time = 0.5; }, { force = [1.0, -0.5]; time = 0.3; average_from = 0.1; } )",
        "outputs={ observables = { every = 0.05; }; summary = { every = 0.02; }; "
        "state = { at = ( 0.2, \"end\" ); }; }"};
    run_ok(sets, NSETS(sets), "resolved_a");
    const char *a = dir_of("resolved_a");
    const char *path = file_in(a, "resolved.scene");
    struct stat st;
    assert_int_equal(stat(path, &st), 0);
    assert_true(st.st_size > 0);

    anet_error err;
    anet_error_reset(&err);
    anet_scene *sc = anet_scene_load(path, NULL, 0, &err);
    if (sc == NULL)
        fail_msg("resolved.scene: %s", err.text);
    assert_int_equal(sc->network.rows, 6);
    assert_int_equal(sc->n_stages, 2);
    anet_sim *sim = anet_sim_alloc(sc, &err);
    if (sim == NULL)
        fail_msg("sim: %s", err.text);
    const char *b = dir_of("resolved_b");
    int rc = run_into(sim, b, &err);
    if (rc != ANET_OK)
        fail_msg("rerun: %s", err.text);
    anet_sim_free(sim);
    anet_scene_free(sc);
    const char *files[] = {"summary.csv", "observables.csv", "state.csv", "state_links.csv"};
    for (int i = 0; i < 4; i++)
        if (!same_bytes(file_in(a, files[i]), file_in(b, files[i])))
            fail_msg("%s differs between the run and the rerun of its resolved.scene", files[i]);
}

/* ---- 8. atomic outputs and I/O failure ---- */

static int count_tmp_files(const char *dir)
{
    DIR *d = opendir(dir);
    assert_non_null(d);
    int n = 0;
    struct dirent *e;
    while ((e = readdir(d)) != NULL)
        if (strstr(e->d_name, ".tmp-") != NULL)
            n++;
    closedir(d);
    return n;
}

static void test_outputs_atomic_and_io_failure(void **state)
{
    (void)state;
    const char *sets[] = {SMALL, "protocol=( { time = 0.5; } )",
                          "outputs={ observables = { every = 0.1; }; summary = { every = 0.1; }; "
                          "state = { at = ( \"end\" ); }; }"};
    run_ok(sets, NSETS(sets), "atomic");
    const char *dir = dir_of("atomic");
    assert_int_equal(count_tmp_files(dir), 0);
    const char *files[] = {"resolved.scene", "observables.csv", "summary.csv", "state.csv",
                           "state_links.csv"};
    for (int i = 0; i < 5; i++) {
        struct stat st;
        if (stat(file_in(dir, files[i]), &st) != 0)
            fail_msg("%s was not written", files[i]);
    }

    /* a directory that cannot be created */
    anet_sim *sim = make_sim(sets, NSETS(sets));
    anet_error err;
    const char *bad = "/proc/anet-test-run-cannot-create";
    int rc = run_into(sim, bad, &err);
    free_sim(sim);
    assert_int_equal(rc, ANET_EIO);
    assert_int_equal(err.status, ANET_EIO);
    if (strstr(err.text, bad) == NULL)
        fail_msg("the message does not name %s: %s", bad, err.text);
}

/* ---- 9. numerical failure ---- */

static void test_numerical_failure(void **state)
{
    (void)state;
    /* dt far beyond the predicted limit: refused before anything runs ... */
    const char *refused[] = {SMALL, "dynamics.dt=1.0", "protocol=( { time = 100.0; } )",
                             "outputs={ observables = { every = 1.0; }; }"};
    anet_sim *sim = make_sim(refused, NSETS(refused));
    anet_error err;
    int rc = run_into(sim, dir_of("refused"), &err);
    free_sim(sim);
    assert_int_equal(rc, ANET_EINPUT);
    assert_non_null(strstr(err.text, "exceeds the stability limit of heun"));
    /* ... and, allowed, a numerical failure at run time */
    const char *sets[] = {SMALL, "dynamics.dt=1.0", "dynamics.allow_unstable=true",
                          "protocol=( { time = 100.0; } )",
                          "outputs={ observables = { every = 1.0; }; }"};
    sim = make_sim(sets, NSETS(sets));
    const char *dir = dir_of("numeric");
    rc = run_into(sim, dir, &err);
    free_sim(sim);
    assert_int_equal(rc, ANET_ENUMERIC);
    const char *p = strstr(err.text, "numerical failure at t =");
    if (p == NULL)
        fail_msg("unexpected message: %s", err.text);
    double t_fail = strtod(p + strlen("numerical failure at t ="), NULL);
    assert_true(t_fail >= 1.0 && t_fail < 100.0);

    /* the rows written before the failure stay, whole (read_csv checks that
     * every line ends in '\n' and has all its fields), one per step */
    csv_table t = read_csv(file_in(dir, "observables.csv"));
    assert_true(t.n_rows >= 1);
    for (int r = 0; r < t.n_rows; r++) {
        assert_close(num(&t, r, "t"), (double)r, 1e-12);
        assert_true(isfinite(num(&t, r, "rg")) && isfinite(num(&t, r, "energy")));
    }
    assert_true(num(&t, t.n_rows - 1, "t") < t_fail);
    printf("  [numeric] dt = 1: failure at t = %g, %d whole rows kept (t = 0 .. %g)\n", t_fail,
           t.n_rows, num(&t, t.n_rows - 1, "t"));
    free_csv(&t);
    assert_int_equal(count_tmp_files(dir), 0);
}

/* An 8 x 8 active core at f = 2 > K b, every active link ON for good, 20
 * time units: its core bonds collapse. */
#define COLLAPSING_CORE                                                                            \
    "network.rows=8", "network.cols=8", "activity.pattern=\"core\"", "activity.phi=0.25",          \
        "activity.force=2.0", "activity.switching=\"frozen\"", "activity.p_on=1.0",                \
        "protocol=( { time = 20.0; } )"

/* Chatter is not blow-up: an 8 x 8 active core at f = 2, all ON, with the
 * bare law (soft length 1e-9) passes the check at the start (its limit
 * there is 0.157) but its collapsing bonds take the limit below dt = 0.01
 * within 10 time units and chatter about zero length. The study's recipe
 * runs through: the energy rises at checks while the spring network stays
 * within its limit, so the run goes on, counting the chattering links; the
 * count in observables.csv is the ON links shorter than f dt (heun's
 * 2 f / L dt > 2 for the bare law), counted here independently from the
 * positions in state.csv. */
static void test_chatter_is_not_blowup(void **state)
{
    (void)state;
    const char *sets[] = {COLLAPSING_CORE,
                          "outputs={ observables = { every = 0.5; chatter = true; }; "
                          "state = { at = ( \"end\" ); }; }",
                          "activity.cutoff=1e-9"};
    anet_sim *sim = make_sim(sets, NSETS(sets));
    const char *dir = dir_of("chatter");
    anet_error err;
    int rc = run_into(sim, dir, &err);
    if (rc != ANET_OK)
        fail_msg("the bare law's chatter stopped the run: %s", err.text);
    assert_int_equal(sim->step, sim->total_steps);
    print_message("bare law: chatter from t = %g, up to %d links, energy rose at %d checks "
                  "(springs' limit %g)\n",
                  sim->chatter_t, sim->chatter_max, sim->chatter_rises, sim->chatter_springs_dt);
    assert_true(sim->chatter_t > 0.0 && sim->chatter_t < 20.0);
    assert_true(sim->chatter_max >= 1);
    assert_true(sim->chatter_rises >= 1);
    assert_true(sim->chatter_springs_dt > 0.01);
    /* the last row's count against the ON links shorter than f dt */
    csv_table t = read_csv(file_in(dir, "observables.csv"));
    assert_int_equal(t.n_rows, 41);
    int max_col = 0;
    for (int r = 0; r < t.n_rows; r++)
        max_col = (int)fmax(max_col, num(&t, r, "n_chatter"));
    assert_int_equal(max_col <= sim->chatter_max, 1);
    int n_last = (int)num(&t, t.n_rows - 1, "n_chatter");
    free_csv(&t);
    csv_table nodes = read_csv(file_in(dir, "state.csv"));
    csv_table links = read_csv(file_in(dir, "state_links.csv"));
    int expect = 0;
    for (int r = 0; r < links.n_rows; r++) {
        if (num(&links, r, "on") != 1.0)
            continue;
        int a = (int)num(&links, r, "a"), b = (int)num(&links, r, "b");
        double dx = num(&nodes, b, "x") - num(&nodes, a, "x");
        double dy = num(&nodes, b, "y") - num(&nodes, a, "y");
        expect += sqrt(dx * dx + dy * dy) < 2.0 * 0.01;
    }
    free_csv(&nodes);
    free_csv(&links);
    print_message("at the end: %d chattering links, %d ON links shorter than f dt\n", n_last,
                  expect);
    assert_int_equal(n_last, expect);
    free_sim(sim);
    assert_int_equal(count_tmp_files(dir), 0);

    /* with a soft length whose stiffness heun follows (1.5 f / ls dt < 1)
     * nothing chatters */
    const char *soft[] = {COLLAPSING_CORE, "outputs={ observables = { every = 0.5; }; }",
                          "activity.cutoff=0.4"};
    sim = make_sim(soft, NSETS(soft));
    assert_int_equal(run_into(sim, dir_of("soft"), &err), ANET_OK);
    assert_true(sim->chatter_t < 0.0 && sim->chatter_max == 0 && sim->chatter_rises == 0);
    free_sim(sim);
}

/* A genuine blow-up still stops: extensile links at f = -6 on the 12 x 12
 * core at heun's dt = 0.3 (within the start's limit, 0.339 for the springs,
 * as f_max = 0) stretch the sheet until it runs away; the run stops with
 * ANET_ENUMERIC, the time and the step, and summary.csv keeps the force
 * value it stopped in, marked partial and ending at the stop. */
static void test_blowup_stops(void **state)
{
    (void)state;
    const char *sets[] = {"network.rows=12",
                          "network.cols=12",
                          "network.jitter=0.01",
                          "activity.pattern=\"core\"",
                          "activity.phi=0.2",
                          "activity.force=-6.0",
                          "dynamics.dt=0.3",
                          "protocol=( { time = 300.0; average_from = 5.0; } )",
                          "outputs={ summary = { every = 0.3; }; }"};
    anet_sim *sim = make_sim(sets, NSETS(sets));
    const char *dir = dir_of("blowup");
    anet_error err;
    int rc = run_into(sim, dir, &err);
    int64_t stop = sim->step;
    double dt = sim->dt;
    free_sim(sim);
    assert_int_equal(rc, ANET_ENUMERIC);
    const char *p = strstr(err.text, " at t = ");
    if (p == NULL || strstr(err.text, "(step ") == NULL)
        fail_msg("the message names no time and step: %s", err.text);
    double t_fail = strtod(p + strlen(" at t = "), NULL);
    assert_true(t_fail > 5.0 && t_fail < 300.0);
    csv_table t = read_csv(file_in(dir, "summary.csv"));
    assert_int_equal(t.n_rows, 1);
    assert_int_equal((int)num(&t, 0, "partial"), 1);
    assert_close(num(&t, 0, "t_end"), stop * dt, 1e-9);
    assert_true(isfinite(num(&t, 0, "rg_mean")));
    print_message("blow-up: stopped at t = %g, partial row ends at %g, rg_mean %g\n", t_fail,
                  num(&t, 0, "t_end"), num(&t, 0, "rg_mean"));
    free_csv(&t);
    assert_int_equal(count_tmp_files(dir), 0);
}

/* The energy check stops a genuine blow-up of the springs: a 12 x 12
 * sheet of springs stretched four times has the spring stiffness of long
 * bonds (K along and 0.75 K across each bond: lambda 8.0 against 5.9 at
 * rest), so heun at dt = 0.3 (within the rest sheet's limit 0.34, but
 * not the stretched one's) is beyond the spring network's own limit; the
 * run (straight through anet_sim_run: the start's refusal would see the
 * stretched sheet) stops with the springs' limit, below dt. */
static void test_blowup_of_the_springs(void **state)
{
    (void)state;
    const char *sets[] = {"network.rows=12", "network.cols=12", "activity.phi=0.0",
                          "dynamics.dt=0.3", "protocol=( { time = 60.0; } )"};
    anet_sim *sim = make_sim(sets, NSETS(sets));
    for (int i = 0; i < sim->lat->n_nodes; i++) {
        sim->x[i] = 4.0 * (sim->x[i] - 5.5);
        sim->y[i] = 4.0 * (sim->y[i] - 4.8);
    }
    anet_error err;
    anet_error_reset(&err);
    int rc = anet_sim_run(sim, NULL, 0, NULL, &err);
    free_sim(sim);
    assert_int_equal(rc, ANET_ENUMERIC);
    print_message("stretched springs at dt = 0.3: %s\n", err.text);
    const char *p = strstr(err.text, "for the spring network alone at this state, 2 / lambda = ");
    if (strstr(err.text, "numerical blow-up at t = ") == NULL || p == NULL)
        fail_msg("not stopped by the springs' limit: %s", err.text);
    double limit =
        strtod(p + strlen("for the spring network alone at this state, 2 / lambda = "), NULL);
    assert_true(limit < 0.3);
}

/* ---- 10. the stability limit as it moves ---- */

/* outputs.observables.stability: lambda_max at the first row is the
 * Hessian's at the start (independently computed, the links ON then),
 * never above its Gershgorin bound, dt_max = 2 / lambda_max for heun; an
 * active core at f = 2 > K b collapses, so the limit shrinks as it folds.
 * With the bare law (soft length 1e-9) it falls below the study's
 * dt = 0.01; with the default soft length it stays above it. Returns the
 * smallest dt_max of the run. */
static double stability_columns(const char *law, const char *name)
{
    const char *sets[] = {COLLAPSING_CORE,
                          "outputs={ observables = { every = 5.0; stability = true; }; }",
                          "dynamics.allow_unstable=true", law};
    anet_sim *sim = make_sim(sets, NSETS(sets) - (law == NULL));
    double lam0 = 0.0;
    assert_int_equal(anet_hessian_lambda_max(sim->lat, sim->x, sim->y, sim->fa,
                                             sim->scene->activity.cutoff, 0, 1e-10, &lam0),
                     ANET_OK);
    anet_error err;
    const char *dir = dir_of(name);
    assert_int_equal(run_into(sim, dir, &err), ANET_OK);
    free_sim(sim);
    char path[1200];
    snprintf(path, sizeof path, "%s/observables.csv", dir);
    csv_table t = read_csv(path);
    assert_int_equal(t.n_rows, 5);
    assert_close(num(&t, 0, "lambda_max"), lam0, 1e-5 * lam0);
    double dt_min = INFINITY;
    for (int r = 0; r < t.n_rows; r++) {
        double lam = num(&t, r, "lambda_max");
        print_message("%s: t = %g: lambda_max %.6g, bound %.6g, dt_max %.6g\n", name,
                      num(&t, r, "t"), lam, num(&t, r, "lambda_bound"), num(&t, r, "dt_max"));
        assert_true(num(&t, r, "lambda_bound") >= lam);
        assert_close(num(&t, r, "dt_max"), 2.0 / lam, 1e-9 * (2.0 / lam));
        dt_min = fmin(dt_min, num(&t, r, "dt_max"));
    }
    assert_true(num(&t, t.n_rows - 1, "lambda_max") > 1.5 * lam0);
    free_csv(&t);
    return dt_min;
}

static void test_stability_columns(void **state)
{
    (void)state;
    assert_true(stability_columns("activity.cutoff=1e-9", "stability_bare") < 0.01);
    assert_true(stability_columns("activity.cutoff=0.4", "stability") > 0.01);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_segment_timing),
        cmocka_unit_test(test_hysteresis_dedupe),
        cmocka_unit_test(test_output_times_nearest_step),
        cmocka_unit_test(test_state_carries_over),
        cmocka_unit_test(test_averaging_window),
        cmocka_unit_test(test_state_output),
        cmocka_unit_test(test_resolved_scene),
        cmocka_unit_test(test_outputs_atomic_and_io_failure),
        cmocka_unit_test(test_numerical_failure),
        cmocka_unit_test(test_chatter_is_not_blowup),
        cmocka_unit_test(test_blowup_stops),
        cmocka_unit_test(test_blowup_of_the_springs),
        cmocka_unit_test(test_stability_columns),
    };
    return cmocka_run_group_tests(tests, setup_root, teardown_root);
}
