/* The scene layer's private header: the schema's key description and the
 * internal functions its files share. Included only by the .c files of
 * src/scene; the public interface is scene/scene.h.
 *
 * One schema table (schema.c) drives everything: parsing and validation
 * (parse.c: the text into a libconfig tree; validate.c: the tree into the
 * struct, key by key; checks.c: the checks that span keys; load.c:
 * anet_scene_load), --set overrides (set.c), the resolved-scene writer
 * (write.c), the protocol's force values (protocol.c) and the Markdown key
 * reference (reference.c). diag.c words the messages ("did you mean",
 * "FILE:LINE: KEY: ..."); fmt.c holds the small text helpers.
 *
 * The shared functions and data carry the prefix sc_, so that they cannot
 * clash with other parts of anet_core or the libraries it links.
 */
#ifndef ANET_SCENE_SCHEMA_H
#define ANET_SCENE_SCHEMA_H

#include <stddef.h>

#include <libconfig.h>

#include "core/error.h"
#include "scene/scene.h"

#define KEY_MAX 320  /* a key's path, schema or user */
#define MSG_MAX 1024 /* one message */

/* ------------------------------------------------------------------------ */
/* The schema's keys (schema.c)                                              */

typedef enum {
    K_GROUP,  /* a group that is always there (missing keys take defaults) */
    K_OUTPUT, /* an optional group: present means enabled */
    K_LIST,   /* a list of groups (the protocol, outputs.snapshot, ...): see `sc_lists` */
    K_ITEM,   /* one item of a list, path "LIST.[]" */
    K_INT,
    K_SEED,
    K_FLOAT,
    K_BOOL, /* true or false, stored as an int 1 or 0 */
    K_STRING,
    K_FILE,
    K_ENUM,   /* a string from `choices`, stored as its index (an enum) */
    K_CHOICE, /* a string from `choices`, stored as the string itself */
    K_FORCE,
    K_TIMES,   /* a list of times and "end" (anet_scene_state) */
    K_TIME,    /* one time >= 0 or "end" (a double, -1 for "end") */
    K_AUTO,    /* a number > 0 or "auto" (a double, 0 for "auto") */
    K_AUTO_INT /* an integer in range or "auto" (an int, 0 for "auto") */
} key_kind;

/* Where a key's value lives: in the scene, or in the current item of one of
 * the lists (the index of its descriptor in `sc_lists`). */
enum { IN_SCENE, IN_STAGE, IN_SNAPSHOT, IN_HEATMAP, IN_VARY, N_IN };

enum {
    R_LO = 1u << 0,       /* value >= lo (or > lo with R_LO_OPEN) */
    R_LO_OPEN = 1u << 1,  /* lower bound excluded */
    R_HI = 1u << 2,       /* value <= hi (or < hi with R_HI_OPEN) */
    R_HI_OPEN = 1u << 3,  /* upper bound excluded */
    R_NONZERO = 1u << 4,  /* value != 0 */
    R_REQUIRED = 1u << 5, /* no default: must be given when its group is (in a list item:
                             checked for the item's own keys) */
    R_OF_TIME = 1u << 6   /* bounded above by the stage time; default def * time */
};

typedef struct {
    const char *path; /* dotted; the items of a list are "LIST.[]" */
    key_kind kind;
    int in;            /* IN_SCENE: off is into anet_scene; IN_STAGE: into anet_scene_stage, ... */
    int items;         /* K_LIST: the `in` of its items' keys, which indexes `sc_lists` */
    size_t off;        /* where the value goes (K_OUTPUT: the enabled flag) */
    size_t size;       /* size of the field (strings: the buffer) */
    double def;        /* numeric default */
    const char *sdef;  /* default of string keys */
    const char *shown; /* default as the reference shows it, when not a plain value */
    unsigned range;
    double lo, hi;
    const char *const *choices; /* K_ENUM, K_CHOICE: NULL-terminated; K_ENUM: index = enum value */
    const char *const *later;   /* K_ENUM: values planned but refused for now (NULL-terminated) */
    const char *unit;
    const char *allowed; /* the reference's "allowed" column, or extra rule for numbers */
    const char *meaning;
    /* K_STRING: 0 if the value is acceptable, else -1 with why */
    int (*check)(const char *v, char *why, size_t n);
    /* 1: how to compute, not what: the results do not depend on it, so the
     * resolved scene (write.c) leaves it out, and with it a sweep's
     * manifest (a sweep resumed with another value is the same sweep) */
    int unwritten;
} key;

