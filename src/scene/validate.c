/* Validation: the parsed tree into the struct, key by key. Each setting is
 * looked up in the schema (unknown keys get a "did you mean"), checked for
 * its type and range and stored in its field; every key starts at its
 * default, and each list item at its own defaults.
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <libconfig.h>

#include "scene/scene.h"
#include "scene/schema.h"

#define SWEEP_MAX 1000000 /* force values one sweep may expand to */

/* Base of a key's field. */
static void *base_of(ctx *c, const key *k)
{
    return k->in != IN_SCENE ? c->item : (void *)c->scene;
}

static int get_number(ctx *c, const config_setting_t *s, const char *kpath, double *v)
{
    switch (config_setting_type(s)) {
    case CONFIG_TYPE_INT:
    case CONFIG_TYPE_INT64:
        *v = (double)config_setting_get_int64(s);
        return ANET_OK;
    case CONFIG_TYPE_FLOAT:
        *v = config_setting_get_float(s);
        if (!isfinite(*v))
            return sc_bad(c, s, kpath, "the number is too large (not finite)");
        return ANET_OK;
    default:
        return sc_bad_type(c, s, kpath, K_FLOAT);
    }
}

static int check_range(ctx *c, const config_setting_t *s, const char *kpath, const key *k, double v)
{
    char r[96], t[48];
    if (sc_in_range(k, v))
        return ANET_OK;
    sc_range_text(r, sizeof r, k);
    if (k->kind == K_INT || k->kind == K_SEED)
        snprintf(t, sizeof t, "%lld", (long long)v);
    else
        sc_fmt_num(t, sizeof t, v, 0);
    return sc_bad(c, s, kpath, "%s is out of range: must be %s", t, r);
}

static int read_integer(ctx *c, const config_setting_t *s, const char *kpath, const key *k)
{
    long long v;
    char r[96];
    switch (config_setting_type(s)) {
    case CONFIG_TYPE_INT:
    case CONFIG_TYPE_INT64:
        v = config_setting_get_int64(s);
        break;
    case CONFIG_TYPE_FLOAT: {
        double d = config_setting_get_float(s);
        if (d == floor(d) && fabs(d) >= 9223372036854775807.0) {
            char t[48];
            sc_range_text(r, sizeof r, k);
            sc_fmt_num(t, sizeof t, d, 0);
            return sc_bad(c, s, kpath, "%s is out of range: must be %s and below 2^63", t, r);
        }
        return sc_bad_type(c, s, kpath, k->kind);
    }
    default:
        return sc_bad_type(c, s, kpath, k->kind);
    }
    if (!sc_in_range(k, (double)v)) {
        sc_range_text(r, sizeof r, k);
        return sc_bad(c, s, kpath, "%lld is out of range: must be %s", v, r);
    }
    if (k->kind == K_INT)
        *(int *)sc_field(base_of(c, k), k) = (int)v;
    else
        *(uint64_t *)sc_field(base_of(c, k), k) = (uint64_t)v;
    return ANET_OK;
}

static int read_string(ctx *c, const config_setting_t *s, const char *kpath, const key *k)
{
    char q[96], allowed[512];
    if (config_setting_type(s) != CONFIG_TYPE_STRING)
        return sc_bad_type(c, s, kpath, k->kind);
    const char *v = config_setting_get_string(s);
    size_t n = strlen(v);
    sc_quote(q, sizeof q, v);
    switch (k->kind) {
    case K_FILE:
        if (n == 0)
            return sc_bad(c, s, kpath, "the file name is empty");
        if (strpbrk(v, "\n\r") != NULL)
            return sc_bad(c, s, kpath, "the file name %s contains a newline", q);
        /* fall through */
    case K_STRING: {
        if (n >= k->size)
            return sc_bad(c, s, kpath, "is too long (%zu characters; at most %zu)", n, k->size - 1);
        char why[256];
        if (k->check != NULL && k->check(v, why, sizeof why) != 0)
            return sc_bad(c, s, kpath, "%s", why);
        memcpy(sc_field(base_of(c, k), k), v, n + 1);
        return ANET_OK;
    }
    case K_ENUM:
    case K_CHOICE: {
        const char *const *choices = k->choices;
        for (int i = 0; choices[i] != NULL; i++) {
            if (strcmp(choices[i], v) != 0)
                continue;
            if (k->kind == K_ENUM)
                *(int *)sc_field(base_of(c, k), k) = i;
            else if (n < k->size)
                memcpy(sc_field(base_of(c, k), k), v, n + 1);
            else
                break;
            return ANET_OK;
        }
        sc_list_choices(allowed, sizeof allowed, choices, ", ");
        for (int i = 0; k->later != NULL && k->later[i] != NULL; i++)
            if (strcmp(k->later[i], v) == 0)
                return sc_bad(c, s, kpath, "%s is not available yet: only %s", q, allowed);
        const char *near = sc_closest(v, choices, -1);
        char dym[96] = "";
        if (near != NULL)
            snprintf(dym, sizeof dym, " (did you mean '%s'?)", near);
        return sc_bad(c, s, kpath, "unknown %s %s: must be one of %s%s", sc_leaf(k->path), q,
                      allowed, dym);
    }
    default:
        return sc_bad_type(c, s, kpath, k->kind);
    }
}

