/* --set KEY=VALUE: the key resolved against the schema (a path of names
 * and list indices), the value parsed as scene-file syntax (or a bare word
 * for string keys), and grafted into the parsed tree before validation,
 * marked with its origin so that messages about it name the --set.
 */
#include <ctype.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <libconfig.h>

#include "scene/scene.h"
#include "scene/schema.h"

#define MAX_COMPONENTS 16 /* components of a --set key */

/* Deep copy of src as a new child of parent (named name for groups). */
static config_setting_t *copy_setting(config_setting_t *parent, const char *name,
                                      const config_setting_t *src)
{
    int type = config_setting_type(src);
    config_setting_t *d = config_setting_add(parent, name, type);
    if (d == NULL)
        return NULL;
    switch (type) {
    case CONFIG_TYPE_INT:
        config_setting_set_int(d, config_setting_get_int(src));
        break;
    case CONFIG_TYPE_INT64:
        config_setting_set_int64(d, config_setting_get_int64(src));
        break;
    case CONFIG_TYPE_FLOAT:
        config_setting_set_float(d, config_setting_get_float(src));
        break;
    case CONFIG_TYPE_BOOL:
        config_setting_set_bool(d, config_setting_get_bool(src));
        break;
    case CONFIG_TYPE_STRING:
        config_setting_set_string(d, config_setting_get_string(src));
        break;
    default:
        for (int i = 0; i < config_setting_length(src); i++) {
            const config_setting_t *e = config_setting_get_elem(src, (unsigned)i);
            if (copy_setting(d, type == CONFIG_TYPE_GROUP ? config_setting_name(e) : NULL, e) ==
                NULL)
                return NULL;
        }
    }
    return d;
}

/* Marks s and everything below it as coming from a --set. */
static void mark(config_setting_t *s, origin *o)
{
    config_setting_set_hook(s, o);
    if (config_setting_is_aggregate(s))
        for (int i = 0; i < config_setting_length(s); i++)
            mark(config_setting_get_elem(s, (unsigned)i), o);
}

typedef struct {
    char name[64]; /* "" for an index */
    long index;
} component;

static int is_string_kind(key_kind k)
{
    return k == K_STRING || k == K_FILE || k == K_ENUM || k == K_CHOICE;
}

static int set_fail(ctx *c, const origin *o, const char *kpath, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));

static int set_fail(ctx *c, const origin *o, const char *kpath, const char *fmt, ...)
{
    char msg[MSG_MAX];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    if (kpath != NULL)
        return sc_report(c->err, ANET_EINPUT, "--set '%s': %s: %s", o->text, kpath, msg);
    return sc_report(c->err, ANET_EINPUT, "--set '%s': %s", o->text, msg);
}

/* Splits "a.b.[2].c" (also "b[2]") into components. */
static int split_key(const char *key, size_t len, component *comp, int *n)
{
    size_t i = 0;
    *n = 0;
    while (i < len) {
        if (*n == MAX_COMPONENTS)
            return -1;
        component *cp = &comp[*n];
        cp->name[0] = '\0';
        cp->index = -1;
        if (key[i] == '[') {
            size_t j = i + 1;
            long v = 0;
            if (j >= len || !isdigit((unsigned char)key[j]))
                return -1;
            for (; j < len && isdigit((unsigned char)key[j]); j++) {
                v = v * 10 + (key[j] - '0');
                if (v > 1000000)
                    return -1;
            }
            if (j >= len || key[j] != ']')
                return -1;
            cp->index = v;
            i = j + 1;
        } else {
            size_t j = i;
            while (j < len && key[j] != '.' && key[j] != '[')
                j++;
            if (j == i || j - i >= sizeof cp->name)
                return -1;
            memcpy(cp->name, key + i, j - i);
            cp->name[j - i] = '\0';
            i = j;
        }
        (*n)++;
        if (i < len && key[i] == '.') {
            i++;
            if (i == len)
                return -1;
        } else if (i < len && key[i] != '[') {
            return -1;
        }
    }
    return *n > 0 ? 0 : -1;
}

/* Whether s is one word (letters, digits, '-', '_'), spaces around it. */
static int is_bare_word(const char *s)
{
    while (isspace((unsigned char)*s))
        s++;
    const char *w = s;
    while (isalnum((unsigned char)*s) || *s == '-' || *s == '_')
        s++;
    const char *e = s;
    while (isspace((unsigned char)*s))
        s++;
    return e > w && *s == '\0';
}

/* The --set VALUE as a setting "value" of tmp; literal strings for string
 * keys that do not parse as one. tmp is initialised in every case: the
 * caller destroys it. */
