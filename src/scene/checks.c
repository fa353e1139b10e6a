/* The checks that span several keys, run once every key is read: the
 * sheet's size, the movie's time span, and no two images (snapshots, heat
 * maps, the movie) writing the same file. Each message blames the key a
 * --set changed when only one of the two came from one.
 */
#include <stdio.h>
#include <string.h>

#include <libconfig.h>

#include "scene/scene.h"
#include "scene/schema.h"

/* The sheet's size: rows*cols in [2, 10^7]. */
static int network_check(ctx *c)
{
    const anet_scene_network *nw = &c->scene->network;
    long long nodes = (long long)nw->rows * nw->cols;
    if (nodes >= 2 && nodes <= 10000000)
        return ANET_OK;
    const config_setting_t *rows = config_lookup(c->cfg, "network.rows");
    const config_setting_t *cols = config_lookup(c->cfg, "network.cols");
    const config_setting_t *blame = sc_blame_of(cols, rows);
    return sc_bad(c, blame, blame == rows ? "network.rows" : "network.cols",
                  "rows*cols = %lld is out of range: must be in [2, 10^7]", nodes);
}

/* Every stage's steps per force value, round(time / dt), within [0.5,
 * ANET_MAX_STEPS]: a time of 1e17 or a dt of 1e-320 would overflow the step
 * count (a time below dt still runs one step). Blames dt or the time,
 * whichever a --set changed. */
static int steps_check(ctx *c)
{
    const anet_scene *sc = c->scene;
    const double dt = sc->dynamics.dt;
    const config_setting_t *sdt = config_lookup(c->cfg, "dynamics.dt");
    const config_setting_t *protocol = config_lookup(c->cfg, "protocol");
    for (int i = 0; i < sc->n_stages; i++) {
        const double steps = sc->stages[i].time / dt;
        if (steps <= ANET_MAX_STEPS)
            continue;
        const config_setting_t *item =
            protocol ? config_setting_get_elem(protocol, (unsigned)i) : NULL;
        const config_setting_t *stime = item ? config_setting_get_member(item, "time") : NULL;
        const config_setting_t *blame = sc_blame_of(stime, sdt);
        char kp[KEY_MAX], t[48], d[48];
        snprintf(kp, sizeof kp, "protocol.[%d].time", i);
        sc_fmt_num(t, sizeof t, sc->stages[i].time, 0);
        sc_fmt_num(d, sizeof d, dt, 0);
        return sc_bad(c, blame, blame == sdt && sdt != NULL ? "dynamics.dt" : kp,
                      "time %s at dt = %s is %.3g steps per force value: at most %.0e (a larger "
                      "dt or a shorter time)",
                      t, d, steps, ANET_MAX_STEPS);
    }
    return ANET_OK;
}

/* The movie: `to` not before `from`. */
static int movie_check(ctx *c)
{
    const anet_scene *sc = c->scene;
    const anet_scene_movie *mv = &sc->outputs.movie;
    if (!mv->enabled)
        return ANET_OK;
    if (mv->to >= 0 && mv->to < mv->from) {
        char t[48], f[48];
        sc_fmt_num(t, sizeof t, mv->to, 0);
        sc_fmt_num(f, sizeof f, mv->from, 0);
        return sc_bad(c,
                      sc_blame_of(config_lookup(c->cfg, "outputs.movie.to"),
                                  config_lookup(c->cfg, "outputs.movie.from")),
                      "outputs.movie.to",
                      "%s is out of range: must be >= from or \"end\" (from = %s)", t, f);
    }
    return ANET_OK;
}

/* One image the run writes: an item of a list of images, or the movie. */
typedef struct {
    int list;                        /* its list (an index of `sc_lists`); IN_SCENE: the movie */
    int index;                       /* its index in the list */
    const char *file;                /* its file */
    char owner[KEY_MAX];             /* "outputs.snapshot.[0]", "outputs.movie" */
    const char *noun;                /* "snapshot", "movie" */
    const config_setting_t *setting; /* its file in the tree; NULL: the default */
} image;

/* Image k of the scene (from 0): the items of the lists of images, in the
 * order of `sc_lists`, then the movie if it is on. Returns 0 past the last one.
 * With full, also the owner, noun and setting (for a message). */
static int image_at(const ctx *c, int k, int full, image *im)
{
    const anet_scene *sc = c->scene;
    for (int l = 0; l < N_IN; l++) {
        const key *fk = l == IN_SCENE ? NULL : sc_item_file_key(l);
        int n = fk != NULL ? *sc_list_count_c(sc, &sc_lists[l]) : 0;
        if (k >= n) {
            k -= n;
            continue;
        }
        im->list = l;
        im->index = k;
        im->file = sc_cfield(sc_list_item_c(sc, &sc_lists[l], k), fk);
        if (full) {
            const config_setting_t *list = config_lookup(c->cfg, sc_list_path(l));
            const config_setting_t *item =
                list != NULL ? config_setting_get_elem(list, (unsigned)k) : NULL;
            snprintf(im->owner, sizeof im->owner, "%s.[%d]", sc_list_path(l), k);
            im->noun = sc_lists[l].noun;
            im->setting = item != NULL ? config_setting_get_member(item, sc_leaf(fk->path)) : NULL;
        }
        return 1;
    }
    if (k > 0 || !sc->outputs.movie.enabled)
        return 0;
    im->list = IN_SCENE;
    im->index = 0;
    im->file = sc->outputs.movie.file;
    if (full) {
        snprintf(im->owner, sizeof im->owner, "outputs.movie");
        im->noun = "movie";
        im->setting = config_lookup(c->cfg, "outputs.movie.file");
    }
    return 1;
}

/* No two images (snapshots, heat maps, the movie) write the same file. The
 * message names both, at the later one unless only the earlier one's file
 * came from a --set (or the later one's is its default). */
static int image_files_check(ctx *c)
{
    image a, b;
    for (int j = 1; image_at(c, j, 0, &b); j++)
        for (int i = 0; i < j; i++) {
            image_at(c, i, 0, &a);
            if (strcmp(a.file, b.file) != 0)
                continue;
            image_at(c, i, 1, &a);
            image_at(c, j, 1, &b);
            const image *at = sc_blame_of(b.setting, a.setting) == b.setting ? &b : &a;
            const image *other = at == &b ? &a : &b;
            char kp[KEY_MAX], q[96], why[96];
            sc_join(kp, sizeof kp, at->owner, "file");
            sc_quote(q, sizeof q, at->file);
            if (a.list == IN_SCENE || b.list == IN_SCENE)
                snprintf(why, sizeof why, "the movie needs a file of its own");
            else
                snprintf(why, sizeof why, "each %s needs a file of its own", at->noun);
            return sc_bad(c, at->setting, kp, "%s is also the file of %s%s: %s", q, other->owner,
                          other->setting == NULL ? " (its default)" : "", why);
        }
    return ANET_OK;
}

/* Checks that span several keys. */
int sc_cross_checks(ctx *c)
{
    int rc = network_check(c);
    if (rc == ANET_OK)
        rc = steps_check(c);
    if (rc == ANET_OK)
        rc = movie_check(c);
    return rc != ANET_OK ? rc : image_files_check(c);
}