static int read_float(ctx *c, const config_setting_t *s, const char *kpath, const key *k)
{
    double v = 0;
    int rc = get_number(c, s, kpath, &v);
    if (rc != ANET_OK)
        return rc;
    rc = check_range(c, s, kpath, k, v);
    if (rc != ANET_OK)
        return rc;
    *(double *)sc_field(base_of(c, k), k) = v;
    return ANET_OK;
}

static int read_force(ctx *c, const config_setting_t *s, const char *kpath, const key *k)
{
    anet_scene_stage *st = c->item;
    int type = config_setting_type(s);
    char ip[KEY_MAX], idx[16];
    if (config_setting_is_number(s)) {
        int rc = get_number(c, s, kpath, &st->value);
        if (rc == ANET_OK)
            st->kind = ANET_FORCE_VALUE;
        return rc;
    }
    if (type == CONFIG_TYPE_ARRAY || type == CONFIG_TYPE_LIST) {
        int n = config_setting_length(s);
        if (n == 0)
            return sc_bad(c, s, kpath, "the list of forces is empty");
        st->list = malloc((size_t)n * sizeof *st->list);
        if (st->list == NULL)
            return sc_report(c->err, ANET_ENOMEM, "%s: out of memory", c->file);
        st->kind = ANET_FORCE_LIST;
        st->n_list = 0;
        for (int i = 0; i < n; i++) {
            const config_setting_t *e = config_setting_get_elem(s, (unsigned)i);
            snprintf(idx, sizeof idx, "[%d]", i);
            sc_join(ip, sizeof ip, kpath, idx);
            if (!config_setting_is_number(e))
                return sc_bad(c, e, ip, "expected a number, got %s", sc_type_name(e));
            int rc = get_number(c, e, ip, &st->list[i]);
            if (rc != ANET_OK)
                return rc;
            st->n_list = i + 1;
        }
        return ANET_OK;
    }
    if (type != CONFIG_TYPE_GROUP)
        return sc_bad_type(c, s, kpath, K_FORCE);
    st->kind = ANET_FORCE_SWEEP;
    for (int i = 0; i < sc_n_keys; i++)
        if (sc_has_parent(sc_schema[i].path, k->path))
            *(double *)sc_field(st, &sc_schema[i]) = NAN;
    int rc = sc_walk_group(c, s, k->path, kpath);
    if (rc != ANET_OK)
        return rc;
    for (int i = 0; i < sc_n_keys; i++)
        if (sc_has_parent(sc_schema[i].path, k->path) && (sc_schema[i].range & R_REQUIRED) &&
            isnan(*(double *)sc_field(st, &sc_schema[i])))
            return sc_bad(c, s, kpath, "missing key '%s' (a sweep needs from, to and step)",
                          sc_leaf(sc_schema[i].path));
    double count = fabs(st->to - st->from) / fabs(st->step);
    if (count >= SWEEP_MAX)
        return sc_bad(c, s, kpath, "the sweep has %.0f values (at most %d)", floor(count) + 2,
                      SWEEP_MAX);
    return ANET_OK;
}

/* One value of a word kind (K_TIME, an item of K_TIMES, K_AUTO) from e: a
 * number in k's range, or the kind's word. */
