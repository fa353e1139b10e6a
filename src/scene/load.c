/* Loading a scene (anet_scene_load): the built-in default scene's text, the
 * file read, then defaults -> the parsed tree -> each --set grafted into it
 * -> every key validated into the struct -> the checks that span keys.
 */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <libconfig.h>

#include "scene/scene.h"
#include "scene/schema.h"

#define DEFAULT_SOURCE "<default>" /* the built-in scene's name in messages */

static const char default_text[] =
    "# The built-in default scene: the active-core sheet of the movie \"Mov1\".\n"
    "# A 50 x 50 triangular sheet (2500 nodes, 7301 bonds) whose central square\n"
    "# of bonds carries contractile force dipoles (phi ~ 0.2) that switch on and\n"
    "# off as a telegraph process; the sheet folds from its core.\n"
    "# Units: lengths b, forces K b, times gamma/K.\n"
    "\n"
    "description = \"Mov1: active-core sheet, 50 x 50, phi = 0.202, f = 3 K b\";\n"
    "\n"
    "network = {\n"
    "    rows = 50;           # rows of nodes\n"
    "    cols = 50;           # nodes per row\n"
    "    keep = 1.0;          # bond keep probability: an intact sheet\n"
    "    seed = 7;            # dilution seed\n"
    "    jitter = 0.0;        # no initial displacement\n"
    "    jitter_seed = 3;\n"
    "};\n"
    "\n"
    "activity = {\n"
    "    pattern = \"core\";    # active links in a central square\n"
    "    phi = 0.202;         # target fraction of active links\n"
    "    force = 3.0;         # f > 0: contractile dipoles (K b)\n"
    "    p_on = 0.5;          # stationary ON probability\n"
    "    tau = 1.0;           # decorrelation time of the switching\n"
    "    switching = \"telegraph\";\n"
    "    seed = 1;            # switching seed\n"
    "    pattern_seed = 1;    # used by the uniform pattern only\n"
    "};\n"
    "\n"
    "dynamics = {\n"
    "    method = \"heun\";     # the study's predictor-corrector\n"
    "    dt = 0.01;\n"
    "    check_every = 1.0;   # time between finiteness checks\n"
    "};\n"
    "\n"
    "# One stage at activity.force for 2000 time units; averages are taken from\n"
    "# average_from, which defaults to 0.9 * time = 1800.\n"
    "protocol = (\n"
    "    { time = 2000.0; }\n"
    ");\n"
    "\n"
    "outputs = {\n"
    "    observables = { file = \"observables.csv\"; every = 1.0; };\n"
    "    summary = { file = \"summary.csv\"; every = 1.0; };\n"
    "    state = { file = \"state.csv\"; at = ( \"end\" ); };\n"
    "    # the movie Mov1: a frame every 5 time units, 401 frames at 30 fps;\n"
    "    # the camera stays on the undeformed sheet, so folding shows as shrinking\n"
    "    movie = { file = \"Mov1.mp4\"; every = 5.0; fps = 30; width = 1280; height = 720; };\n"
    "    snapshot = ( { file = \"final.png\"; at = \"end\"; } );\n"
    "    # the per-node stress of the final shape, one 8 x 8 pixel cell per node\n"
    "    heatmap = ( { file = \"stress.png\"; at = \"end\"; },\n"
    "                { file = \"stress_network.png\"; at = \"end\"; layout = \"network\"; } );\n"
    "};\n";

const char *anet_scene_default_text(void)
{
    return default_text;
}

