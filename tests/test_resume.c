/* Checkpoints and resuming (run/run.h, sim.h, io/ckpt.h).
 *
 * Each method and switching law runs a small sheet through two stages
 * twice: once straight through, once stopped (as a signal stops it: the
 * progress callback says stop) twice at different places and resumed from
 * its checkpoint each time, in new simulations made from the scene. Every
 * CSV must come out byte for byte as the straight run's. Then the ways a
 * checkpoint or its folder can be wrong, each refused with a message that
 * says what is wrong. And a run without checkpoints computes the same, and
 * a run killed outright (no checkpoint at the stop) after a stage's end
 * goes on from the checkpoint there.
 */
#include "testutil.h"

#include <dirent.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "io/ckpt.h"
#include "run/run.h"

static char root[256];

static int setup_root(void **state)
{
    (void)state;
    return scratch_make(root, "anet_test_resume");
}

static int teardown_root(void **state)
{
    (void)state;
    return scratch_remove(root);
}

static const char *path_of(const char *a, const char *b)
{
    static char buf[4][1200];
    static int k;
    k = (k + 1) % 4;
    snprintf(buf[k], sizeof buf[k], "%s/%s%s%s", root, a, b[0] ? "/" : "", b);
    return buf[k];
}

static void spit(const char *path, const char *p, size_t n)
{
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    assert_int_equal(fwrite(p, 1, n, f), n);
    fclose(f);
}

/* Stops the run at its `stop_at`-th progress update after the start's
 * (0: never). */
typedef struct {
    int calls, stop_at;
} stopper;

static int progress_stop(void *ctx, const anet_sim *sim, int64_t step, int64_t total)
{
    (void)sim;
    (void)step;
    (void)total;
    stopper *s = ctx;
    return s->calls++ == s->stop_at;
}

/* Builds the scene of sets and runs it into root/dir (resuming or not),
 * stopped at the stop_at-th progress call; returns the status, err set. */
static int run_case(const char **sets, int n, const char *dir, int resume, int restart, int stop_at,
                    anet_error *err)
{
    anet_sim *sim = make_sim(sets, n);
    stopper s = {0, stop_at};
    int64_t at = -2;
    anet_run_desc desc = {path_of(dir, ""), "test_resume", progress_stop, &s,  NULL,
                          resume,           restart,       &at,           NULL};
    anet_error_reset(err);
    int rc = anet_run_scene(sim->scene, sim, &desc, err);
    if (resume && rc != ANET_EINPUT && at < 0)
        fail_msg("%s: resumed from no checkpoint: status %d, %s", dir, rc, err->text);
    free_sim(sim);
    return rc;
}

static void same_file(const char *a, const char *b)
{
    size_t na, nb;
    char *pa = slurp(a, &na), *pb = slurp(b, &nb);
    if (na != nb || memcmp(pa, pb, na) != 0)
        fail_msg("%s (%zu bytes) differs from %s (%zu bytes)", b, nb, a, na);
    free(pa);
    free(pb);
}

static const char *const csvs[] = {"observables.csv", "summary.csv",       "state.csv",
                                   "state_links.csv", "trajectory.extxyz", "trajectory_bonds.csv"};

/* A sheet through a long first stage and a force sweep, with every CSV
 * output and no images (the movie's parts: cli_resume), checkpoints every
 * 4 time units (and at the stage's end); method and switching given. */
#define BASE_SETS(method, switching)                                                               \
    "network.rows=6", "network.cols=7", "network.jitter=0.02", "activity.pattern=\"core\"",        \
        "activity.phi=0.3", "activity.force=1.5", "dynamics.dt=0.01",                              \
        "dynamics.method=\"" method "\"", "activity.switching=\"" switching "\"",                  \
        "protocol=({ time = 31.0; average_from = 5.0; }, { force = { from = 0.5; to = 1.5; "       \
        "step = 0.5; }; time = 10.0; average_from = 2.0; })",                                      \
        "outputs={ observables = { every = 0.25; stability = true; chatter = true; }; summary = "  \
        "{ "                                                                                       \
        "every = 0.05; }; state = { at = ( 3.0, 30.0, \"end\" ); }; trajectory = { every = 0.5; "  \
        "stress = true; }; checkpoint = { every = 4.0; "                                           \
        "}; }"