/* The schema: every key, each group before its keys, in the order the
 * writer and the reference list them. */
extern const key sc_schema[];
extern const int sc_n_keys;

/* The key of a schema path ("protocol.[].time"); NULL if there is none. */
const key *sc_find_key(const char *path);

/* The last component of a dotted path. */
const char *sc_leaf(const char *path);

/* Whether path's parent is exactly parent ("" for the top level). */
int sc_has_parent(const char *path, const char *parent);

/* Key k's field in the struct at base (the scene, or a list item). */
void *sc_field(void *base, const key *k);
const void *sc_cfield(const void *base, const key *k);

/* A schema path as the user writes it: "[]" becomes "[<index>]". */
void sc_concrete(char *dst, size_t n, const char *path, const char *index);

/* Whether v is in k's range (R_LO, R_HI, R_NONZERO; not R_OF_TIME). */
int sc_in_range(const key *k, double v);

/* "in [0, 1]", ">= 1", "non-zero", ... ; "" when unbounded. */
void sc_range_text(char *out, size_t n, const key *k);

/* The kinds that take a number or one word: the word, the value it is
 * stored as (outside the numbers' range) and what is expected. */
typedef struct {
    const char *word;
    double value;
    const char *what;
} word_kind;

/* The word of K_TIME and the items of K_TIMES ("end"), or of K_AUTO and
 * K_AUTO_INT ("auto"). */
const word_kind *sc_word_of(key_kind kind);
int sc_is_word_kind(key_kind kind);

/* ------------------------------------------------------------------------ */
/* Reading: the state of one load, and the lists of the scene               */

typedef struct {
    const char *text; /* the --set item, as given */
} origin;

/* One load: the settings that came from a --set carry its origin as their
 * libconfig hook. */
typedef struct {
    const char *file; /* the scene's name in messages */
    anet_error *err;
    anet_scene *scene;
    void *item; /* the list item being read (keys not IN_SCENE go into it) */
    config_t *cfg;
} ctx;

/* A list of groups of the scene: where its items live, its bounds, and the
 * hooks that make one list differ from another. Its key in the schema is a
 * K_LIST whose `items` indexes this table; the keys of an item are
 * "LIST.[].KEY" with `in` the same index. Lists hang off the scene (not off
 * a list item). A list whose items have a K_FILE key is a list of images:
 * no two images of the scene may share a file (checks.c). */
typedef struct {
    const char *what; /* the list in messages: "the protocol" */
    const char *noun; /* one item in messages: "stage" (plural: + "s") */
    size_t items_off; /* the item array in anet_scene */
    size_t count_off; /* its int count in anet_scene */
    size_t item_size;
    size_t line_off;     /* the item's int line */
    int min, max;        /* items allowed */
    const char *too_few; /* the message for fewer than min items */
    int n_default;       /* items of the list when the scene has none, every key at its default */
    /* after one item is read (item NULL: a default item); may fill in defaults */
    int (*finish)(ctx *c, const config_setting_t *item, const char *kpath);
} list_desc;

/* The lists, indexed by the `in` of their items' keys (IN_SCENE unused). */
extern const list_desc sc_lists[N_IN];

/* The item count of list l in sc, and its item i. */
int *sc_list_count(anet_scene *sc, const list_desc *l);
const int *sc_list_count_c(const anet_scene *sc, const list_desc *l);
void *sc_list_item(anet_scene *sc, const list_desc *l, int i);
const void *sc_list_item_c(const anet_scene *sc, const list_desc *l, int i);

/* The K_FILE key of the items of list l; NULL if they are not images. */
const key *sc_item_file_key(int l);

/* The schema path of list l ("outputs.snapshot"). */
const char *sc_list_path(int l);

/* ------------------------------------------------------------------------ */
/* Text (fmt.c)                                                              */

/* Appends src to dst (capacity n), truncating. */
void sc_cat(char *dst, size_t n, const char *src);

/* dst = a "." b (just b when a is empty). */
void sc_join(char *dst, size_t n, const char *a, const char *b);