static char *read_file(const char *path, size_t *len, anet_error *err)
{
    FILE *f = fopen(path, "rb");
    buf b = {0};
    char chunk[8192];
    if (f == NULL) {
        sc_report(err, ANET_EIO, "%s: cannot read: %s", path, strerror(errno));
        return NULL;
    }
    for (;;) {
        size_t got = fread(chunk, 1, sizeof chunk, f);
        sc_buf_add(&b, chunk, got);
        if (got < sizeof chunk || b.oom)
            break;
        if (b.n > ANET_SCENE_MAX_BYTES) { /* /dev/zero, a movie given by mistake, ... */
            fclose(f);
            free(b.p);
            sc_report(err, ANET_EINPUT,
                      "%s: larger than %d MiB: not a scene file (scene files are text of a "
                      "few kB)",
                      path, ANET_SCENE_MAX_BYTES >> 20);
            return NULL;
        }
    }
    int failed = ferror(f);
    int e = errno;
    fclose(f);
    if (failed) {
        free(b.p);
        sc_report(err, ANET_EIO, "%s: cannot read: %s", path, strerror(e));
        return NULL;
    }
    if (b.oom) {
        free(b.p);
        sc_report(err, ANET_ENOMEM, "%s: out of memory", path);
        return NULL;
    }
    if (b.p == NULL)
        sc_buf_add(&b, "", 0);
    if (b.oom) {
        sc_report(err, ANET_ENOMEM, "%s: out of memory", path);
        return NULL;
    }
    *len = b.n;
    return b.p;
}

anet_scene *anet_scene_load(const char *path, const char *const *sets, int n_sets, anet_error *err)
{
    anet_error local;
    if (err == NULL) {
        err = &local;
        anet_error_reset(err);
    }
    if (path == NULL)
        return anet_scene_load_text(DEFAULT_SOURCE, default_text, strlen(default_text), sets,
                                    n_sets, err);
    size_t len = 0;
    char *text = read_file(path, &len, err);
    if (text == NULL)
        return NULL;
    anet_scene *sc = anet_scene_load_text(path, text, len, sets, n_sets, err);
    free(text);
    return sc;
}

/* The overrides a "[*]" item stands for, one per item of its list; they
 * live as long as the load (the settings they make point at them). */
typedef struct {
    origin **items;
    int n, cap;
} expanded;

static void expanded_free(expanded *e)
{
    for (int i = 0; i < e->n; i++) {
        free((char *)e->items[i]->text);
        free(e->items[i]);
    }
    free(e->items);
}

/* Applies the --set item o; "LIST.[*].KEY=VALUE" applies "LIST.[i].KEY=VALUE"
 * to every item i the list has (LIST a dotted path without indices, as
 * protocol or outputs.snapshot: `--set 'protocol.[*].time=20.0'` shortens
 * every stage). */
static int apply_every(ctx *c, config_t *cfg, origin *o, expanded *e)
{
    const char *eq = strchr(o->text, '='), *star = strstr(o->text, "[*]");
    if (star == NULL || (eq != NULL && star > eq))
        return sc_apply_set(c, cfg, o);
    size_t plen = (size_t)(star - o->text);
    if (plen < 2 || o->text[plen - 1] != '.' || memchr(o->text, '[', plen) != NULL ||
        (star[3] != '.' && star[3] != '=') ||
        (eq != NULL && strstr(star + 3, "[*]") != NULL && strstr(star + 3, "[*]") < eq))
        return sc_report(c->err, ANET_EINPUT,
                         "--set '%s': [*] stands for every item of a list named by a dotted "
                         "path, once: as in protocol.[*].time=20.0",
                         o->text);
    char list[128];
    snprintf(list, sizeof list, "%.*s", (int)(plen - 1), o->text);
    const config_setting_t *l = config_lookup(cfg, list);
    /* a file without a protocol runs the default one stage: [*] is [0] */
    int n = l != NULL && config_setting_type(l) == CONFIG_TYPE_LIST ? config_setting_length(l)
            : l == NULL && strcmp(list, "protocol") == 0            ? 1
                                                                    : -1;
    if (n < 0)
        return sc_report(c->err, ANET_EINPUT,
                         "--set '%s': %s: the scene has no list %s to set every item of", o->text,
                         list, list);
    for (int i = 0; i < n; i++) {
        if (e->n == e->cap) {
            int cap = e->cap ? 2 * e->cap : 16;
            origin **items = realloc(e->items, (size_t)cap * sizeof *items);
            if (items == NULL)
                return sc_report(c->err, ANET_ENOMEM, "out of memory");
            e->items = items;
            e->cap = cap;
        }
        size_t len = strlen(o->text) + 24;
        origin *one = malloc(sizeof *one);
        char *text = malloc(len);
        if (one == NULL || text == NULL) {
            free(one);
            free(text);
            return sc_report(c->err, ANET_ENOMEM, "out of memory");
        }
        snprintf(text, len, "%s.[%d]%s", list, i, star + 3);
        one->text = text;
        e->items[e->n++] = one;
        int rc = sc_apply_set(c, cfg, one);
        if (rc != ANET_OK)
            return rc;
    }
    return ANET_OK;
}

