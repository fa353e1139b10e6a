/* The Markdown key reference (anet_scene_reference), the source of
 * docs/scenes.md's key tables: one section per group, output and list of
 * the schema, one row per key with its type, default, allowed values, unit
 * and meaning.
 */
#include <stdio.h>
#include <string.h>

#include "scene/scene.h"
#include "scene/schema.h"

static int is_section(const key *k)
{
    return k == NULL || k->kind == K_GROUP || k->kind == K_OUTPUT || k->kind == K_LIST;
}

/* The section (schema path, "" for the top level) a key is listed in. */
static void section_of(const char *path, char *out, size_t n)
{
    snprintf(out, n, "%s", path);
    for (;;) {
        char *dot = strrchr(out, '.');
        if (dot == NULL) {
            out[0] = '\0';
            return;
        }
        *dot = '\0';
        const key *k = sc_find_key(out);
        if (is_section(k))
            return;
    }
}

static const char *type_text(key_kind kind)
{
    switch (kind) {
    case K_INT:
        return "integer";
    case K_SEED:
        return "integer (64-bit)";
    case K_FLOAT:
        return "number";
    case K_BOOL:
        return "boolean";
    case K_STRING:
    case K_FILE:
    case K_ENUM:
    case K_CHOICE:
        return "string";
    case K_FORCE:
        return "number, list or group";
    case K_TIMES:
        return "list";
    case K_TIME:
    case K_AUTO:
        return "number or string";
    case K_AUTO_INT:
        return "integer or string";
    case K_GROUP:
        return "group";
    case K_OUTPUT:
        return "group (optional)";
    case K_LIST:
        return "list of groups";
    case K_ITEM:
        return "group";
    }
    return "";
}

/* The "default" cell of key k. */
static void default_cell(char *def, size_t n, const key *k)
{
    char t[64];
    if (k->shown != NULL) {
        snprintf(def, n, "%s", k->shown);
        return;
    }
    switch (k->kind) {
    case K_INT:
    case K_SEED:
        snprintf(def, n, "`%lld`", (long long)k->def);
        break;
    case K_FLOAT:
        sc_fmt_num(t, sizeof t, k->def, 1);
        snprintf(def, n, "`%s`", t);
        break;
    case K_BOOL:
        snprintf(def, n, "`%s`", k->def != 0 ? "true" : "false");
        break;
    default:
        snprintf(def, n, "`\"%s\"`", k->sdef ? k->sdef : "");
    }
}

/* The "allowed" cell of key k. */
static void allowed_cell(char *allowed, size_t n, const key *k)
{
    char r[96];
    allowed[0] = '\0';
    switch (k->kind) {
    case K_INT:
    case K_SEED:
    case K_FLOAT:
        sc_range_text(r, sizeof r, k);
        sc_cat(allowed, n, r[0] ? r : "finite");
        if (k->allowed) {
            sc_cat(allowed, n, "; ");
            sc_cat(allowed, n, k->allowed);
        }
        break;
    case K_ENUM:
    case K_CHOICE:
        for (int i = 0; k->choices[i] != NULL; i++) {
            sc_cat(allowed, n, i ? ", `\"" : "`\"");
            sc_cat(allowed, n, k->choices[i]);
            sc_cat(allowed, n, "\"`");
        }
        for (int i = 0; k->later != NULL && k->later[i] != NULL; i++) {
            sc_cat(allowed, n, i ? ", `\"" : " (`\"");
            sc_cat(allowed, n, k->later[i]);
            sc_cat(allowed, n, "\"`");
            if (k->later[i + 1] == NULL)
                sc_cat(allowed, n, ": not available yet)");
        }
        break;
    case K_FILE:
        sc_cat(allowed, n, "non-empty, no newline");
        break;
    case K_BOOL:
        sc_cat(allowed, n, "`true` or `false`");
        break;
    case K_LIST: {
        const list_desc *l = &sc_lists[k->items];
        snprintf(r, sizeof r, "%d to %d %ss", l->min, l->max, l->noun);
        sc_cat(allowed, n, r);
        if (k->allowed) {
            sc_cat(allowed, n, "; ");
            sc_cat(allowed, n, k->allowed);
        }
        break;
    }
    default:
        sc_cat(allowed, n, k->allowed ? k->allowed : "-");
    }
}

/* The table row of key k. */
static void reference_row(FILE *out, const key *k)
{
    char path[KEY_MAX], def[128], allowed[640];
    sc_concrete(path, sizeof path, k->path, "i");
    default_cell(def, sizeof def, k);
    allowed_cell(allowed, sizeof allowed, k);
    fprintf(out, "| `%s` | %s | %s | %s | %s | %s |\n", path, type_text(k->kind), def, allowed,
            k->unit ? k->unit : "-", k->meaning);
}

void anet_scene_reference(FILE *out)
{
    char sec[KEY_MAX], display[KEY_MAX];
    for (int s = -1; s < sc_n_keys; s++) {
        const key *sk = s < 0 ? NULL : &sc_schema[s];
        if (sk != NULL && !is_section(sk))
            continue;
        const char *spath = sk ? sk->path : "";
        if (sk == NULL) {
            fputs("\n### Top level\n\n", out);
            fputs("Keys outside any group. A missing group takes its defaults; a missing `outputs` "
                  "writes nothing.\n\n",
                  out);
        } else {
            sc_concrete(display, sizeof display, spath, "i");
            fprintf(out, "\n### `%s`\n\n%s\n\n", display, sk->meaning);
        }
        fputs("| key | type | default | allowed | unit | meaning |\n", out);
        fputs("|---|---|---|---|---|---|\n", out);
        for (int i = 0; i < sc_n_keys; i++) {
            if (sc_schema[i].kind == K_ITEM)
                continue;
            section_of(sc_schema[i].path, sec, sizeof sec);
            if (strcmp(sec, spath) == 0)
                reference_row(out, &sc_schema[i]);
        }
    }
    fputc('\n', out);
}
