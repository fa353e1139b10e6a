/* Shared helpers of the project's cmocka tests. */
#ifndef ANET_TESTUTIL_H
#define ANET_TESTUTIL_H

#include <dirent.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmocka.h>

#include "scene/scene.h"
#include "sim/sim.h"

/* |a - b| <= tol, reporting both values on failure (cmocka's own float
 * assertion works in single precision). */
#define assert_close(a, b, tol)                                                                    \
    do {                                                                                           \
        double a_ = (a), b_ = (b), t_ = (tol);                                                     \
        if (!(fabs(a_ - b_) <= t_))                                                                \
            fail_msg("%s = %.17g, %s = %.17g: differ by %.3g > %.3g", #a, a_, #b, b_,              \
                     fabs(a_ - b_), t_);                                                           \
    } while (0)

/* A simulation of the built-in scene with the given --set overrides. */
static inline anet_sim *make_sim(const char **sets, int n)
{
    anet_error err;
    anet_error_reset(&err);
    anet_scene *sc = anet_scene_load(NULL, sets, n, &err);
    if (sc == NULL)
        fail_msg("scene: %s", err.text);
    anet_sim *sim = anet_sim_alloc(sc, &err);
    if (sim == NULL)
        fail_msg("sim: %s", err.text);
    return sim;
}

/* Every kept bond of sim at length len, to tol. */
static inline void assert_bonds_at(const anet_sim *sim, double len, double tol)
{
    const anet_lattice *lat = sim->lat;
    for (int s = 0; s < lat->n_slots; s++)
        if (lat->km[s] > 0)
            assert_close(hypot(sim->x[lat->slot_b[s]] - sim->x[lat->slot_a[s]],
                               sim->y[lat->slot_b[s]] - sim->y[lat->slot_a[s]]),
                         len, tol);
}

/* Frees a simulation made by make_sim and its scene. */
static inline void free_sim(anet_sim *sim)
{
    anet_scene *sc = (anet_scene *)sim->scene;
    anet_sim_free(sim);
    anet_scene_free(sc);
}

/* A scratch directory for a test program: "/tmp/<prefix>_XXXXXX" made in
 * dir (256 bytes); 0 or -1, as cmocka's group setup wants. */
static inline int scratch_make(char *dir, const char *prefix)
{
    snprintf(dir, 256, "/tmp/%s_XXXXXX", prefix);
    return mkdtemp(dir) == NULL ? -1 : 0;
}

/* Removes path and, for a directory, everything in it (no shell). */
static inline void scratch_remove_tree(const char *path)
{
    struct stat st;
    if (lstat(path, &st) != 0)
        return;
    if (S_ISDIR(st.st_mode)) {
        DIR *d = opendir(path);
        if (d != NULL) {
            struct dirent *e;
            while ((e = readdir(d)) != NULL) {
                if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0)
                    continue;
                size_t n = strlen(path) + strlen(e->d_name) + 2;
                char *sub = malloc(n);
                if (sub == NULL)
                    continue;
                snprintf(sub, n, "%s/%s", path, e->d_name);
                scratch_remove_tree(sub);
                free(sub);
            }
            closedir(d);
        }
        rmdir(path);
    } else {
        unlink(path);
    }
}

/* Removes a scratch directory and everything in it, or with ANET_TEST_KEEP
 * set keeps it and says where; 0, as cmocka's group teardown wants. */
static inline int scratch_remove(const char *dir)
{
    if (getenv("ANET_TEST_KEEP") != NULL)
        printf("  outputs kept in %s\n", dir);
    else
        scratch_remove_tree(dir);
    return 0;
}

/* dir/name in one of four rotating static buffers. */
static inline const char *scratch_path(const char *dir, const char *name)
{
    static char paths[4][512];
    static int next;
    char *p = paths[next++ % 4];
    snprintf(p, 512, "%s/%s", dir, name);
    return p;
}

/* Fails if a file of the folder dir looks like a "<path>.tmp-<pid>"
 * temporary (a write that did not commit or clean up). */
static inline void scratch_assert_no_temporaries(const char *dir)
{
    DIR *d = opendir(dir);
    assert_non_null(d);
    struct dirent *e;
    while ((e = readdir(d)) != NULL)
        if (strstr(e->d_name, ".tmp-") != NULL) {
            char name[256];
            snprintf(name, sizeof name, "%s", e->d_name);
            closedir(d);
            fail_msg("temporary left behind: %s/%s", dir, name);
        }
    closedir(d);
}

/* The whole file at path, NUL-terminated, malloc'd (free it), its length
 * in *len; fails the test if it cannot be opened. Reads pipes too. */
static inline char *slurp(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    if (f == NULL)
        fail_msg("%s: cannot open", path);
    size_t cap = 4096, n = 0;
    char *p = malloc(cap + 1);
    assert_non_null(p);
    for (;;) {
        size_t got = fread(p + n, 1, cap - n, f);
        n += got;
        if (n < cap)
            break;
        cap *= 2;
        p = realloc(p, cap + 1);
        assert_non_null(p);
    }
    fclose(f);
    p[n] = '\0';
    *len = n;
    return p;
}

/* The path of the repository file rel (as from tests/, e.g.
 * "../docs/scenes.md") into buf: beside this source file. */
static inline void repo_path(char *buf, size_t n, const char *rel)
{
    snprintf(buf, n, "%s", __FILE__);
    char *slash = strrchr(buf, '/');
    if (slash)
        slash[1] = '\0';
    else
        buf[0] = '\0';
    strncat(buf, rel, n - strlen(buf) - 1);
}

static inline int file_exists(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0;
}

#endif