void anet_scene_note_overrides(anet_scene *sc, const char *const *sets, int n_sets)
{
    if (sc == NULL || sets == NULL || n_sets <= 0 || sc->description[0] == '\0')
        return;
    for (int i = 0; i < n_sets; i++) {
        const char *key;
        size_t len;
        if (anet_scene_set_key(sets[i], &key, &len) == ANET_OK && len == strlen("description") &&
            strncmp(key, "description", len) == 0)
            return;
    }
    char *d = sc->description;
    const size_t cap = sizeof sc->description;
    size_t n = strlen(d);
    int noted = 0;
    for (int i = 0; i < n_sets && n < cap; i++) {
        /* a key the results do not depend on (the threads) is not the scene's */
        const char *name;
        size_t len;
        char path[KEY_MAX];
        if (anet_scene_set_key(sets[i], &name, &len) == ANET_OK && len < sizeof path) {
            memcpy(path, name, len);
            path[len] = '\0';
            const key *k = sc_find_key(path);
            if (k != NULL && k->unwritten)
                continue;
        }
        n += (size_t)snprintf(d + n, cap - n, "%s%s", noted++ == 0 ? " (with --set " : ", ",
                              sets[i]);
    }
    if (noted > 0 && n < cap)
        n += (size_t)snprintf(d + n, cap - n, ")");
    if (n >= cap) /* cut short: say so */
        memcpy(d + cap - 5, "...)", 5);
}

anet_scene *anet_scene_load_text(const char *name, const char *src, size_t len,
                                 const char *const *sets, int n_sets, anet_error *err)
{
    anet_error local;
    config_t cfg;
    int have_cfg = 0;
    origin *origins = NULL;
    expanded every = {0};
    anet_scene *sc = NULL;
    ctx c = {0};
    if (err == NULL) {
        err = &local;
        anet_error_reset(err);
    }
    c.err = err;
    c.file = name;
    if (sets == NULL)
        n_sets = 0;

    sc = calloc(1, sizeof *sc);
    if (sc == NULL || (n_sets > 0 && (origins = calloc((size_t)n_sets, sizeof *origins)) == NULL)) {
        sc_report(err, ANET_ENOMEM, "%s: out of memory", c.file);
        goto fail;
    }
    c.scene = sc;
    snprintf(sc->source, sizeof sc->source, "%s", c.file);
    sc_scene_defaults(&c);

    have_cfg = 1;
    if (sc_parse_text(c.file, src, len, &cfg, err, NULL) != ANET_OK)
        goto fail;
    c.cfg = &cfg;
    for (int i = 0; i < n_sets; i++) {
        origins[i].text = sets[i] ? sets[i] : "";
        if (apply_every(&c, &cfg, &origins[i], &every) != ANET_OK)
            goto fail;
    }
    if (sc_walk_group(&c, config_root_setting(&cfg), "", "") != ANET_OK)
        goto fail;
    if (sc_cross_checks(&c) != ANET_OK)
        goto fail;
    config_destroy(&cfg);
    free(origins);
    expanded_free(&every);
    return sc;
fail:
    if (have_cfg)
        config_destroy(&cfg);
    free(origins);
    expanded_free(&every);
    anet_scene_free(sc);
    return NULL;
}

void anet_scene_free(anet_scene *scene)
{
    if (scene == NULL)
        return;
    for (int i = 0; i < scene->n_stages && i < ANET_MAX_STAGES; i++)
        free(scene->stages[i].list);
    free(scene);
}