static int get_word_number(ctx *c, const config_setting_t *e, const char *kpath, const key *k,
                           double *v)
{
    const word_kind *w = sc_word_of(k->kind);
    if (config_setting_type(e) == CONFIG_TYPE_STRING) {
        const char *s = config_setting_get_string(e);
        if (strcmp(s, w->word) != 0) {
            char q[96], dym[96] = "";
            sc_quote(q, sizeof q, s);
            if (sc_closest(s, &w->word, 1) != NULL)
                snprintf(dym, sizeof dym, " (did you mean '%s'?)", w->word);
            return sc_bad(c, e, kpath, "expected %s, got %s%s", w->what, q, dym);
        }
        *v = w->value;
        return ANET_OK;
    }
    if (!config_setting_is_number(e))
        return sc_bad(c, e, kpath, "expected %s, got %s", w->what, sc_type_name(e));
    if (k->kind == K_AUTO_INT && config_setting_type(e) == CONFIG_TYPE_FLOAT)
        return sc_bad_type(c, e, kpath, k->kind);
    int rc = get_number(c, e, kpath, v);
    if (rc != ANET_OK)
        return rc;
    if (!sc_in_range(k, *v)) {
        char t[48], r[96];
        sc_fmt_num(t, sizeof t, *v, 0);
        sc_range_text(r, sizeof r, k);
        return sc_bad(c, e, kpath, "%s is out of range: must be %s or \"%s\"", t, r, w->word);
    }
    return ANET_OK;
}

static int read_word_number(ctx *c, const config_setting_t *s, const char *kpath, const key *k)
{
    double v = 0;
    int rc = get_word_number(c, s, kpath, k, &v);
    if (rc == ANET_OK && k->kind == K_AUTO_INT)
        *(int *)sc_field(base_of(c, k), k) = (int)v;
    else if (rc == ANET_OK)
        *(double *)sc_field(base_of(c, k), k) = v;
    return rc;
}

static int read_bool(ctx *c, const config_setting_t *s, const char *kpath, const key *k)
{
    if (config_setting_type(s) != CONFIG_TYPE_BOOL)
        return sc_bad_type(c, s, kpath, k->kind);
    *(int *)sc_field(base_of(c, k), k) = config_setting_get_bool(s) ? 1 : 0;
    return ANET_OK;
}

static int read_times(ctx *c, const config_setting_t *s, const char *kpath, const key *k)
{
    anet_scene_state *state = sc_field(c->scene, k);
    int type = config_setting_type(s);
    int n = 1, single = 1;
    char ip[KEY_MAX], idx[16];
    if (type == CONFIG_TYPE_ARRAY || type == CONFIG_TYPE_LIST) {
        n = config_setting_length(s);
        single = 0;
    } else if (!config_setting_is_number(s) && type != CONFIG_TYPE_STRING) {
        return sc_bad_type(c, s, kpath, K_TIMES);
    }
    if (n == 0)
        return sc_bad(c, s, kpath, "the list of times is empty (give times or \"end\")");
    if (n > ANET_MAX_STATE_TIMES)
        return sc_bad(c, s, kpath, "too many times (%d; at most %d)", n, ANET_MAX_STATE_TIMES);
    for (int i = 0; i < n; i++) {
        const config_setting_t *e = single ? s : config_setting_get_elem(s, (unsigned)i);
        double v = 0;
        snprintf(idx, sizeof idx, "[%d]", i);
        if (single)
            snprintf(ip, sizeof ip, "%s", kpath);
        else
            sc_join(ip, sizeof ip, kpath, idx);
        int rc = get_word_number(c, e, ip, k, &v);
        if (rc != ANET_OK)
            return rc;
        state->at[i] = v;
    }
    state->n_at = n;
    return ANET_OK;
}

