/* Diagnostics: the wording of the scene layer's messages. Where a setting
 * came from ("FILE:LINE" or "--set 'K=V'"), "LOC: KEY: message", what a key
 * expects and what it got, and the "did you mean" of a near-miss name
 * (Levenshtein distance, among a group's keys first, then anywhere).
 */
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include <libconfig.h>

#include "core/error.h"
#include "scene/schema.h"

/* Levenshtein distance (case-sensitive); large for long strings. */
static int distance(const char *a, const char *b)
{
    enum { L = 64 };
    size_t na = strlen(a), nb = strlen(b);
    int row[L + 1];
    if (na > L || nb > L)
        return 1000;
    for (size_t j = 0; j <= nb; j++)
        row[j] = (int)j;
    for (size_t i = 1; i <= na; i++) {
        int diag = row[0];
        row[0] = (int)i;
        for (size_t j = 1; j <= nb; j++) {
            int up = row[j];
            int best = diag + (a[i - 1] != b[j - 1]);
            if (up + 1 < best)
                best = up + 1;
            if (row[j - 1] + 1 < best)
                best = row[j - 1] + 1;
            row[j] = best;
            diag = up;
        }
    }
    return row[nb];
}

/* Whether a name at distance d from candidate is a near miss of it. */
static int near_miss(int d, const char *candidate)
{
    int n = (int)strlen(candidate);
    return d > 0 && d < n && (d <= 2 || 3 * d <= n);
}

/* The closest of names (n of them, or NULL-terminated when n < 0) to word,
 * if it is a near miss; NULL otherwise. */
const char *sc_closest(const char *word, const char *const *names, int n)
{
    const char *best = NULL;
    int best_d = 1000;
    for (int i = 0; n < 0 ? names[i] != NULL : i < n; i++) {
        int d = distance(word, names[i]);
        if (near_miss(d, names[i]) && d < best_d) {
            best = names[i];
            best_d = d;
        }
    }
    return best;
}

/* " (did you mean 'X'?)" for an unknown name in the group whose schema
 * path is parent and whose user path is where; "" if nothing is close. */
void sc_suggest_key(char *out, size_t n, const char *parent, const char *where, const char *name)
{
    const char *best = NULL;
    int best_d = 1000;
    char path[KEY_MAX];
    out[0] = '\0';
    for (int i = 0; i < sc_n_keys; i++) {
        if (!sc_has_parent(sc_schema[i].path, parent) || sc_schema[i].kind == K_ITEM)
            continue;
        int d = distance(name, sc_leaf(sc_schema[i].path));
        if (near_miss(d, sc_leaf(sc_schema[i].path)) && d < best_d) {
            best = sc_schema[i].path;
            best_d = d;
        }
    }
    if (best != NULL) {
        sc_join(path, sizeof path, where, sc_leaf(best));
    } else {
        /* the right name in the wrong group: exact first, then near misses */
        for (int i = 0; i < sc_n_keys && best == NULL; i++)
            if (!sc_has_parent(sc_schema[i].path, parent) &&
                strcmp(sc_leaf(sc_schema[i].path), name) == 0)
                best = sc_schema[i].path;
        for (int i = 0; i < sc_n_keys; i++) {
            if (best != NULL && best_d == 1000)
                break;
            if (sc_has_parent(sc_schema[i].path, parent) || sc_schema[i].kind == K_ITEM)
                continue;
            /* stricter than among siblings: a typo, not a different word */
            int d = distance(name, sc_leaf(sc_schema[i].path));
            if (near_miss(d, sc_leaf(sc_schema[i].path)) &&
                (d == 1 || 3 * d <= (int)strlen(sc_leaf(sc_schema[i].path))) && d < best_d) {
                best = sc_schema[i].path;
                best_d = d;
            }
        }
        if (best == NULL)
            return;
        sc_concrete(path, sizeof path, best, "0");
    }
    snprintf(out, n, " (did you mean '%s'?)", path);
}

/* "a, b, c": the keys allowed in the group whose schema path is parent. */
void sc_list_keys(char *out, size_t n, const char *parent)
{
    out[0] = '\0';
    for (int i = 0; i < sc_n_keys; i++) {
        if (!sc_has_parent(sc_schema[i].path, parent) || sc_schema[i].kind == K_ITEM)
            continue;
        if (out[0] != '\0')
            sc_cat(out, n, ", ");
        sc_cat(out, n, sc_leaf(sc_schema[i].path));
    }
}

/* '"a", "b", "c"' */
void sc_list_choices(char *out, size_t n, const char *const *names, const char *sep)
{
    out[0] = '\0';
    for (int i = 0; names[i] != NULL; i++) {
        if (i > 0)
            sc_cat(out, n, sep);
        sc_cat(out, n, "\"");
        sc_cat(out, n, names[i]);
        sc_cat(out, n, "\"");
    }
}

/* Keeps a message on one line. */
static void one_line(char *s)
{
    for (; *s != '\0'; s++)
        if (*s == '\n' || *s == '\r' || *s == '\t')
            *s = ' ';
}