/* Shortest text that reads back as exactly v; with as_float, it always has
 * a '.' or an exponent so that libconfig reads a float. */
void sc_fmt_num(char *buf, size_t n, double v, int as_float);

/* A user-given string quoted for a message: control characters escaped,
 * long strings cut. */
void sc_quote(char *dst, size_t n, const char *s);

/* A growable text buffer; oom is set (and nothing more added) when memory
 * runs out. p is NUL-terminated once anything was added. */
typedef struct {
    char *p;
    size_t n, cap;
    int oom;
} buf;

void sc_buf_add(buf *b, const char *s, size_t n);
void sc_buf_str(buf *b, const char *s);

/* ------------------------------------------------------------------------ */
/* Diagnostics (diag.c)                                                      */

/* The closest of names (n of them, or NULL-terminated when n < 0) to word,
 * if it is a near miss; NULL otherwise. */
const char *sc_closest(const char *word, const char *const *names, int n);

/* " (did you mean 'X'?)" for an unknown name in the group whose schema
 * path is parent and whose user path is where; "" if nothing is close. */
void sc_suggest_key(char *out, size_t n, const char *parent, const char *where, const char *name);

/* "a, b, c": the keys allowed in the group whose schema path is parent. */
void sc_list_keys(char *out, size_t n, const char *parent);

/* "protocol and outputs.snapshot": the lists, which take an index [N]. */
void sc_list_names(char *out, size_t n);

/* '"a", "b", "c"' (with sep between) */
void sc_list_choices(char *out, size_t n, const char *const *names, const char *sep);

/* "FILE:LINE" or "--set 'K=V'" for a setting (s may be NULL). */
void sc_where(const ctx *c, const config_setting_t *s, char *out, size_t n);

/* Sets err to status with the message, kept on one line; returns status. */
int sc_report(anet_error *err, int status, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

/* "LOC: KEY: message" about setting s, as ANET_EINPUT. */
int sc_bad(const ctx *c, const config_setting_t *s, const char *keypath, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));

/* "an integer", "a group", ...: the type of a setting. */
const char *sc_type_name(const config_setting_t *s);

/* " (VALUE)" for a scalar setting, "" for an aggregate. */
void sc_show_value(char *out, size_t n, const config_setting_t *s);

/* What a key of the kind takes: "an integer", "a group { ... }", ... */
const char *sc_expected(key_kind kind);

/* "LOC: KEY: expected X, got Y (VALUE)". */
int sc_bad_type(const ctx *c, const config_setting_t *s, const char *keypath, key_kind kind);

/* The setting to blame when a check that spans two keys fails: `main`, the
 * key the message is about, unless only `other` came from a --set (or main
 * is not in the tree). */
const config_setting_t *sc_blame_of(const config_setting_t *main, const config_setting_t *other);

/* ------------------------------------------------------------------------ */
/* Loading (parse.c, validate.c, checks.c, set.c)                            */

/* Reads text into a fresh libconfig tree (cfg is initialised in every
 * case); reports syntax errors as "FILE:LINE: message". For a --set value
 * (set_item: the item) a problem the pre-scan finds reads "--set 'ITEM':
 * ...", and a syntax error returns ANET_EINPUT with no message: the caller
 * words it. */
/* A hint for libconfig's message msg about the line (its text, n bytes)
 * into out ("" when there is none), to follow the message: an array of
 * mixed types, a bare word where a quoted string belongs. */
void sc_syntax_hint(const char *msg, const char *line, size_t n, char *out, size_t cap);
int sc_parse_text(const char *name, const char *text, size_t len, config_t *cfg, anet_error *err,
                  const char *set_item);

/* Every default of the scene; each list with its default items. */
void sc_scene_defaults(ctx *c);

/* Reads every setting of group g, whose schema path is spath ("" for the
 * top level) and user path kpath, into the scene. */
int sc_walk_group(ctx *c, const config_setting_t *g, const char *spath, const char *kpath);

/* After a stage is read: time-relative defaults and bounds (the protocol's
 * `finish`). */
int sc_stage_finish(ctx *c, const config_setting_t *item, const char *kpath);

/* Checks that span several keys, after every key is read. */
int sc_cross_checks(ctx *c);

/* Applies the --set item o to the parsed tree cfg. */
int sc_apply_set(ctx *c, config_t *cfg, origin *o);

#endif