static int parse_value(ctx *c, const origin *o, const char *kpath, const key *k, const char *value,
                       config_t *tmp, config_setting_t **out)
{
    buf doc = {0};
    anet_error perr;
    anet_error_reset(&perr);
    sc_buf_str(&doc, "value = ");
    sc_buf_str(&doc, value);
    sc_buf_str(&doc, "\n;");
    if (doc.oom) {
        free(doc.p);
        config_init(tmp); /* the caller destroys it in every case */
        return sc_report(c->err, ANET_ENOMEM, "--set '%s': out of memory", o->text);
    }
    int rc = sc_parse_text("--set", doc.p, doc.n, tmp, &perr, o->text);
    free(doc.p);
    config_setting_t *root = config_root_setting(tmp);
    config_setting_t *v = NULL;
    if (rc == ANET_OK && config_setting_length(root) == 1)
        v = config_setting_get_member(root, "value");
    if (rc == ANET_ENOMEM)
        return sc_report(c->err, rc, "%s", perr.text);
    if (rc == ANET_EINPUT && perr.text[0] != '\0' && !is_string_kind(k->kind))
        return sc_report(c->err, rc, "%s", perr.text);
    char why[400] = "", hint[200] = "";
    if (v == NULL && rc == ANET_EINPUT && config_error_text(tmp) != NULL) {
        sc_syntax_hint(config_error_text(tmp), "", 0, hint, sizeof hint);
        snprintf(why, sizeof why, "%s%s; ", config_error_text(tmp), hint);
    }
    /* a bare word where a string is expected, or for a word kind ("end", "auto") */
    if ((is_string_kind(k->kind) && (v == NULL || config_setting_type(v) != CONFIG_TYPE_STRING)) ||
        (sc_is_word_kind(k->kind) && v == NULL && rc == ANET_EINPUT && perr.text[0] == '\0' &&
         is_bare_word(value))) {
        config_destroy(tmp);
        config_init(tmp);
        v = config_setting_add(config_root_setting(tmp), "value", CONFIG_TYPE_STRING);
        if (v == NULL || config_setting_set_string(v, value) != CONFIG_TRUE)
            return sc_report(c->err, ANET_ENOMEM, "--set '%s': out of memory", o->text);
    }
    if (v == NULL) {
        char q[96];
        sc_quote(q, sizeof q, value);
        return set_fail(c, o, kpath, "cannot read the value %s (%sexpected %s)", q, why,
                        sc_expected(k->kind));
    }
    *out = v;
    return ANET_OK;
}

/* Whether a setting of the tree can hold the children of schema kind. */
static int holds(const config_setting_t *s, key_kind kind)
{
    if (kind == K_LIST)
        return config_setting_type(s) == CONFIG_TYPE_LIST;
    return config_setting_type(s) == CONFIG_TYPE_GROUP;
}

/* A --set key resolved against the schema: its components, and for each
 * its schema key and its path as the user writes it ("protocol.[0]"). */
typedef struct {
    component comp[MAX_COMPONENTS];
    const key *ks[MAX_COMPONENTS];
    char kpaths[MAX_COMPONENTS][KEY_MAX];
    int n;
} set_key;

int anet_scene_set_key(const char *item, const char **key, size_t *len)
{
    const char *eq = strchr(item, '=');
    if (eq == NULL)
        return ANET_EINPUT;
    const char *kb = item, *ke = eq;
    while (kb < ke && isspace((unsigned char)*kb))
        kb++;
    while (ke > kb && isspace((unsigned char)ke[-1]))
        ke--;
    *key = kb;
    *len = (size_t)(ke - kb);
    return kb == ke ? ANET_EINPUT : ANET_OK;
}

/* The key of the --set item o into sk. */
static int resolve_key(ctx *c, const origin *o, set_key *sk)
{
    char spath[KEY_MAX] = "";
    const char *kb;
    size_t len;
    if (anet_scene_set_key(o->text, &kb, &len) != ANET_OK)
        return set_fail(c, o, NULL, "expected KEY=VALUE");
    if (split_key(kb, len, sk->comp, &sk->n) != 0)
        return set_fail(c, o, NULL,
                        "expected KEY=VALUE with KEY a dotted path such as activity.force or "
                        "protocol.[0].time");

    for (int i = 0; i < sk->n; i++) {
        const component *cp = &sk->comp[i];
        const char *parent_k = i > 0 ? sk->kpaths[i - 1] : "";
        char idx[24];
        const key *up = i > 0 ? sk->ks[i - 1] : NULL;
        if (cp->index >= 0) {
            snprintf(idx, sizeof idx, "[%ld]", cp->index);
            sc_join(sk->kpaths[i], KEY_MAX, parent_k, idx);
            if (up == NULL || up->kind != K_LIST) {
                char names[256];
                sc_list_names(names, sizeof names);
                return set_fail(c, o, sk->kpaths[i], "an index [N] applies only to %s", names);
            }
            sc_cat(spath, sizeof spath, ".[]");
            sk->ks[i] = sc_find_key(spath);
            continue;
        }
        sc_join(sk->kpaths[i], KEY_MAX, parent_k, cp->name);
        char sp[KEY_MAX];
        sc_join(sp, sizeof sp, spath, cp->name);
        sk->ks[i] = sc_find_key(sp);
        if (up != NULL && up->kind != K_GROUP && up->kind != K_OUTPUT && up->kind != K_ITEM &&
            up->kind != K_FORCE && up->kind != K_LIST)
            return set_fail(c, o, sk->kpaths[i], "unknown key (%s is a value, not a group)",
                            parent_k);
        if (sk->ks[i] == NULL || sk->ks[i]->kind == K_ITEM) {
            char dym[KEY_MAX + 32];
            sc_suggest_key(dym, sizeof dym, spath, parent_k, cp->name);
            return set_fail(c, o, sk->kpaths[i], "unknown key%s", dym);
        }
        snprintf(spath, sizeof spath, "%s", sp);
    }
    return ANET_OK;
}