/* "FILE:LINE" or "--set 'K=V'" for a setting (s may be NULL). */
void sc_where(const ctx *c, const config_setting_t *s, char *out, size_t n)
{
    const origin *o = s ? config_setting_get_hook(s) : NULL;
    if (o != NULL)
        snprintf(out, n, "--set '%s'", o->text);
    else if (s != NULL && config_setting_source_line(s) > 0)
        snprintf(out, n, "%s:%u", c->file, (unsigned)config_setting_source_line(s));
    else
        snprintf(out, n, "%s", c->file);
}

int sc_report(anet_error *err, int status, const char *fmt, ...)
{
    char msg[MSG_MAX];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    one_line(msg);
    return anet_error_set(err, status, "%s", msg);
}

/* "LOC: KEY: message" about setting s. */
int sc_bad(const ctx *c, const config_setting_t *s, const char *keypath, const char *fmt, ...)
{
    char loc[ANET_PATH_MAX + 64], msg[MSG_MAX];
    va_list ap;
    sc_where(c, s, loc, sizeof loc);
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    return sc_report(c->err, ANET_EINPUT, "%s: %s: %s", loc, keypath, msg);
}

const char *sc_type_name(const config_setting_t *s)
{
    switch (config_setting_type(s)) {
    case CONFIG_TYPE_INT:
    case CONFIG_TYPE_INT64:
        return "an integer";
    case CONFIG_TYPE_FLOAT:
        return "a float";
    case CONFIG_TYPE_STRING:
        return "a string";
    case CONFIG_TYPE_BOOL:
        return "a boolean";
    case CONFIG_TYPE_GROUP:
        return "a group";
    case CONFIG_TYPE_ARRAY:
        return "an array";
    case CONFIG_TYPE_LIST:
        return "a list";
    default:
        return "nothing";
    }
}

/* " (VALUE)" for a scalar setting, "" for an aggregate. */
void sc_show_value(char *out, size_t n, const config_setting_t *s)
{
    char v[96];
    switch (config_setting_type(s)) {
    case CONFIG_TYPE_INT:
    case CONFIG_TYPE_INT64:
        snprintf(out, n, " (%lld)", config_setting_get_int64(s));
        return;
    case CONFIG_TYPE_FLOAT:
        sc_fmt_num(v, sizeof v, config_setting_get_float(s), 1);
        snprintf(out, n, " (%s)", v);
        return;
    case CONFIG_TYPE_STRING:
        sc_quote(v, sizeof v, config_setting_get_string(s));
        snprintf(out, n, " (%s)", v);
        return;
    case CONFIG_TYPE_BOOL:
        snprintf(out, n, " (%s)", config_setting_get_bool(s) ? "true" : "false");
        return;
    default:
        out[0] = '\0';
    }
}

const char *sc_expected(key_kind kind)
{
    switch (kind) {
    case K_INT:
    case K_SEED:
        return "an integer";
    case K_FLOAT:
        return "a number";
    case K_BOOL:
        return "true or false";
    case K_STRING:
    case K_FILE:
    case K_ENUM:
    case K_CHOICE:
        return "a string";
    case K_GROUP:
    case K_OUTPUT:
    case K_ITEM:
        return "a group { ... }";
    case K_LIST:
        return "a list of groups ( { ... }, ... )";
    case K_FORCE:
        return "a number, a list of numbers or a group { from = ...; to = ...; step = ...; }";
    case K_TIMES:
        return "a list of times and \"end\"";
    case K_TIME:
    case K_AUTO:
    case K_AUTO_INT:
        return sc_word_of(kind)->what;
    }
    return "a value";
}

int sc_bad_type(const ctx *c, const config_setting_t *s, const char *keypath, key_kind kind)
{
    char v[128];
    sc_show_value(v, sizeof v, s);
    return sc_bad(c, s, keypath, "expected %s, got %s%s", sc_expected(kind), sc_type_name(s), v);
}

/* The setting to blame when a check that spans two keys fails: `main`, the
 * key the message is about, unless only `other` came from a --set (or main
 * is not in the tree). */
const config_setting_t *sc_blame_of(const config_setting_t *main, const config_setting_t *other)
{
    if (other != NULL && config_setting_get_hook(other) != NULL &&
        (main == NULL || config_setting_get_hook(main) == NULL))
        return other;
    return main != NULL ? main : other;
}

/* "protocol and outputs.snapshot": the lists, which take an index [N]. */
void sc_list_names(char *out, size_t n)
{
    int total = 0, k = 0;
    for (int i = 0; i < sc_n_keys; i++)
        total += sc_schema[i].kind == K_LIST;
    out[0] = '\0';
    for (int i = 0; i < sc_n_keys; i++) {
        if (sc_schema[i].kind != K_LIST)
            continue;
        if (k > 0)
            sc_cat(out, n, k + 1 == total ? " and " : ", ");
        sc_cat(out, n, sc_schema[i].path);
        k++;
    }
}