static void check_resume(const char **sets, int n, const char *name)
{
    anet_error err;
    char straight[64], stopped[64];
    snprintf(straight, sizeof straight, "%s-straight", name);
    snprintf(stopped, sizeof stopped, "%s-stopped", name);
    int rc = run_case(sets, n, straight, 0, 0, 0, &err);
    if (rc != ANET_OK)
        fail_msg("%s: %s", name, err.text);
    /* checkpoints change nothing in what a run computes */
    char bare[64];
    snprintf(bare, sizeof bare, "%s-bare", name);
    const char *off[n + 1];
    for (int i = 0; i < n; i++)
        off[i] = sets[i];
    off[n] = "outputs.checkpoint.enabled=false";
    if ((rc = run_case(off, n + 1, bare, 0, 0, 0, &err)) != ANET_OK)
        fail_msg("%s: %s", name, err.text);
    for (size_t i = 0; i < sizeof csvs / sizeof *csvs; i++)
        same_file(path_of(straight, csvs[i]), path_of(bare, csvs[i]));
    /* stopped at step 2048, resumed and stopped at 4096, resumed */
    assert_int_equal(run_case(sets, n, stopped, 0, 0, 1, &err), ANET_EINTR);
    size_t len;
    char *status = slurp(path_of(stopped, "run.status"), &len);
    assert_non_null(strstr(status, "interrupted"));
    free(status);
    assert_int_equal(access(path_of(stopped, "checkpoint/state.anet"), R_OK), 0);
    assert_int_equal(run_case(sets, n, stopped, 1, 0, 1, &err), ANET_EINTR);
    rc = run_case(sets, n, stopped, 1, 0, 0, &err);
    if (rc != ANET_OK)
        fail_msg("%s: resuming: %s", name, err.text);
    for (size_t i = 0; i < sizeof csvs / sizeof *csvs; i++)
        same_file(path_of(straight, csvs[i]), path_of(stopped, csvs[i]));
    status = slurp(path_of(stopped, "run.status"), &len);
    assert_string_equal(status, "complete\n");
    free(status);
    /* a completed run keeps no checkpoint */
    assert_int_not_equal(access(path_of(stopped, "checkpoint"), F_OK), 0);
}

#define CASE(fn, method, switching)                                                                \
    static void fn(void **state)                                                                   \
    {                                                                                              \
        (void)state;                                                                               \
        const char *sets[] = {BASE_SETS(method, switching)};                                       \
        check_resume(sets, sizeof sets / sizeof *sets, #fn);                                       \
    }

CASE(test_heun_telegraph, "heun", "telegraph")
CASE(test_euler_events, "euler", "events")
CASE(test_heun_full_telegraph, "heun-full", "telegraph")
CASE(test_rk4_frozen, "rk4", "frozen")
CASE(test_rkc_telegraph, "rkc", "telegraph")
CASE(test_backward_euler_telegraph, "backward-euler", "telegraph")
CASE(test_adaptive_events, "adaptive", "events")
CASE(test_relax_mean_field, "relax", "mean-field")

/* Killed at once (as kill -9) at its `stop_at`-th progress update after
 * the start's: no checkpoint at the stop, the last one stays. */
static int progress_die(void *ctx, const anet_sim *sim, int64_t step, int64_t total)
{
    if (progress_stop(ctx, sim, step, total))
        _exit(9);
    return 0;
}

/* The run killed (in a child process) after its stage's end, with
 * checkpoints only there, resumed from that one. */
static void check_resume_at_stage_end(const char **sets, int n, const char *name)
{
    anet_error err;
    char straight[64], killed[64];
    snprintf(straight, sizeof straight, "%s-straight", name);
    snprintf(killed, sizeof killed, "%s-killed", name);
    const char *only_ends[n + 1];
    for (int i = 0; i < n; i++)
        only_ends[i] = sets[i];
    only_ends[n] = "outputs.checkpoint.every=0";
    if (run_case(only_ends, n + 1, straight, 0, 0, 0, &err) != ANET_OK)
        fail_msg("%s: %s", name, err.text);
    fflush(NULL);
    pid_t pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        /* the stage ends at step 3100; the second update is at 4096 */
        anet_sim *sim = make_sim(only_ends, n + 1);
        stopper s = {0, 2};
        anet_run_desc desc = {
            path_of(killed, ""), "test_resume", progress_die, &s, NULL, 0, 1, NULL, NULL};
        anet_error e;
        anet_error_reset(&e);
        anet_run_scene(sim->scene, sim, &desc, &e);
        _exit(0); /* not reached when killed */
    }
    int status = 0;
    assert_int_equal(waitpid(pid, &status, 0), pid);
    assert_true(WIFEXITED(status) && WEXITSTATUS(status) == 9);
    int rc = run_case(only_ends, n + 1, killed, 1, 0, 0, &err);
    if (rc != ANET_OK)
        fail_msg("%s: resuming at the stage's end: %s", name, err.text);
    for (size_t i = 0; i < sizeof csvs / sizeof *csvs; i++)
        same_file(path_of(straight, csvs[i]), path_of(killed, csvs[i]));
}

static void test_heun_stage_end(void **state)
{
    (void)state;
    const char *sets[] = {BASE_SETS("heun", "telegraph")};
    check_resume_at_stage_end(sets, sizeof sets / sizeof *sets, "heun-stage-end");
}

static void test_adaptive_stage_end(void **state)
{
    (void)state;
    const char *sets[] = {BASE_SETS("adaptive", "events")};
    check_resume_at_stage_end(sets, sizeof sets / sizeof *sets, "adaptive-stage-end");
}

/* A stopped run's folder, for the refusals below: dir holds a run stopped
 * at its first progress call. */
static void stopped_run(const char *dir, const char **sets, int n)
{
    anet_error err;
    assert_int_equal(run_case(sets, n, dir, 0, 1, 1, &err), ANET_EINTR);
}

