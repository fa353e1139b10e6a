/* libFuzzer target: the checkpoint reader behind `anet run --resume`, as a
 * user meets it. A small scene (a 5 x 5 sheet, every CSV output and a
 * lattice heat map, so every section of a checkpoint is there; 2050
 * steps) is stopped at its first progress update (step 2048), at
 * initialisation; its CSVs are kept.
 * Each input is then a checkpoint file: its CRC-32 is set right (so that
 * what it holds gets past the checksum, to the readers behind it), the
 * CSVs put back as the stop left them, and the run resumed from it. Any
 * input must be refused with an error or resumed to the end, never crash,
 * leak or behave undefinedly. With ANET_FUZZ_CKPT_SEED=DIR set, the
 * initialisation also writes the true checkpoint into DIR as a seed
 * (tests/fuzz.sh does, before the corpus is read). */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "io/ckpt.h"
#include "run/run.h"

int LLVMFuzzerInitialize(int *argc, char ***argv);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static const char scene_text[] =
    "network = { rows = 5; cols = 5; jitter = 0.02; };\n"
    "activity = { pattern = \"core\"; phi = 0.3; force = 1.5; };\n"
    "dynamics = { method = \"heun\"; dt = 0.01; };\n"
    "protocol = ( { time = 20.5; average_from = 1.0; } );\n"
    "outputs = { observables = { every = 0.5; }; summary = { every = 0.1; };\n"
    "            state = { at = ( 1.0, \"end\" ); };\n"
    "            heatmap = ( { file = \"h.png\"; layout = \"lattice\"; width = 32; height = 32; } "
    "); };\n";

static char dir[256];
#define N_CSV 4
static const char *const csv_names[N_CSV] = {"observables.csv", "summary.csv", "state.csv",
                                             "state_links.csv"};
static char *csv_data[N_CSV];
static size_t csv_len[N_CSV];

static const char *in_dir(const char *file)
{
    static char buf[2][512];
    static int k;
    k ^= 1;
    snprintf(buf[k], sizeof buf[k], "%s/%s", dir, file);
    return buf[k];
}

static int stop_first(void *ctx, const anet_sim *sim, int64_t step, int64_t total)
{
    (void)sim;
    (void)step;
    (void)total;
    return (*(int *)ctx)++ == 1; /* after the start's call */
}

/* Runs the scene into dir (resuming or not); its status. */
static int run(int resume, anet_progress_fn progress)
{
    anet_error err;
    anet_error_reset(&err);
    anet_scene *sc =
        anet_scene_load_text("fuzz.scene", scene_text, strlen(scene_text), NULL, 0, &err);
    anet_sim *sim = sc != NULL ? anet_sim_alloc(sc, &err) : NULL;
    int calls = 0, rc = err.status;
    if (sim != NULL) {
        anet_run_desc desc = {dir, "fuzz", progress, &calls, NULL, resume, !resume, NULL, NULL};
        rc = anet_run_scene(sc, sim, &desc, &err);
    }
    anet_sim_free(sim);
    anet_scene_free(sc);
    return rc;
}

static char *slurp(const char *path, size_t *n)
{
    FILE *f = fopen(path, "rb");
    if (f == NULL)
        return NULL;
    fseek(f, 0, SEEK_END);
    long len = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *p = malloc(len > 0 ? (size_t)len : 1);
    if (p != NULL && fread(p, 1, (size_t)len, f) != (size_t)len) {
        free(p);
        p = NULL;
    }
    fclose(f);
    *n = (size_t)len;
    return p;
}

static int spit(const char *path, const void *p, size_t n)
{
    FILE *f = fopen(path, "wb");
    if (f == NULL)
        return -1;
    int ok = fwrite(p, 1, n, f) == n;
    return fclose(f) == 0 && ok ? 0 : -1;
}

/* The folder's files, at exit. */
static void clean(void)
{
    static const char *const others[] = {"resolved.scene", "run.status", "h.png",
                                         "checkpoint/state.anet"};
    for (int i = 0; i < N_CSV; i++)
        remove(in_dir(csv_names[i]));
    for (size_t i = 0; i < sizeof others / sizeof *others; i++)
        remove(in_dir(others[i]));
    rmdir(in_dir("checkpoint"));
    rmdir(dir);
}

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    (void)argc;
    (void)argv;
    snprintf(dir, sizeof dir, "/tmp/anet-fuzz-ckpt-%ld", (long)getpid());
    mkdir(dir, 0755);
    atexit(clean);
    if (run(0, stop_first) != ANET_EINTR) {
        fprintf(stderr, "fuzz_ckpt: the scene did not stop with a checkpoint\n");
        abort();
    }
    for (int i = 0; i < N_CSV; i++)
        if ((csv_data[i] = slurp(in_dir(csv_names[i]), &csv_len[i])) == NULL)
            abort();
    const char *seed = getenv("ANET_FUZZ_CKPT_SEED");
    if (seed != NULL) {
        size_t n;
        char *ck = slurp(in_dir("checkpoint/state.anet"), &n), path[512];
        snprintf(path, sizeof path, "%s/seed.anet", seed);
        if (ck == NULL || spit(path, ck, n) != 0)
            abort();
        free(ck);
    }
    return 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    /* the folder as the stop left it, the input as its checkpoint */
    mkdir(in_dir("checkpoint"), 0755);
    for (int i = 0; i < N_CSV; i++)
        if (spit(in_dir(csv_names[i]), csv_data[i], csv_len[i]) != 0)
            return 0;
    uint8_t *ck = malloc(size > 0 ? size : 1);
    if (ck == NULL)
        return 0;
    memcpy(ck, data, size);
    if (size >= 24) {
        unsigned long crc = anet_crc32(0, ck + 24, size - 24);
        for (int i = 0; i < 4; i++)
            ck[12 + i] = (uint8_t)(crc >> (8 * i));
    }
    int bad = spit(in_dir("checkpoint/state.anet"), ck, size);
    free(ck);
    if (bad == 0)
        run(1, NULL);
    return 0;
}