/* Grafts value into the tree cfg at the key sk: walks the tree, creating
 * the groups and lists that are missing, and replaces (or appends) the
 * setting at its end; what it adds is marked with o. */
static int graft(ctx *c, config_t *cfg, origin *o, const set_key *sk, config_setting_t *value)
{
    config_setting_t *cur = config_root_setting(cfg);
    for (int i = 0; i < sk->n; i++) {
        const component *cp = &sk->comp[i];
        int last = i == sk->n - 1;
        config_setting_t *next;
        if (cp->index >= 0) {
            long len = config_setting_length(cur);
            const list_desc *l = &sc_lists[sk->ks[i - 1]->items];
            if (cp->index > len)
                return set_fail(c, o, sk->kpaths[i],
                                "index out of range: %s has %ld %s%s (use [%ld] to append one)",
                                l->what, len, l->noun, len == 1 ? "" : "s", len);
            if (cp->index == len) {
                next = last ? copy_setting(cur, NULL, value)
                            : config_setting_add(cur, NULL, CONFIG_TYPE_GROUP);
                if (next == NULL)
                    goto oom;
                mark(next, o);
            } else {
                next = config_setting_get_elem(cur, (unsigned)cp->index);
                if (last && config_setting_type(next) == CONFIG_TYPE_GROUP) {
                    /* replaced in place: the item keeps its position */
                    while (config_setting_length(next) > 0)
                        config_setting_remove_elem(next, 0);
                    for (int j = 0; j < config_setting_length(value); j++) {
                        const config_setting_t *e = config_setting_get_elem(value, (unsigned)j);
                        if (copy_setting(next, config_setting_name(e), e) == NULL)
                            goto oom;
                    }
                    mark(next, o);
                }
            }
        } else if (last) {
            if (config_setting_get_member(cur, cp->name) != NULL)
                config_setting_remove(cur, cp->name);
            next = copy_setting(cur, cp->name, value);
            if (next == NULL)
                goto oom;
            mark(next, o);
        } else {
            next = config_setting_get_member(cur, cp->name);
            if (next == NULL) {
                int type = sk->ks[i]->kind == K_LIST ? CONFIG_TYPE_LIST : CONFIG_TYPE_GROUP;
                next = config_setting_add(cur, cp->name, type);
                if (next == NULL)
                    goto oom;
                /* a list starts as its default (the protocol: one stage), so that
                 * protocol.[0].x works without one */
                for (int j = 0;
                     type == CONFIG_TYPE_LIST && j < sc_lists[sk->ks[i]->items].n_default; j++)
                    if (config_setting_add(next, NULL, CONFIG_TYPE_GROUP) == NULL)
                        goto oom;
                mark(next, o);
            }
        }
        if (!last && !holds(next, sk->ks[i]->kind)) {
            char loc[ANET_PATH_MAX + 64];
            sc_where(c, next, loc, sizeof loc);
            return set_fail(c, o, sk->kpaths[i],
                            "cannot set a key inside it: it is %s at %s; set it as a whole",
                            sc_type_name(next), loc);
        }
        cur = next;
    }
    return ANET_OK;
oom:
    return sc_report(c->err, ANET_ENOMEM, "--set '%s': out of memory", o->text);
}

int sc_apply_set(ctx *c, config_t *cfg, origin *o)
{
    set_key sk;
    int rc = resolve_key(c, o, &sk);
    const char *eq = strchr(o->text, '=');
    if (rc != ANET_OK)
        return rc;
    const key *target = sk.ks[sk.n - 1];
    const char *kpath = sk.kpaths[sk.n - 1];

    config_t tmp;
    config_setting_t *value = NULL;
    rc = parse_value(c, o, kpath, target, eq + 1, &tmp, &value);
    if (rc == ANET_OK && target->kind == K_ITEM &&
        config_setting_type(value) != CONFIG_TYPE_GROUP) {
        char v[128];
        sc_show_value(v, sizeof v, value);
        rc = set_fail(c, o, kpath, "expected %s, got %s%s", sc_expected(K_ITEM),
                      sc_type_name(value), v);
    } else if (rc == ANET_OK) {
        rc = graft(c, cfg, o, &sk, value);
    }
    config_destroy(&tmp);
    return rc;
}