/* The default of key k into its field under base. */
static void set_default(void *base, const key *k)
{
    void *f = sc_field(base, k);
    switch (k->kind) {
    case K_INT:
    case K_AUTO_INT:
        *(int *)f = (int)k->def;
        break;
    case K_SEED:
        *(uint64_t *)f = (uint64_t)k->def;
        break;
    case K_FLOAT:
        /* a time-relative default is filled in when its item is finished */
        *(double *)f = (k->range & R_OF_TIME) ? NAN : k->def;
        break;
    case K_TIME:
    case K_AUTO:
        *(double *)f = k->def;
        break;
    case K_BOOL:
        *(int *)f = k->def != 0;
        break;
    case K_STRING:
    case K_FILE:
    case K_CHOICE:
        snprintf(f, k->size, "%s", k->sdef ? k->sdef : "");
        break;
    case K_ENUM:
        for (int j = 0; k->choices[j] != NULL; j++)
            if (strcmp(k->choices[j], k->sdef) == 0)
                *(int *)f = j;
        break;
    case K_OUTPUT:
        *(int *)f = 0;
        break;
    case K_FORCE:
        *(anet_force_kind *)f = ANET_FORCE_DEFAULT;
        break;
    case K_TIMES: {
        anet_scene_state *state = f;
        state->n_at = 1;
        state->at[0] = -1.0;
        break;
    }
    default:
        break;
    }
}

/* The defaults of every key that lives in `in` (IN_SCENE, IN_STAGE, ...). */
static void set_defaults(void *base, int in)
{
    for (int i = 0; i < sc_n_keys; i++)
        if (sc_schema[i].in == in && sc_schema[i].kind != K_GROUP && sc_schema[i].kind != K_LIST &&
            sc_schema[i].kind != K_ITEM)
            set_default(base, &sc_schema[i]);
}

/* After a stage is read: time-relative defaults and bounds. */
int sc_stage_finish(ctx *c, const config_setting_t *item, const char *kpath)
{
    anet_scene_stage *st = c->item;
    for (int i = 0; i < sc_n_keys; i++) {
        const key *k = &sc_schema[i];
        if (k->in != IN_STAGE || !(k->range & R_OF_TIME))
            continue;
        double *v = sc_field(st, k);
        if (isnan(*v)) {
            *v = k->def * st->time;
            continue;
        }
        if (*v <= st->time)
            continue;
        const config_setting_t *sv =
            item ? config_setting_get_member(item, sc_leaf(k->path)) : NULL;
        const config_setting_t *stime = item ? config_setting_get_member(item, "time") : NULL;
        const config_setting_t *blame = sc_blame_of(sv, stime);
        char kp[KEY_MAX], t[48], tt[48], r[96];
        sc_join(kp, sizeof kp, kpath, sc_leaf(k->path));
        sc_fmt_num(t, sizeof t, *v, 0);
        sc_fmt_num(tt, sizeof tt, st->time, 0);
        sc_range_text(r, sizeof r, k);
        return sc_bad(c, blame, kp, "%s is out of range: must be %s (time = %s)", t, r, tt);
    }
    return ANET_OK;
}

/* Item i of list l, cleared to its defaults; becomes the current item. */
static void *item_defaults(ctx *c, const list_desc *l, int i)
{
    c->item = sc_list_item(c->scene, l, i);
    memset(c->item, 0, l->item_size);
    set_defaults(c->item, (int)(l - sc_lists));
    return c->item;
}

/* The item keys without a default (R_REQUIRED) must be in the item group e,
 * whose schema path is spath and user path kpath. */
static int check_required(ctx *c, const config_setting_t *e, const char *spath, const char *kpath)
{
    for (int i = 0; i < sc_n_keys; i++)
        if (sc_has_parent(sc_schema[i].path, spath) && (sc_schema[i].range & R_REQUIRED) &&
            config_setting_get_member(e, sc_leaf(sc_schema[i].path)) == NULL)
            return sc_bad(c, e, kpath, "missing key '%s' (it has no default)",
                          sc_leaf(sc_schema[i].path));
    return ANET_OK;
}

