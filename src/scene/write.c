/* The resolved-scene writer (anet_scene_write): every key of the schema
 * with its value, defaults filled in, in scene-file syntax that reads back
 * as the same scene; floats in their shortest exact form.
 */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

#include "scene/scene.h"
#include "scene/schema.h"

static void write_string(FILE *out, const char *s)
{
    fputc('"', out);
    for (; *s != '\0'; s++) {
        unsigned char ch = (unsigned char)*s;
        switch (ch) {
        case '"':
            fputs("\\\"", out);
            break;
        case '\\':
            fputs("\\\\", out);
            break;
        case '\n':
            fputs("\\n", out);
            break;
        case '\r':
            fputs("\\r", out);
            break;
        case '\t':
            fputs("\\t", out);
            break;
        case '\f':
            fputs("\\f", out);
            break;
        default:
            if (ch < 0x20 || ch == 0x7f)
                fprintf(out, "\\x%02x", ch);
            else
                fputc(ch, out);
        }
    }
    fputc('"', out);
}

static void write_float(FILE *out, double v)
{
    char t[48];
    sc_fmt_num(t, sizeof t, v, 1);
    fputs(t, out);
}

/* A value of a word kind: its word, or the number. */
static void write_word_number(FILE *out, const word_kind *w, double v)
{
    if (v == w->value)
        fprintf(out, "\"%s\"", w->word);
    else
        write_float(out, v);
}

static void write_seed(FILE *out, uint64_t v)
{
    fprintf(out, "%llu%s", (unsigned long long)v, v > 0x7fffffffULL ? "L" : "");
}

static void indent(FILE *out, int depth)
{
    for (int i = 0; i < depth; i++)
        fputs("    ", out);
}

/* item: the list item whose keys are written (NULL outside lists). */
static void write_group(FILE *out, const char *parent, int depth, const anet_scene *sc,
                        const void *item);

/* The K_LIST key k: each item as a group, none when the list is empty. */
static void write_list(FILE *out, const key *k, int depth, const anet_scene *sc)
{
    const list_desc *l = &sc_lists[k->items];
    int n = *sc_list_count_c(sc, l);
    char item_path[KEY_MAX];
    if (n == 0)
        return; /* a list that may be empty: absent means none */
    sc_join(item_path, sizeof item_path, k->path, "[]");
    indent(out, depth);
    fprintf(out, "%s = (\n", sc_leaf(k->path));
    for (int i = 0; i < n; i++) {
        indent(out, depth + 1);
        fputs("{\n", out);
        write_group(out, item_path, depth + 2, sc, sc_list_item_c(sc, l, i));
        indent(out, depth + 1);
        fputs(i + 1 < n ? "},\n" : "}\n", out);
    }
    indent(out, depth);
    fputs(");\n", out);
}

/* The value key k (not a group or a list), whose field is under base. */
static void write_value(FILE *out, const key *k, int depth, const anet_scene *sc, const void *base,
                        const void *item)
{
    const anet_scene_stage *st = k->in == IN_STAGE ? item : NULL;
    const char *name = sc_leaf(k->path);
    if (k->kind == K_FORCE && st->kind == ANET_FORCE_DEFAULT) {
        indent(out, depth);
        fprintf(out, "# %s: not given, activity.force (", name);
        write_float(out, sc->activity.force);
        fputs(")\n", out);
        return;
    }
    indent(out, depth);
    fprintf(out, "%s = ", name);
    switch (k->kind) {
    case K_INT:
        fprintf(out, "%d", *(const int *)sc_cfield(base, k));
        break;
    case K_SEED:
        write_seed(out, *(const uint64_t *)sc_cfield(base, k));
        break;
    case K_FLOAT:
        write_float(out, *(const double *)sc_cfield(base, k));
        break;
    case K_BOOL:
        fputs(*(const int *)sc_cfield(base, k) ? "true" : "false", out);
        break;
    case K_STRING:
    case K_FILE:
    case K_CHOICE:
        write_string(out, sc_cfield(base, k));
        break;
    case K_ENUM: {
        int v = *(const int *)sc_cfield(base, k);
        int n = 0;
        while (k->choices[n] != NULL)
            n++;
        write_string(out, v >= 0 && v < n ? k->choices[v] : "?");
        break;
    }
    case K_FORCE:
        if (st->kind == ANET_FORCE_VALUE) {
            write_float(out, st->value);
        } else if (st->kind == ANET_FORCE_LIST) {
            fputc('[', out);
            for (int i = 0; i < st->n_list; i++) {
                if (i > 0)
                    fputs(", ", out);
                write_float(out, st->list[i]);
            }
            fputc(']', out);
        } else {
            fputs("{\n", out);
            write_group(out, k->path, depth + 1, sc, st);
            indent(out, depth);
            fputc('}', out);
        }
        break;
    case K_TIMES: {
        const anet_scene_state *state = sc_cfield(base, k);
        fputs("( ", out);
        for (int i = 0; i < state->n_at; i++) {
            if (i > 0)
                fputs(", ", out);
            write_word_number(out, sc_word_of(K_TIMES), state->at[i]);
        }
        fputs(" )", out);
        break;
    }
    case K_TIME:
    case K_AUTO:
        write_word_number(out, sc_word_of(k->kind), *(const double *)sc_cfield(base, k));
        break;
    case K_AUTO_INT: {
        int v = *(const int *)sc_cfield(base, k);
        if (v == 0)
            fprintf(out, "\"%s\"", sc_word_of(k->kind)->word);
        else
            fprintf(out, "%d", v);
        break;
    }
    default:
        break;
    }
    fputs(";\n", out);
}

static void write_key(FILE *out, const key *k, int depth, const anet_scene *sc, const void *item)
{
    const void *base = k->in != IN_SCENE ? item : (const void *)sc;
    if (k->unwritten)
        return;
    switch (k->kind) {
    case K_ITEM:
        return;
    case K_OUTPUT:
        if (!*(const int *)sc_cfield(base, k))
            return;
        /* fall through */
    case K_GROUP:
        indent(out, depth);
        fprintf(out, "%s = {\n", sc_leaf(k->path));
        write_group(out, k->path, depth + 1, sc, item);
        indent(out, depth);
        fputs("};\n", out);
        return;
    case K_LIST:
        write_list(out, k, depth, sc);
        return;
    default:
        write_value(out, k, depth, sc, base, item);
    }
}

static void write_group(FILE *out, const char *parent, int depth, const anet_scene *sc,
                        const void *item)
{
    for (int i = 0; i < sc_n_keys; i++)
        if (sc_has_parent(sc_schema[i].path, parent))
            write_key(out, &sc_schema[i], depth, sc, item);
}

int anet_scene_write(const anet_scene *scene, FILE *out)
{
    if (scene == NULL || out == NULL)
        return ANET_EIO;
    write_group(out, "", 0, scene, NULL);
    if (fflush(out) != 0 || ferror(out))
        return ANET_EIO;
    return ANET_OK;
}

char *anet_scene_text(const anet_scene *scene)
{
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    if (f == NULL)
        return NULL;
    int rc = anet_scene_write(scene, f);
    if (fclose(f) != 0 || rc != ANET_OK) {
        free(buf);
        return NULL;
    }
    return buf;
}