/* The error of resuming dir, which must be refused with a text holding
 * `expect`. */
static void refused(const char **sets, int n, const char *dir, const char *expect)
{
    anet_error err;
    int rc = run_case(sets, n, dir, 1, 0, 0, &err);
    if (rc == ANET_OK || strstr(err.text, expect) == NULL)
        fail_msg("resuming %s: status %d, '%s'; expected a refusal saying '%s'", dir, rc, err.text,
                 expect);
}

static void test_bad_checkpoints(void **state)
{
    (void)state;
    const char *sets[] = {BASE_SETS("heun", "telegraph")};
    const int n = sizeof sets / sizeof *sets;
    const char *dir = "bad";
    char ck[1200];
    snprintf(ck, sizeof ck, "%s", path_of(dir, "checkpoint/state.anet"));
    size_t len;
    char *good;
    anet_error err;

    /* a new run into a folder whose run can go on */
    stopped_run(dir, sets, n);
    assert_int_equal(run_case(sets, n, dir, 0, 0, 0, &err), ANET_EINPUT);
    assert_non_null(strstr(err.text, "resume it with `anet run --resume"));

    good = slurp(ck, &len);
    /* truncated */
    spit(ck, good, len - 9);
    refused(sets, n, dir, "truncated checkpoint");
    /* a byte changed in its data */
    good[len / 2] ^= 0x10;
    spit(ck, good, len);
    refused(sets, n, dir, "checksum");
    good[len / 2] ^= 0x10;
    /* not a checkpoint */
    spit(ck, "# a scene\n", 10);
    refused(sets, n, dir, "not an anet checkpoint");
    /* a format version of the future */
    good[8] = 99;
    spit(ck, good, len);
    refused(sets, n, dir, "format version 99");
    good[8] = (char)ANET_CKPT_VERSION;
    spit(ck, good, len);
    free(good);

    /* another scene */
    const char *other[n + 1];
    for (int i = 0; i < n; i++)
        other[i] = sets[i];
    other[n] = "activity.seed=99";
    refused(other, n + 1, dir, "another scene");

    /* a CSV changed since the checkpoint: a byte of its rows */
    char *csv = slurp(path_of(dir, "observables.csv"), &len);
    csv[len / 3] = csv[len / 3] == '1' ? '2' : '1';
    spit(path_of(dir, "observables.csv"), csv, len);
    refused(sets, n, dir, "was changed since");
    /* a refusal leaves the folder as it was */
    char *st = slurp(path_of(dir, "run.status"), &len);
    assert_non_null(strstr(st, "interrupted"));
    free(st);
    /* or cut short */
    spit(path_of(dir, "observables.csv"), csv, 20);
    refused(sets, n, dir, "was changed since");
    free(csv);

    /* with --restart it starts over and completes */
    assert_int_equal(run_case(sets, n, dir, 0, 1, 0, &err), ANET_OK);
    /* nothing to resume in a complete run, or where no run was */
    refused(sets, n, dir, "complete");
    refused(sets, n, "nothing", "no run to resume");
}

/* The checkpoint reader on bytes that are no checkpoint of a run. */
static void test_ckpt_parse(void **state)
{
    (void)state;
    anet_error err;
    const unsigned char *p;
    size_t n;
    unsigned char buf[64] = "ANETCKPT";
    anet_error_reset(&err);
    assert_int_equal(anet_ckpt_parse("x", buf, 8, 0, &p, &n, &err), ANET_EINPUT);
    assert_non_null(strstr(err.text, "truncated"));
    /* a header, and a section that runs past the end (the checksum skipped) */
    memset(buf + 8, 0, sizeof buf - 8);
    buf[8] = ANET_CKPT_VERSION;
    buf[16] = 20;
    memcpy(buf + 24, "SIM ", 4);
    buf[28] = 200;
    anet_error_reset(&err);
    assert_int_equal(anet_ckpt_parse("x", buf, 44, 1, &p, &n, &err), ANET_EINPUT);
    assert_non_null(strstr(err.text, "runs past the end"));
    /* empty: a whole (empty) run of sections */
    buf[16] = 0;
    anet_error_reset(&err);
    assert_int_equal(anet_ckpt_parse("x", buf, 24, 1, &p, &n, &err), ANET_OK);
    assert_int_equal(n, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_heun_telegraph),      cmocka_unit_test(test_euler_events),
        cmocka_unit_test(test_heun_full_telegraph), cmocka_unit_test(test_rk4_frozen),
        cmocka_unit_test(test_rkc_telegraph),       cmocka_unit_test(test_backward_euler_telegraph),
        cmocka_unit_test(test_adaptive_events),     cmocka_unit_test(test_relax_mean_field),
        cmocka_unit_test(test_heun_stage_end),      cmocka_unit_test(test_adaptive_stage_end),
        cmocka_unit_test(test_bad_checkpoints),     cmocka_unit_test(test_ckpt_parse),
    };
    return cmocka_run_group_tests(tests, setup_root, teardown_root);
}