static int read_list(ctx *c, const config_setting_t *s, const char *kpath, const key *k)
{
    const list_desc *l = &sc_lists[k->items];
    int type = config_setting_type(s);
    char ip[KEY_MAX], idx[16], item_path[KEY_MAX];
    if (type != CONFIG_TYPE_LIST && !(type == CONFIG_TYPE_ARRAY && config_setting_length(s) == 0))
        return sc_bad_type(c, s, kpath, K_LIST);
    int n = config_setting_length(s);
    if (n < l->min)
        return sc_bad(c, s, kpath, "%s", l->too_few);
    if (n > l->max)
        return sc_bad(c, s, kpath, "too many %ss (%d; at most %d)", l->noun, n, l->max);
    sc_join(item_path, sizeof item_path, k->path, "[]");
    int *count = sc_list_count(c->scene, l);
    *count = 0;
    for (int i = 0; i < n; i++) {
        const config_setting_t *e = config_setting_get_elem(s, (unsigned)i);
        snprintf(idx, sizeof idx, "[%d]", i);
        sc_join(ip, sizeof ip, kpath, idx);
        void *item = item_defaults(c, l, i);
        *count = i + 1;
        if (config_setting_type(e) != CONFIG_TYPE_GROUP)
            return sc_bad_type(c, e, ip, K_ITEM);
        *(int *)((char *)item + l->line_off) =
            config_setting_get_hook(e) ? 0 : (int)config_setting_source_line(e);
        int rc = sc_walk_group(c, e, item_path, ip);
        if (rc == ANET_OK)
            rc = check_required(c, e, item_path, ip);
        if (rc == ANET_OK && l->finish != NULL)
            rc = l->finish(c, e, ip);
        if (rc != ANET_OK)
            return rc;
    }
    c->item = NULL;
    return ANET_OK;
}

static int read_setting(ctx *c, const config_setting_t *s, const char *kpath, const key *k)
{
    switch (k->kind) {
    case K_GROUP:
    case K_OUTPUT:
    case K_ITEM:
        if (config_setting_type(s) != CONFIG_TYPE_GROUP)
            return sc_bad_type(c, s, kpath, k->kind);
        if (k->kind == K_OUTPUT)
            *(int *)sc_field(c->scene, k) = 1;
        return sc_walk_group(c, s, k->path, kpath);
    case K_LIST:
        return read_list(c, s, kpath, k);
    case K_INT:
    case K_SEED:
        return read_integer(c, s, kpath, k);
    case K_FLOAT:
        return read_float(c, s, kpath, k);
    case K_BOOL:
        return read_bool(c, s, kpath, k);
    case K_STRING:
    case K_FILE:
    case K_ENUM:
    case K_CHOICE:
        return read_string(c, s, kpath, k);
    case K_FORCE:
        return read_force(c, s, kpath, k);
    case K_TIMES:
        return read_times(c, s, kpath, k);
    case K_TIME:
    case K_AUTO:
    case K_AUTO_INT:
        return read_word_number(c, s, kpath, k);
    }
    return ANET_OK;
}

/* Reads every setting of group g, whose schema path is spath ("" for the
 * top level) and user path kpath. */
int sc_walk_group(ctx *c, const config_setting_t *g, const char *spath, const char *kpath)
{
    int n = config_setting_length(g);
    for (int i = 0; i < n; i++) {
        const config_setting_t *s = config_setting_get_elem(g, (unsigned)i);
        const char *name = config_setting_name(s);
        char sp[KEY_MAX], kp[KEY_MAX];
        sc_join(sp, sizeof sp, spath, name);
        sc_join(kp, sizeof kp, kpath, name);
        const key *k = sc_find_key(sp);
        if (k == NULL || k->kind == K_ITEM) {
            char dym[KEY_MAX + 32], keys[512];
            sc_suggest_key(dym, sizeof dym, spath, kpath, name);
            if (dym[0] != '\0')
                return sc_bad(c, s, kp, "unknown key%s", dym);
            sc_list_keys(keys, sizeof keys, spath);
            return sc_bad(c, s, kp, "unknown key (known keys here: %s)", keys);
        }
        int rc = read_setting(c, s, kp, k);
        if (rc != ANET_OK)
            return rc;
    }
    return ANET_OK;
}

/* Every default of the scene; each list with its default items. */
void sc_scene_defaults(ctx *c)
{
    set_defaults(c->scene, IN_SCENE);
    for (int i = 0; i < sc_n_keys; i++) {
        if (sc_schema[i].kind != K_LIST)
            continue;
        const list_desc *l = &sc_lists[sc_schema[i].items];
        char ip[KEY_MAX];
        *sc_list_count(c->scene, l) = l->n_default;
        for (int j = 0; j < l->n_default; j++) {
            snprintf(ip, sizeof ip, "%s.[%d]", sc_schema[i].path, j);
            item_defaults(c, l, j);
            if (l->finish != NULL)
                l->finish(c, NULL, ip); /* no setting: cannot fail */
        }
        c->item = NULL;
    }
}
