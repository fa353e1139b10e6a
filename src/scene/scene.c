/* Scenes: one schema table drives parsing, validation, defaults, "did you
 * mean" suggestions, --set overrides, the resolved-scene writer and the
 * Markdown key reference.
 *
 * libconfig 1.5 quirks handled here:
 *  - it stores a decimal or hex integer without an L suffix in an int,
 *    silently wrapping anything outside 32 bits (5000000000 reads as
 *    705032704), and saturates 64-bit literals. The text is therefore
 *    pre-scanned: a literal that needs more than 32 bits gets an L suffix,
 *    one that does not fit in 64 bits is turned into a float, which the
 *    integer keys then reject as out of range.
 *  - @include is refused: a scene file is self-contained, and the resolved
 *    scene reproduces a run by itself.
 */
#include "scene/scene.h"

#include <ctype.h>
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

#include <libconfig.h>

#include "render/text.h" /* ANET_TEXT_DEFAULT_FONT only */
#include "scene/overlay.h"
#include "sim/stepper.h"

#define KEY_MAX        320
#define MSG_MAX        1024
#define SWEEP_MAX      1000000 /* force values one sweep may expand to */
#define MAX_COMPONENTS 16      /* components of a --set key */
#define DEFAULT_SOURCE "<default>"

/* ------------------------------------------------------------------------ */
/* The schema                                                                */

typedef enum {
    K_GROUP,  /* a group that is always there (missing keys take defaults) */
    K_OUTPUT, /* an optional group: present means enabled */
    K_LIST,   /* a list of groups (the protocol, outputs.snapshot, ...): see `lists` */
    K_ITEM,   /* one item of a list, path "LIST.[]" */
    K_INT,
    K_SEED,
    K_FLOAT,
    K_BOOL, /* true or false, stored as an int 1 or 0 */
    K_STRING,
    K_FILE,
    K_ENUM,   /* a string from `choices`, stored as its index (an enum) */
    K_CHOICE, /* a string from `choices`, stored as the string itself */
    K_METHOD,
    K_FORCE,
    K_TIMES, /* a list of times and "end" (anet_scene_state) */
    K_TIME,  /* one time >= 0 or "end" (a double, -1 for "end") */
    K_AUTO   /* a number > 0 or "auto" (a double, 0 for "auto") */
} key_kind;

/* Where a key's value lives: in the scene, or in the current item of one of
 * the lists (the index of its descriptor in `lists`). */
enum { IN_SCENE, IN_STAGE, IN_SNAPSHOT, IN_HEATMAP, N_IN };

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
    int items;         /* K_LIST: the `in` of its items' keys, which indexes `lists` */
    size_t off;        /* where the value goes (K_OUTPUT: the enabled flag) */
    size_t size;       /* size of the field (strings: the buffer) */
    double def;        /* numeric default */
    const char *sdef;  /* default of string keys */
    const char *shown; /* default as the reference shows it, when not a plain value */
    unsigned range;
    double lo, hi;
    const char *const *choices; /* K_ENUM: NULL-terminated, index = enum value */
    const char *const *later;   /* K_ENUM: values planned but refused for now (NULL-terminated) */
    const char *unit;
    const char *allowed; /* the reference's "allowed" column, or extra rule for numbers */
    const char *meaning;
    /* K_STRING: 0 if the value is acceptable, else -1 with why */
    int (*check)(const char *v, char *why, size_t n);
} key;

#define SC(m) .in = IN_SCENE, .off = offsetof(anet_scene, m), .size = sizeof(((anet_scene *)0)->m)
#define ST(m)                                                                                      \
    .in = IN_STAGE, .off = offsetof(anet_scene_stage, m), .size = sizeof(((anet_scene_stage *)0)->m)
#define SN(m)                                                                                      \
    .in = IN_SNAPSHOT, .off = offsetof(anet_scene_snapshot, m),                                    \
    .size = sizeof(((anet_scene_snapshot *)0)->m)
#define HM(m)                                                                                      \
    .in = IN_HEATMAP, .off = offsetof(anet_scene_heatmap, m),                                      \
    .size = sizeof(((anet_scene_heatmap *)0)->m)

static int overlay_check(const char *v, char *why, size_t n)
{
    return anet_overlay_check(v, NULL, why, n);
}

static int color_check(const char *v, char *why, size_t n)
{
    int ok = strlen(v) == 7 && v[0] == '#';
    for (int i = 1; ok && i < 7; i++)
        ok = isxdigit((unsigned char)v[i]) != 0;
    if (!ok)
        snprintf(why, n,
                 "'%.40s' is not a colour: write \"#rrggbb\" (hexadecimal 8-bit sRGB, "
                 "e.g. \"#1f59d9\")",
                 v);
    return ok ? 0 : -1;
}

static const char *const pattern_names[] = {"uniform", "core", "periphery", "patches", NULL};
static const char *const switching_names[] = {"telegraph", "mean-field", "frozen", "events", NULL};
static const char *const color_names[] = {"links", "stress", "both", NULL};
static const char *const view_names[] = {"sheet", "fit", NULL};
static const char *const layout_names[] = {"lattice", "network", NULL};
static const char *const colormap_names[] = {"blue-white-red", NULL};
static const char *const preset_names[] = {"ultrafast", "superfast", "veryfast", "faster",   "fast",
                                           "medium",    "slow",      "slower",   "veryslow", NULL};

/* The keys of an image that the snapshots, the movie and the heat maps share:
 * one definition (type, default, range, meaning) for all. */
#define IMAGE_FILE                                                                                 \
    .kind = K_FILE, .shown = "required", .range = R_REQUIRED, .meaning = "path of the PNG file"
#define IMAGE_AT                                                                                   \
    .kind = K_TIME, .def = -1.0, .shown = "`\"end\"`", .range = R_LO, .lo = 0, .unit = "gamma/K",  \
    .allowed = "a time >= 0 or `\"end\"`",                                                         \
    .meaning = "when the image is taken, counted from the start of the run; \"end\" is the end "   \
               "of the run"
#define IMAGE_COLOR                                                                                \
    .kind = K_ENUM, .sdef = "links", .choices = color_names,                                       \
    .meaning = "what the colours show: links = each link by its kind (passive blue, active ON "    \
               "red, active OFF pale red); stress = the deformed sheet's triangles shaded by "     \
               "sigma_mean (blue-white-red); both = the shaded triangles with the links over them"
#define IMAGE_SIZE(d)                                                                              \
    .kind = K_INT, .def = (d), .range = R_LO | R_HI, .lo = 16, .hi = 8192, .unit = "pixels"
#define IMAGE_LINK_WIDTH                                                                           \
    .kind = K_FLOAT, .def = 2.0, .range = R_LO | R_LO_OPEN | R_HI, .lo = 0, .hi = 64,              \
    .unit = "pixels", .meaning = "line width of the links"
#define IMAGE_NODE_RADIUS                                                                          \
    .kind = K_FLOAT, .def = 0.0, .range = R_LO | R_HI, .lo = 0, .hi = 64, .unit = "pixels",        \
    .meaning = "radius of the node discs; 0 draws no nodes"
#define IMAGE_VIEW                                                                                 \
    .kind = K_ENUM, .sdef = "sheet", .choices = view_names,                                        \
    .meaning = "the region shown: sheet = the undeformed sheet's bounding box plus the margin, "   \
               "fixed, so folding shows as shrinking; fit = the current sheet's bounding box "     \
               "plus the margin"
#define IMAGE_MARGIN                                                                               \
    .kind = K_FLOAT, .def = 0.05, .range = R_LO | R_HI, .lo = 0, .hi = 1,                          \
    .meaning = "space around the box, as a fraction of its larger side, added on every side"
#define IMAGE_SAMPLES                                                                              \
    .kind = K_INT, .def = 0, .shown = "0 (auto)", .range = R_LO | R_HI, .lo = 0, .hi = 16,         \
    .meaning = "multisample anti-aliasing samples per pixel (at most the GL limit, 4 on "          \
               "llvmpipe); 0 = auto: 1 for a movie with color = \"links\" (the lines' own "        \
               "coverage anti-aliasing gives the same pixels within 1/255 at a third of the "      \
               "cost), else 4"
#define IMAGE_RANGE(what)                                                                          \
    .kind = K_AUTO, .def = 0.0, .shown = "`\"auto\"`", .range = R_LO | R_LO_OPEN, .lo = 0,         \
    .unit = "K b^2", .allowed = "a number > 0 or `\"auto\"`",                                      \
    .meaning = "the stress colours span sigma_mean in [-range, range]; \"auto\": " what
#define RANGE_FROM_DATA "the largest absolute sigma_mean at the image's time"
#define RANGE_FROM_FORCE                                                                           \
    "the largest |f| of the protocol times 1 b (1 if every f is 0): fixed for the whole "          \
    "movie, which never rescales"
#define IMAGE_COLORBAR                                                                             \
    .kind = K_BOOL, .def = 1,                                                                      \
    .meaning = "whether the image has a colour bar giving the stress scale (when its colours "     \
               "show stress)"
#define IMAGE_OVERLAY(d)                                                                           \
    .kind = K_STRING, .sdef = (d), .check = overlay_check,                                         \
    .allowed = "text with {t}, {f}, {rg}, {step}, {n_on}",                                         \
    .meaning = "a line of text at the top left, placeholders replaced by the frame's time, "       \
               "force, Rg, step and ON links (Text overlay below); \"\" for none"
#define IMAGE_COLOR_KEY(d, what)                                                                   \
    .kind = K_STRING, .sdef = (d), .check = color_check, .allowed = "`\"#rrggbb\"`",               \
    .meaning = "colour of " what " (8-bit sRGB, hexadecimal)"
/* How a snapshot or the movie is drawn: the keys they share, with path
 * prefix P, fields through F, the "auto" range's meaning and the default
 * overlay. */
#define IMAGE_DRAWING_KEYS(P, F, RANGE_WHAT, OVERLAY_DEF)                                          \
    {.path = P ".link_width", F(pic.link_width), IMAGE_LINK_WIDTH},                                \
        {.path = P ".node_radius", F(pic.node_radius), IMAGE_NODE_RADIUS},                         \
        {.path = P ".view", F(pic.view), IMAGE_VIEW},                                              \
        {.path = P ".margin", F(pic.margin), IMAGE_MARGIN},                                        \
        {.path = P ".samples", F(pic.samples), IMAGE_SAMPLES},                                     \
        {.path = P ".range", F(pic.range), IMAGE_RANGE(RANGE_WHAT)},                               \
        {.path = P ".colorbar", F(pic.colorbar), IMAGE_COLORBAR},                                  \
        {.path = P ".overlay", F(pic.overlay), IMAGE_OVERLAY(OVERLAY_DEF)},                        \
        {.path = P ".font", F(pic.font), IMAGE_FONT},                                              \
    {                                                                                              \
        .path = P ".font_size", F(pic.font_size), IMAGE_FONT_SIZE(20)                              \
    }
/* The five colour keys of an image with path prefix P, fields through F. */
#define IMAGE_COLOR_KEYS(P, F)                                                                     \
    {.path = P ".passive_color",                                                                   \
     F(pic.passive_color),                                                                         \
     IMAGE_COLOR_KEY("#1f59d9", "the passive links")},                                             \
        {.path = P ".on_color",                                                                    \
         F(pic.on_color),                                                                          \
         IMAGE_COLOR_KEY("#d91a1a", "the active links while ON")},                                 \
        {.path = P ".off_color",                                                                   \
         F(pic.off_color),                                                                         \
         IMAGE_COLOR_KEY("#f2a6a6", "the active links while OFF")},                                \
        {.path = P ".node_color",                                                                  \
         F(pic.node_color),                                                                        \
         IMAGE_COLOR_KEY("#404040", "the node discs")},                                            \
    {                                                                                              \
        .path = P ".background", F(pic.background), IMAGE_COLOR_KEY("#ffffff", "the background")   \
    }
#define MV(m) SC(outputs.movie.m)
#define IMAGE_FONT                                                                                 \
    .kind = K_STRING, .sdef = ANET_TEXT_DEFAULT_FONT,                                              \
    .meaning = "font file (TrueType or OpenType) of the image's text"
#define IMAGE_FONT_SIZE(d)                                                                         \
    .kind = K_INT, .def = (d), .range = R_LO | R_HI, .lo = 4, .hi = 200, .unit = "pixels",         \
    .meaning = "text size (pixels per em)"

_Static_assert(ANET_PATTERN_UNIFORM == 0 && ANET_PATTERN_CORE == 1 && ANET_PATTERN_PERIPHERY == 2 &&
                   ANET_PATTERN_PATCHES == 3,
               "pattern_names follows anet_pattern_kind");
_Static_assert(ANET_SWITCH_TELEGRAPH == 0 && ANET_SWITCH_MEAN_FIELD == 1 &&
                   ANET_SWITCH_FROZEN == 2 && ANET_SWITCH_EVENTS == 3,
               "switching_names follows anet_switching_kind");
_Static_assert(ANET_VIEW_SHEET == 0 && ANET_VIEW_FIT == 1, "view_names follows anet_view_kind");
_Static_assert(ANET_LAYOUT_LATTICE == 0 && ANET_LAYOUT_NETWORK == 1,
               "layout_names, then layout_later, follow anet_layout_kind");
_Static_assert(sizeof(anet_pattern_kind) == sizeof(int) &&
                   sizeof(anet_switching_kind) == sizeof(int) &&
                   sizeof(anet_view_kind) == sizeof(int) && sizeof(anet_layout_kind) == sizeof(int),
               "enum fields are stored through int");

static const key schema[] = {
    {.path = "description",
     .kind = K_STRING,
     SC(description),
     .sdef = "",
     .allowed = "any text",
     .meaning = "free text describing the scene"},

    {.path = "network",
     .kind = K_GROUP,
     .shown = "all defaults",
     .meaning = "The sheet: a triangular lattice of rows x cols nodes joined by springs of rest "
                "length b = 1 and stiffness K = 1, open boundaries."},
    {.path = "network.rows",
     .kind = K_INT,
     SC(network.rows),
     .def = 50,
     .range = R_LO | R_HI,
     .lo = 1,
     .hi = 1e7,
     .unit = "nodes",
     .allowed = "rows*cols in [2, 10^7]",
     .meaning = "number of rows of nodes (row j at y = j*sqrt(3)/2)"},
    {.path = "network.cols",
     .kind = K_INT,
     SC(network.cols),
     .def = 50,
     .range = R_LO | R_HI,
     .lo = 1,
     .hi = 1e7,
     .unit = "nodes",
     .allowed = "rows*cols in [2, 10^7]",
     .meaning = "number of nodes per row (column i at x = i + (j mod 2)/2)"},
    {.path = "network.keep",
     .kind = K_FLOAT,
     SC(network.keep),
     .def = 1.0,
     .range = R_LO | R_LO_OPEN | R_HI,
     .lo = 0,
     .hi = 1,
     .meaning = "probability p that a bond is kept (dilution; 1 = intact sheet)"},
    {.path = "network.seed",
     .kind = K_SEED,
     SC(network.seed),
     .def = 7,
     .range = R_LO,
     .lo = 0,
     .allowed = "below 2^63",
     .meaning = "seed of the dilution"},
    {.path = "network.jitter",
     .kind = K_FLOAT,
     SC(network.jitter),
     .def = 0.0,
     .range = R_LO,
     .lo = 0,
     .unit = "b",
     .meaning = "amplitude of a uniform random initial displacement of each coordinate, "
                "drawn in [-jitter, jitter]"},
    {.path = "network.jitter_seed",
     .kind = K_SEED,
     SC(network.jitter_seed),
     .def = 3,
     .range = R_LO,
     .lo = 0,
     .allowed = "below 2^63",
     .meaning = "seed of the initial displacement"},

    {.path = "activity",
     .kind = K_GROUP,
     .shown = "all defaults",
     .meaning = "The active links: where they are, the force dipole they carry when ON, and "
                "how they switch between ON and OFF."},
    {.path = "activity.pattern",
     .kind = K_ENUM,
     SC(activity.pattern),
     .sdef = "core",
     .choices = pattern_names,
     .meaning = "spatial pattern of the active links: uniform (each bond with probability "
                "phi), core (central square), periphery (band along the edge), patches (five "
                "squares)"},
    {.path = "activity.phi",
     .kind = K_FLOAT,
     SC(activity.phi),
     .def = 0.202,
     .range = R_LO | R_HI,
     .lo = 0,
     .hi = 1,
     .meaning = "target fraction of active links among all bonds (the realised fraction is "
                "reported)"},
    {.path = "activity.force",
     .kind = K_FLOAT,
     SC(activity.force),
     .def = 3.0,
     .unit = "K b",
     .meaning = "dipole force f of an ON link: > 0 contractile, < 0 extensile; used by stages "
                "that give no force"},
    {.path = "activity.p_on",
     .kind = K_FLOAT,
     SC(activity.p_on),
     .def = 0.5,
     .range = R_LO | R_HI,
     .lo = 0,
     .hi = 1,
     .meaning = "stationary ON probability P of an active link"},
    {.path = "activity.tau",
     .kind = K_FLOAT,
     SC(activity.tau),
     .def = 1.0,
     .range = R_LO | R_LO_OPEN,
     .lo = 0,
     .unit = "gamma/K",
     .meaning = "decorrelation time of the switching"},
    {.path = "activity.switching",
     .kind = K_ENUM,
     SC(activity.switching),
     .sdef = "telegraph",
     .choices = switching_names,
     .meaning = "telegraph: stochastic ON/OFF switching, the study's law on the step grid "
                "(a new realisation for every dt); mean-field: a steady force P*f on every "
                "active link; frozen: states drawn at t = 0 and kept; events: the same "
                "continuous-time telegraph process with its switching times drawn once from the "
                "seed, so every dt and method sees the same realisation (applied at step "
                "boundaries)"},
    {.path = "activity.seed",
     .kind = K_SEED,
     SC(activity.seed),
     .def = 1,
     .range = R_LO,
     .lo = 0,
     .allowed = "below 2^63",
     .meaning = "seed of the switching"},
    {.path = "activity.pattern_seed",
     .kind = K_SEED,
     SC(activity.pattern_seed),
     .def = 1,
     .range = R_LO,
     .lo = 0,
     .allowed = "below 2^63",
     .meaning = "seed of the uniform pattern"},
    {.path = "activity.cutoff",
     .kind = K_FLOAT,
     SC(activity.cutoff),
     .def = 0.01,
     .range = R_LO,
     .lo = 0,
     .unit = "b",
     .meaning = "soft length: below it the active force falls smoothly to zero at zero length "
                "(f (3 x^2 - 2 x^3), x = L / cutoff), so its stiffness stays below 1.5 f / cutoff "
                "and the force is defined at L = 0; 0 is the study's bare constant-magnitude "
                "dipole. The default 0.01 gives the bare law's steady-state Rg, Rg_a and Rg_p "
                "within their 95 % interval over seeds on the study's sheets (four patterns, f = "
                "0.5 to 6); a larger one leaves folded sheets larger (biases in Rg measured over "
                "4000 time units: 0.02 up to +1.6 %, 0.05 up to +3.6 %, 0.4 +1 to +41 %) and "
                "cheaper to integrate "
                "(docs/methods.md, \"Choosing the soft length\")"},

    {.path = "dynamics",
     .kind = K_GROUP,
     .shown = "all defaults",
     .meaning = "The time integration of the overdamped dynamics (gamma = 1, T = 0)."},
    {.path = "dynamics.method",
     .kind = K_METHOD,
     SC(dynamics.method),
     .sdef = "heun",
     .meaning = "stepper; heun is the study's scheme (active force evaluated once per step); "
                "auto picks the cheapest method the measured charts say meets "
                "dynamics.tolerance for the scene (`anet info` says which and why)"},
    {.path = "dynamics.dt",
     .kind = K_FLOAT,
     SC(dynamics.dt),
     .def = 0.01,
     .range = R_LO | R_LO_OPEN,
     .lo = 0,
     .unit = "gamma/K",
     .meaning = "time step (the adaptive method: the interval it integrates across in as "
                "many steps of its own as its tolerance needs)"},
    {.path = "dynamics.tolerance",
     .kind = K_FLOAT,
     SC(dynamics.tolerance),
     .def = 1e-6,
     .range = R_LO | R_LO_OPEN | R_HI,
     .lo = 0,
     .hi = 1,
     .unit = "b",
     .meaning = "local error tolerance of dynamics.method = \"adaptive\" (absolute and "
                "relative, per coordinate); for \"auto\", the RMS node error to meet"},
    {.path = "dynamics.check_every",
     .kind = K_FLOAT,
     SC(dynamics.check_every),
     .def = 1.0,
     .range = R_LO | R_LO_OPEN,
     .lo = 0,
     .unit = "gamma/K",
     .meaning = "time between checks that every position is finite and, for methods with a "
                "stability limit, that the frozen-state energy does not rise over a step"},
    {.path = "dynamics.allow_unstable",
     .kind = K_BOOL,
     SC(dynamics.allow_unstable),
     .def = 0,
     .meaning = "run even when dt exceeds the method's predicted stability limit c / lambda_max "
                "(lambda_max at the start, every active link ON at the protocol's largest "
                "force), and without the run-time energy check; false refuses such a scene, "
                "naming the limit, and stops a run that blows up (its energy rises over checked "
                "steps with dt beyond the spring network's own limit: exit 3, time, step and "
                "that limit); bounded chatter of collapsed active bonds is a warning either "
                "way"},

    {.path = "protocol",
     .kind = K_LIST,
     .items = IN_STAGE,
     .shown = "`( { } )`: one stage",
     .meaning = "The stages, run in order. Each stage runs one or more force values, each for "
                "`time`; the state carries over from one value to the next."},
    {.path = "protocol.[]", .kind = K_ITEM, .meaning = "one stage"},
    {.path = "protocol.[].force",
     .kind = K_FORCE,
     ST(kind),
     .shown = "`activity.force`",
     .unit = "K b",
     .allowed = "a finite number, a non-empty list of them, or a sweep group",
     .meaning = "force values of the stage: `1.5`, a list `[0.5, 1.0]`, or a sweep "
                "`{ from = 0.0; to = 1.2; step = 0.1; }`"},
    {.path = "protocol.[].force.from",
     .kind = K_FLOAT,
     ST(from),
     .shown = "required",
     .range = R_REQUIRED,
     .unit = "K b",
     .meaning = "first value of the sweep"},
    {.path = "protocol.[].force.to",
     .kind = K_FLOAT,
     ST(to),
     .shown = "required",
     .range = R_REQUIRED,
     .unit = "K b",
     .meaning = "last value of the sweep, always included"},
    {.path = "protocol.[].force.step",
     .kind = K_FLOAT,
     ST(step),
     .shown = "required",
     .range = R_REQUIRED | R_NONZERO,
     .unit = "K b",
     .allowed = "at most 10^6 values per sweep",
     .meaning = "spacing of the values; its sign is taken from the direction from -> to"},
    {.path = "protocol.[].time",
     .kind = K_FLOAT,
     ST(time),
     .def = 2000.0,
     .range = R_LO | R_LO_OPEN,
     .lo = 0,
     .unit = "gamma/K",
     .meaning = "run time of each force value of the stage"},
    {.path = "protocol.[].average_from",
     .kind = K_FLOAT,
     ST(average_from),
     .def = 0.9,
     .shown = "`0.9 * time`",
     .range = R_LO | R_OF_TIME,
     .lo = 0,
     .unit = "gamma/K",
     .meaning = "start of the averaging window of each force value, counted from the start of "
                "that value"},

    {.path = "outputs",
     .kind = K_GROUP,
     .shown = "absent: no output",
     .meaning = "What the run writes. Each output is written only if its group is present (a "
                "snapshot or a heat map: if its item is); missing keys inside a present group "
                "take their defaults."},
    {.path = "outputs.observables",
     .kind = K_OUTPUT,
     SC(outputs.observables.enabled),
     .shown = "absent (off)",
     .meaning = "Time series of the observables (observables.csv below)."},
    {.path = "outputs.observables.file",
     .kind = K_FILE,
     SC(outputs.observables.file),
     .sdef = "observables.csv",
     .meaning = "path of the CSV file"},
    {.path = "outputs.observables.every",
     .kind = K_FLOAT,
     SC(outputs.observables.every),
     .def = 1.0,
     .range = R_LO | R_LO_OPEN,
     .lo = 0,
     .unit = "gamma/K",
     .meaning = "time between rows, counted from the start of the run"},
    {.path = "outputs.observables.stability",
     .kind = K_BOOL,
     SC(outputs.stability),
     .def = 0,
     .meaning = "add the columns lambda_max (the frozen-state Hessian's largest eigenvalue at "
                "the row's positions and ON links, by Lanczos), lambda_bound (its Gershgorin "
                "bound) and dt_max (the method's limit c / lambda_max, inf for methods without "
                "one): the limit as it moves with the sheet (a few ms a row on 50 x 50)"},
    {.path = "outputs.observables.chatter",
     .kind = K_BOOL,
     SC(outputs.chatter),
     .def = 0,
     .meaning = "add the column n_chatter: the ON active links whose active stiffness the "
                "method cannot follow at dt (2 f max(s(L)/L, s'(L)) dt > c, c its stability "
                "constant; with the bare law the ON bonds shorter than about f dt), which flip "
                "direction every step with an amplitude of about f dt: bounded chatter, "
                "0 for methods without a limit (docs/methods.md)"},
    {.path = "outputs.summary",
     .kind = K_OUTPUT,
     SC(outputs.summary.enabled),
     .shown = "absent (off)",
     .meaning = "Steady-state averages, one row per force value (summary.csv below)."},
    {.path = "outputs.summary.file",
     .kind = K_FILE,
     SC(outputs.summary.file),
     .sdef = "summary.csv",
     .meaning = "path of the CSV file"},
    {.path = "outputs.summary.every",
     .kind = K_FLOAT,
     SC(outputs.summary.every),
     .def = 1.0,
     .range = R_LO | R_LO_OPEN,
     .lo = 0,
     .unit = "gamma/K",
     .meaning = "sampling interval of the averages, from average_from to the end of each force "
                "value"},
    {.path = "outputs.state",
     .kind = K_OUTPUT,
     SC(outputs.state.enabled),
     .shown = "absent (off)",
     .meaning = "Snapshots of every node and link at chosen times (state.csv below)."},
    {.path = "outputs.state.file",
     .kind = K_FILE,
     SC(outputs.state.file),
     .sdef = "state.csv",
     .meaning = "path of the node CSV file; links go to `<stem>_links.csv` beside it"},
    {.path = "outputs.state.at",
     .kind = K_TIMES,
     SC(outputs.state),
     .shown = "`( \"end\" )`",
     .range = R_LO,
     .lo = 0,
     .unit = "gamma/K",
     .allowed = "times >= 0 or `\"end\"`, 1 to 64 items",
     .meaning = "times of the snapshots, counted from the start of the run; \"end\" is the end "
                "of the run"},
    {.path = "outputs.snapshot",
     .kind = K_LIST,
     .items = IN_SNAPSHOT,
     .shown = "absent: none",
     .allowed = "each with its own file",
     .meaning = "Images of the sheet (PNG), one per item, each taken at its own time `at` "
                "(snapshot PNGs below)."},
    {.path = "outputs.snapshot.[]", .kind = K_ITEM, .meaning = "one snapshot"},
    {.path = "outputs.snapshot.[].file", SN(file), IMAGE_FILE},
    {.path = "outputs.snapshot.[].at", SN(at), IMAGE_AT},
    {.path = "outputs.snapshot.[].color", SN(color), IMAGE_COLOR},
    {.path = "outputs.snapshot.[].width",
     SN(pic.width),
     IMAGE_SIZE(1280),
     .meaning = "width of the image"},
    {.path = "outputs.snapshot.[].height",
     SN(pic.height),
     IMAGE_SIZE(720),
     .meaning = "height of the image"},
    IMAGE_DRAWING_KEYS("outputs.snapshot.[]", SN, RANGE_FROM_DATA, ""),
    IMAGE_COLOR_KEYS("outputs.snapshot.[]", SN),

    {.path = "outputs.movie",
     .kind = K_OUTPUT,
     SC(outputs.movie.enabled),
     .shown = "absent (off)",
     .meaning = "A movie of the sheet (MP4, H.264): one frame every `every` time units of the "
                "simulation from `from` to `to` (movie MP4 below)."},
    {.path = "outputs.movie.file",
     .kind = K_FILE,
     SC(outputs.movie.file),
     .sdef = "movie.mp4",
     .meaning = "path of the MP4 file; not the file of a snapshot"},
    {.path = "outputs.movie.every",
     .kind = K_FLOAT,
     SC(outputs.movie.every),
     .def = 5.0,
     .range = R_LO | R_LO_OPEN,
     .lo = 0,
     .unit = "gamma/K",
     .meaning = "simulated time between frames: frame k shows t = from + k*every, taken at the "
                "nearest step"},
    {.path = "outputs.movie.from",
     .kind = K_FLOAT,
     SC(outputs.movie.from),
     .def = 0.0,
     .range = R_LO,
     .lo = 0,
     .unit = "gamma/K",
     .meaning = "time of the first frame, counted from the start of the run"},
    {.path = "outputs.movie.to",
     .kind = K_TIME,
     SC(outputs.movie.to),
     .def = -1.0,
     .shown = "`\"end\"`",
     .range = R_LO,
     .lo = 0,
     .unit = "gamma/K",
     .allowed = "a time >= from or `\"end\"`",
     .meaning = "time of the last frame: frames are taken while t <= to; \"end\" is the end of "
                "the run"},
    {.path = "outputs.movie.fps",
     .kind = K_INT,
     SC(outputs.movie.fps),
     .def = 30,
     .range = R_LO | R_HI,
     .lo = 1,
     .hi = 240,
     .unit = "frames/s",
     .meaning = "frame rate of the file: one second of the movie shows fps * every time units"},
    {.path = "outputs.movie.width",
     SC(outputs.movie.pic.width),
     IMAGE_SIZE(1280),
     .meaning = "width of the frames; an odd width is rounded down to even (H.264 with yuv420p "
                "needs even sizes), with a note"},
    {.path = "outputs.movie.height",
     SC(outputs.movie.pic.height),
     IMAGE_SIZE(720),
     .meaning = "height of the frames; an odd height is rounded down to even, with a note"},
    {.path = "outputs.movie.color", SC(outputs.movie.color), IMAGE_COLOR},
    {.path = "outputs.movie.crf",
     .kind = K_INT,
     SC(outputs.movie.crf),
     .def = 20,
     .range = R_LO | R_HI,
     .lo = 0,
     .hi = 51,
     .meaning = "x264 constant rate factor: 0 is lossless, larger is smaller and coarser"},
    {.path = "outputs.movie.preset",
     .kind = K_CHOICE,
     SC(outputs.movie.preset),
     .sdef = "veryfast",
     .choices = preset_names,
     .meaning = "x264 preset: slower presets give smaller files at the same quality"},
    IMAGE_DRAWING_KEYS("outputs.movie", MV, RANGE_FROM_FORCE, "t = {t}   f = {f}   Rg = {rg}"),
    IMAGE_COLOR_KEYS("outputs.movie", MV),

    {.path = "outputs.heatmap",
     .kind = K_LIST,
     .items = IN_HEATMAP,
     .shown = "absent: none",
     .allowed = "each with its own file",
     .meaning = "Heat maps of the per-node stress sigma_mean (PNG), one per item, each taken at "
                "its own time `at` (heat-map PNGs below)."},
    {.path = "outputs.heatmap.[]", .kind = K_ITEM, .meaning = "one heat map"},
    {.path = "outputs.heatmap.[].file", HM(file), IMAGE_FILE},
    {.path = "outputs.heatmap.[].at", HM(at), IMAGE_AT},
    {.path = "outputs.heatmap.[].layout",
     .kind = K_ENUM,
     HM(layout),
     .sdef = "lattice",
     .choices = layout_names,
     .meaning = "where each node's colour goes: lattice = a square cell per node at its place "
                "(i, j) in the lattice, row j = 0 at the bottom; network = the deformed sheet's "
                "triangles shaded, values interpolated across each (drawn with OpenGL)"},
    {.path = "outputs.heatmap.[].scale",
     .kind = K_INT,
     HM(scale),
     .def = 8,
     .range = R_LO | R_HI,
     .lo = 1,
     .hi = 64,
     .unit = "pixels",
     .meaning = "side of a node's cell"},
    {.path = "outputs.heatmap.[].range", HM(pic.range), IMAGE_RANGE(RANGE_FROM_DATA)},
    {.path = "outputs.heatmap.[].colormap",
     .kind = K_ENUM,
     HM(colormap),
     .sdef = "blue-white-red",
     .choices = colormap_names,
     .meaning = "the colours: blue-white-red = diverging, blue at -range (compressed), white at "
                "0, red at +range (stretched)"},
    {.path = "outputs.heatmap.[].colorbar", HM(pic.colorbar), IMAGE_COLORBAR},
    {.path = "outputs.heatmap.[].title",
     .kind = K_BOOL,
     HM(title),
     .def = 1,
     .meaning = "whether a line \"t = ..., f = ...\" is written above the map"},
    {.path = "outputs.heatmap.[].font", HM(pic.font), IMAGE_FONT},
    {.path = "outputs.heatmap.[].font_size", HM(pic.font_size), IMAGE_FONT_SIZE(14)},
    {.path = "outputs.heatmap.[].width",
     HM(pic.width),
     IMAGE_SIZE(720),
     .meaning = "layout = \"network\": width of the map (the colour bar and title add to it)"},
    {.path = "outputs.heatmap.[].height",
     HM(pic.height),
     IMAGE_SIZE(640),
     .meaning = "layout = \"network\": height of the map"},
    {.path = "outputs.heatmap.[].view", HM(pic.view), IMAGE_VIEW},
    {.path = "outputs.heatmap.[].margin", HM(pic.margin), IMAGE_MARGIN},
    {.path = "outputs.heatmap.[].samples", HM(pic.samples), IMAGE_SAMPLES},
};

#define N_KEYS ((int)(sizeof schema / sizeof schema[0]))

static const key *find_key(const char *path)
{
    for (int i = 0; i < N_KEYS; i++)
        if (strcmp(schema[i].path, path) == 0)
            return &schema[i];
    return NULL;
}

/* The last component of a dotted path. */
static const char *leaf(const char *path)
{
    const char *dot = strrchr(path, '.');
    return dot ? dot + 1 : path;
}

/* Whether path's parent is exactly parent ("" for the top level). */
static int has_parent(const char *path, const char *parent)
{
    size_t n = strlen(parent);
    if (n == 0)
        return strchr(path, '.') == NULL;
    return strncmp(path, parent, n) == 0 && path[n] == '.' && strchr(path + n + 1, '.') == NULL;
}

static void *field(void *base, const key *k)
{
    return (char *)base + k->off;
}

static const void *cfield(const void *base, const key *k)
{
    return (const char *)base + k->off;
}

/* ------------------------------------------------------------------------ */
/* Small text helpers                                                        */

/* Appends src to dst (capacity n), truncating. */
static void cat(char *dst, size_t n, const char *src)
{
    size_t len = strlen(dst);
    size_t add = strlen(src);
    if (len + 1 >= n)
        return;
    if (add > n - len - 1)
        add = n - len - 1;
    memcpy(dst + len, src, add);
    dst[len + add] = '\0';
}

/* dst = a "." b (just b when a is empty). */
static void join(char *dst, size_t n, const char *a, const char *b)
{
    dst[0] = '\0';
    cat(dst, n, a);
    if (a[0] != '\0')
        cat(dst, n, ".");
    cat(dst, n, b);
}

/* Shortest text that reads back as exactly v; with as_float, it always has
 * a '.' or an exponent so that libconfig reads a float. */
static void fmt_num(char *buf, size_t n, double v, int as_float)
{
    int prec = 1;
    char e[40];
    for (; prec < 17; prec++) {
        snprintf(e, sizeof e, "%.*e", prec - 1, v);
        if (strtod(e, NULL) == v)
            break;
    }
    snprintf(e, sizeof e, "%.*e", prec - 1, v);
    int x = atoi(strchr(e, 'e') ? strchr(e, 'e') + 1 : "0");
    if (!isfinite(v) || v == 0) {
        snprintf(buf, n, "%g", v);
    } else if (x >= -5 && x < 16) {
        /* plain decimals with the same significant digits: 2000, not 2e+03 */
        snprintf(buf, n, "%.*f", prec - 1 - x > 0 ? prec - 1 - x : 0, v);
    } else {
        /* 1e-09 -> 1e-9 */
        char *p = strchr(e, 'e');
        char *q = p + 1;
        size_t m = (size_t)(p - e) + 1;
        if (*q == '+')
            q++;
        else if (*q == '-')
            e[m++] = *q++;
        while (*q == '0' && q[1] != '\0')
            q++;
        memmove(e + m, q, strlen(q) + 1);
        snprintf(buf, n, "%s", e);
    }
    if (strtod(buf, NULL) != v && isfinite(v))
        snprintf(buf, n, "%.17g", v);
    if (as_float && isfinite(v) && strpbrk(buf, ".e") == NULL)
        cat(buf, n, ".0");
}

/* A user-given string quoted for a message: control characters escaped,
 * long strings cut. */
static void quote(char *dst, size_t n, const char *s)
{
    size_t j = 0;
    if (n < 8)
        return;
    dst[j++] = '"';
    for (size_t i = 0; s[i] != '\0' && j + 6 < n; i++) {
        unsigned char ch = (unsigned char)s[i];
        if (i >= 60) {
            memcpy(dst + j, "...", 3);
            j += 3;
            break;
        }
        if (ch < 0x20 || ch == 0x7f) {
            snprintf(dst + j, n - j, "\\x%02x", ch);
            j += 4;
        } else {
            dst[j++] = (char)ch;
        }
    }
    dst[j++] = '"';
    dst[j] = '\0';
}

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
static const char *closest(const char *word, const char *const *names, int n)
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

/* A schema path as the user writes it: "[]" becomes "[<index>]". */
static void concrete(char *dst, size_t n, const char *path, const char *index)
{
    dst[0] = '\0';
    for (const char *p = path; *p != '\0'; p++) {
        if (p[0] == '[' && p[1] == ']') {
            cat(dst, n, "[");
            cat(dst, n, index);
            cat(dst, n, "]");
            p++;
        } else {
            char c[2] = {*p, '\0'};
            cat(dst, n, c);
        }
    }
}

/* " (did you mean 'X'?)" for an unknown name in the group whose schema
 * path is parent and whose user path is where; "" if nothing is close. */
static void suggest_key(char *out, size_t n, const char *parent, const char *where,
                        const char *name)
{
    const char *best = NULL;
    int best_d = 1000;
    char path[KEY_MAX];
    out[0] = '\0';
    for (int i = 0; i < N_KEYS; i++) {
        if (!has_parent(schema[i].path, parent) || schema[i].kind == K_ITEM)
            continue;
        int d = distance(name, leaf(schema[i].path));
        if (near_miss(d, leaf(schema[i].path)) && d < best_d) {
            best = schema[i].path;
            best_d = d;
        }
    }
    if (best != NULL) {
        join(path, sizeof path, where, leaf(best));
    } else {
        /* the right name in the wrong group: exact first, then near misses */
        for (int i = 0; i < N_KEYS && best == NULL; i++)
            if (!has_parent(schema[i].path, parent) && strcmp(leaf(schema[i].path), name) == 0)
                best = schema[i].path;
        for (int i = 0; i < N_KEYS; i++) {
            if (best != NULL && best_d == 1000)
                break;
            if (has_parent(schema[i].path, parent) || schema[i].kind == K_ITEM)
                continue;
            /* stricter than among siblings: a typo, not a different word */
            int d = distance(name, leaf(schema[i].path));
            if (near_miss(d, leaf(schema[i].path)) &&
                (d == 1 || 3 * d <= (int)strlen(leaf(schema[i].path))) && d < best_d) {
                best = schema[i].path;
                best_d = d;
            }
        }
        if (best == NULL)
            return;
        concrete(path, sizeof path, best, "0");
    }
    snprintf(out, n, " (did you mean '%s'?)", path);
}

/* "a, b, c": the keys allowed in the group whose schema path is parent. */
static void list_keys(char *out, size_t n, const char *parent)
{
    out[0] = '\0';
    for (int i = 0; i < N_KEYS; i++) {
        if (!has_parent(schema[i].path, parent) || schema[i].kind == K_ITEM)
            continue;
        if (out[0] != '\0')
            cat(out, n, ", ");
        cat(out, n, leaf(schema[i].path));
    }
}

/* The stepper names, NULL-terminated, into names (capacity n). */
static int method_names(const char **names, int n)
{
    const anet_stepper_type *const *t = anet_stepper_types();
    int k = 0;
    for (int i = 0; t != NULL && t[i] != NULL && k < n - 2; i++)
        names[k++] = t[i]->name;
    names[k++] = "auto"; /* resolved by the simulation (sim.c) */
    names[k] = NULL;
    return k;
}

/* The values a K_ENUM, K_CHOICE or K_METHOD key allows, NULL-terminated
 * (names: room for 64, used for the stepper names). */
static const char *const *key_choices(const key *k, const char **names)
{
    if (k->kind != K_METHOD)
        return k->choices;
    method_names(names, 64);
    return names;
}

/* '"a", "b", "c"' */
static void list_choices(char *out, size_t n, const char *const *names, const char *sep)
{
    out[0] = '\0';
    for (int i = 0; names[i] != NULL; i++) {
        if (i > 0)
            cat(out, n, sep);
        cat(out, n, "\"");
        cat(out, n, names[i]);
        cat(out, n, "\"");
    }
}

/* "in [0, 1]", ">= 1", "non-zero", ... ; "" when unbounded. */
static void range_text(char *out, size_t n, const key *k)
{
    char lo[40], hi[40];
    int ints = k->kind == K_INT || k->kind == K_SEED;
    out[0] = '\0';
    if (ints) {
        snprintf(lo, sizeof lo, "%lld", (long long)k->lo);
        snprintf(hi, sizeof hi, "%lld", (long long)k->hi);
    } else {
        fmt_num(lo, sizeof lo, k->lo, 0);
        fmt_num(hi, sizeof hi, k->hi, 0);
    }
    if (k->range & R_OF_TIME)
        snprintf(hi, sizeof hi, "time");
    int has_hi = (k->range & (R_HI | R_OF_TIME)) != 0;
    if ((k->range & R_LO) && has_hi)
        snprintf(out, n, "in %c%s, %s%c", (k->range & R_LO_OPEN) ? '(' : '[', lo, hi,
                 (k->range & R_HI_OPEN) ? ')' : ']');
    else if (k->range & R_LO)
        snprintf(out, n, "%s %s", (k->range & R_LO_OPEN) ? ">" : ">=", lo);
    else if (has_hi)
        snprintf(out, n, "%s %s", (k->range & R_HI_OPEN) ? "<" : "<=", hi);
    else if (k->range & R_NONZERO)
        snprintf(out, n, "non-zero");
}

static int in_range(const key *k, double v)
{
    if ((k->range & R_LO) && ((k->range & R_LO_OPEN) ? !(v > k->lo) : !(v >= k->lo)))
        return 0;
    if ((k->range & R_HI) && ((k->range & R_HI_OPEN) ? !(v < k->hi) : !(v <= k->hi)))
        return 0;
    if ((k->range & R_NONZERO) && v == 0)
        return 0;
    return 1;
}

/* ------------------------------------------------------------------------ */
/* A growable text buffer                                                    */

typedef struct {
    char *p;
    size_t n, cap;
    int oom;
} buf;

static void buf_add(buf *b, const char *s, size_t n)
{
    if (b->oom)
        return;
    if (b->n + n + 1 > b->cap) {
        size_t cap = b->cap ? b->cap : 256;
        while (b->n + n + 1 > cap)
            cap *= 2;
        char *p = realloc(b->p, cap);
        if (p == NULL) {
            b->oom = 1;
            return;
        }
        b->p = p;
        b->cap = cap;
    }
    memcpy(b->p + b->n, s, n);
    b->n += n;
    b->p[b->n] = '\0';
}

static void buf_str(buf *b, const char *s)
{
    buf_add(b, s, strlen(s));
}

/* ------------------------------------------------------------------------ */
/* Error reports                                                             */

typedef struct {
    const char *text; /* the --set item, as given */
} origin;

typedef struct {
    const char *file; /* the scene's name in messages */
    anet_error *err;
    anet_scene *scene;
    void *item; /* the list item being read (keys not IN_SCENE go into it) */
    config_t *cfg;
} ctx;

/* Keeps a message on one line. */
static void one_line(char *s)
{
    for (; *s != '\0'; s++)
        if (*s == '\n' || *s == '\r' || *s == '\t')
            *s = ' ';
}

/* "FILE:LINE" or "--set 'K=V'" for a setting (s may be NULL). */
static void where(const ctx *c, const config_setting_t *s, char *out, size_t n)
{
    const origin *o = s ? config_setting_get_hook(s) : NULL;
    if (o != NULL)
        snprintf(out, n, "--set '%s'", o->text);
    else if (s != NULL && config_setting_source_line(s) > 0)
        snprintf(out, n, "%s:%u", c->file, (unsigned)config_setting_source_line(s));
    else
        snprintf(out, n, "%s", c->file);
}

static int report(anet_error *err, int status, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

static int report(anet_error *err, int status, const char *fmt, ...)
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
static int bad(const ctx *c, const config_setting_t *s, const char *keypath, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));

static int bad(const ctx *c, const config_setting_t *s, const char *keypath, const char *fmt, ...)
{
    char loc[ANET_PATH_MAX + 64], msg[MSG_MAX];
    va_list ap;
    where(c, s, loc, sizeof loc);
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    return report(c->err, ANET_EINPUT, "%s: %s: %s", loc, keypath, msg);
}

static const char *type_name(const config_setting_t *s)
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
static void show_value(char *out, size_t n, const config_setting_t *s)
{
    char v[96];
    switch (config_setting_type(s)) {
    case CONFIG_TYPE_INT:
    case CONFIG_TYPE_INT64:
        snprintf(out, n, " (%lld)", config_setting_get_int64(s));
        return;
    case CONFIG_TYPE_FLOAT:
        fmt_num(v, sizeof v, config_setting_get_float(s), 1);
        snprintf(out, n, " (%s)", v);
        return;
    case CONFIG_TYPE_STRING:
        quote(v, sizeof v, config_setting_get_string(s));
        snprintf(out, n, " (%s)", v);
        return;
    case CONFIG_TYPE_BOOL:
        snprintf(out, n, " (%s)", config_setting_get_bool(s) ? "true" : "false");
        return;
    default:
        out[0] = '\0';
    }
}

/* The kinds that take a number or one word: the word, the value it is
 * stored as (outside the numbers' range) and what is expected. */
typedef struct {
    const char *word;
    double value;
    const char *what;
} word_kind;

static const word_kind *word_of(key_kind kind)
{
    static const word_kind end = {"end", -1.0, "a time >= 0 or \"end\""};
    static const word_kind autov = {"auto", 0.0, "a number > 0 or \"auto\""};
    return kind == K_AUTO ? &autov : &end; /* K_TIME, and the items of K_TIMES */
}

static int is_word_kind(key_kind kind)
{
    return kind == K_TIME || kind == K_AUTO;
}

static const char *expected(key_kind kind)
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
    case K_METHOD:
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
        return word_of(kind)->what;
    }
    return "a value";
}

static int bad_type(const ctx *c, const config_setting_t *s, const char *keypath, key_kind kind)
{
    char v[128];
    show_value(v, sizeof v, s);
    return bad(c, s, keypath, "expected %s, got %s%s", expected(kind), type_name(s), v);
}

/* ------------------------------------------------------------------------ */
/* Pre-scan of the text (libconfig 1.5's integer handling, @include)         */

static int is_name_start(int ch)
{
    return isalpha(ch) || ch == '*';
}

static int is_name_char(int ch)
{
    return isalnum(ch) || ch == '*' || ch == '-' || ch == '_';
}

/* Copies text into out, rewriting integer literals that libconfig 1.5
 * would wrap. On a problem returns the 1-based line and sets *what. */
static int prescan(const char *text, size_t len, buf *out, const char **what)
{
    int line = 1;
    size_t i = 0;
    if (memchr(text, '\0', len) != NULL) {
        const char *z = memchr(text, '\0', len);
        for (const char *p = text; p < z; p++)
            line += *p == '\n';
        *what = "the file contains a NUL byte";
        return line;
    }
    while (i < len) {
        unsigned char ch = (unsigned char)text[i];
        size_t start = i;
        if (ch == '"') {
            for (i++; i < len && text[i] != '"'; i++) {
                if (text[i] == '\\' && i + 1 < len)
                    i++;
                line += text[i] == '\n';
            }
            if (i < len)
                i++;
        } else if (ch == '#' || (ch == '/' && i + 1 < len && text[i + 1] == '/')) {
            while (i < len && text[i] != '\n')
                i++;
        } else if (ch == '/' && i + 1 < len && text[i + 1] == '*') {
            for (i += 2; i < len && !(text[i] == '*' && i + 1 < len && text[i + 1] == '/'); i++)
                line += text[i] == '\n';
            i = i < len ? i + 2 : len;
        } else if (ch == '@') {
            if (strncmp(text + i, "@include", 8) == 0) {
                *what = "@include is not supported: a scene file is self-contained";
                return line;
            }
            i++;
        } else if (is_name_start(ch)) {
            while (i < len && is_name_char((unsigned char)text[i]))
                i++;
        } else if (isdigit(ch) ||
                   ((ch == '-' || ch == '+' || ch == '.') && i + 1 < len &&
                    (isdigit((unsigned char)text[i + 1]) ||
                     (text[i + 1] == '.' && i + 2 < len && isdigit((unsigned char)text[i + 2]))))) {
            size_t j = i;
            int hex = 0, is_float = 0;
            if (text[j] == '-' || text[j] == '+')
                j++;
            if (text[j] == '0' && j + 2 < len && (text[j + 1] == 'x' || text[j + 1] == 'X') &&
                isxdigit((unsigned char)text[j + 2])) {
                hex = 1;
                for (j += 2; j < len && isxdigit((unsigned char)text[j]); j++)
                    ;
            } else {
                while (j < len && isdigit((unsigned char)text[j]))
                    j++;
                if (j < len && text[j] == '.') {
                    is_float = 1;
                    for (j++; j < len && isdigit((unsigned char)text[j]); j++)
                        ;
                }
                if (j < len && (text[j] == 'e' || text[j] == 'E')) {
                    size_t e = j + 1;
                    if (e < len && (text[e] == '-' || text[e] == '+'))
                        e++;
                    if (e < len && isdigit((unsigned char)text[e])) {
                        is_float = 1;
                        for (j = e; j < len && isdigit((unsigned char)text[j]); j++)
                            ;
                    }
                }
            }
            size_t digits_end = j;
            int suffix = 0;
            if (!is_float && j < len && text[j] == 'L') {
                suffix = 1;
                j += (j + 1 < len && text[j + 1] == 'L') ? 2 : 1;
            }
            i = j;
            if (is_float || (hex && text[start] != '0'))
                goto copy;
            char lit[128];
            size_t nlit = digits_end - start;
            if (nlit >= sizeof lit) {
                nlit = sizeof lit - 1;
            }
            memcpy(lit, text + start, nlit);
            lit[nlit] = '\0';
            errno = 0;
            int too_big = 0, needs_64 = 0;
            if (hex) {
                unsigned long long u = strtoull(lit, NULL, 16);
                too_big = errno == ERANGE || u > (unsigned long long)LLONG_MAX ||
                          digits_end - start >= sizeof lit;
                needs_64 = u > 0x7fffffffULL;
            } else {
                long long v = strtoll(lit, NULL, 10);
                too_big = errno == ERANGE || digits_end - start >= sizeof lit;
                needs_64 = v > INT_MAX || v < INT_MIN;
            }
            if (too_big) {
                /* a float, which every integer key reports as out of range */
                char f[64];
                double d = 0;
                if (hex)
                    for (const char *p = lit + 2; *p != '\0'; p++)
                        d = d * 16 + (isdigit((unsigned char)*p)
                                          ? *p - '0'
                                          : tolower((unsigned char)*p) - 'a' + 10);
                else
                    d = strtod(lit, NULL);
                snprintf(f, sizeof f, "%.17g", d);
                if (strpbrk(f, ".e") == NULL)
                    cat(f, sizeof f, ".0");
                buf_str(out, f);
                continue;
            }
            if (needs_64 && !suffix) {
                buf_add(out, text + start, i - start);
                buf_str(out, "L");
                continue;
            }
        } else {
            line += ch == '\n';
            i++;
        }
    copy:
        buf_add(out, text + start, i - start);
    }
    return 0;
}

/* Reads text into a fresh libconfig tree; reports syntax errors as
 * "FILE:LINE: message". */
static int parse_text(const char *name, const char *text, size_t len, config_t *cfg,
                      anet_error *err, const char *set_item)
{
    buf b = {0};
    const char *what = NULL;
    int line = prescan(text, len, &b, &what);
    config_init(cfg);
    if (b.oom) {
        free(b.p);
        return report(err, ANET_ENOMEM, "%s: out of memory", name);
    }
    if (line > 0) {
        free(b.p);
        if (set_item)
            return report(err, ANET_EINPUT, "--set '%s': %s", set_item, what);
        return report(err, ANET_EINPUT, "%s:%d: %s", name, line, what);
    }
    int ok = config_read_string(cfg, b.p ? b.p : "");
    free(b.p);
    if (ok == CONFIG_TRUE)
        return ANET_OK;
    if (set_item != NULL)
        return ANET_EINPUT; /* the caller words it */
    /* the offending line, for context */
    int eline = config_error_line(cfg);
    const char *p = text;
    for (int l = 1; l < eline && p != NULL; l++) {
        p = memchr(p, '\n', len - (size_t)(p - text));
        if (p != NULL)
            p++;
    }
    char ctxt[96] = "";
    if (p != NULL && eline > 0) {
        while (*p == ' ' || *p == '\t')
            p++;
        size_t n = strcspn(p, "\r\n");
        if (n > 0) {
            if (n > 60)
                n = 60;
            snprintf(ctxt, sizeof ctxt, " (the line reads: %.*s%s)", (int)n, p,
                     strcspn(p, "\r\n") > 60 ? "..." : "");
        }
    }
    return report(err, ANET_EINPUT, "%s:%d: %s%s", name, eline,
                  config_error_text(cfg) ? config_error_text(cfg) : "syntax error", ctxt);
}

/* ------------------------------------------------------------------------ */
/* Validation: the tree into the struct                                      */

static int walk_group(ctx *c, const config_setting_t *g, const char *spath, const char *kpath);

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
            return bad(c, s, kpath, "the number is too large (not finite)");
        return ANET_OK;
    default:
        return bad_type(c, s, kpath, K_FLOAT);
    }
}

static int check_range(ctx *c, const config_setting_t *s, const char *kpath, const key *k, double v)
{
    char r[96], t[48];
    if (in_range(k, v))
        return ANET_OK;
    range_text(r, sizeof r, k);
    if (k->kind == K_INT || k->kind == K_SEED)
        snprintf(t, sizeof t, "%lld", (long long)v);
    else
        fmt_num(t, sizeof t, v, 0);
    return bad(c, s, kpath, "%s is out of range: must be %s", t, r);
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
            range_text(r, sizeof r, k);
            fmt_num(t, sizeof t, d, 0);
            return bad(c, s, kpath, "%s is out of range: must be %s and below 2^63", t, r);
        }
        return bad_type(c, s, kpath, k->kind);
    }
    default:
        return bad_type(c, s, kpath, k->kind);
    }
    if (!in_range(k, (double)v)) {
        range_text(r, sizeof r, k);
        return bad(c, s, kpath, "%lld is out of range: must be %s", v, r);
    }
    if (k->kind == K_INT)
        *(int *)field(base_of(c, k), k) = (int)v;
    else
        *(uint64_t *)field(base_of(c, k), k) = (uint64_t)v;
    return ANET_OK;
}

static int read_string(ctx *c, const config_setting_t *s, const char *kpath, const key *k)
{
    char q[96], allowed[512];
    const char *names[64];
    if (config_setting_type(s) != CONFIG_TYPE_STRING)
        return bad_type(c, s, kpath, k->kind);
    const char *v = config_setting_get_string(s);
    size_t n = strlen(v);
    quote(q, sizeof q, v);
    switch (k->kind) {
    case K_FILE:
        if (n == 0)
            return bad(c, s, kpath, "the file name is empty");
        if (strpbrk(v, "\n\r") != NULL)
            return bad(c, s, kpath, "the file name %s contains a newline", q);
        /* fall through */
    case K_STRING: {
        if (n >= k->size)
            return bad(c, s, kpath, "is too long (%zu characters; at most %zu)", n, k->size - 1);
        char why[256];
        if (k->check != NULL && k->check(v, why, sizeof why) != 0)
            return bad(c, s, kpath, "%s", why);
        memcpy(field(base_of(c, k), k), v, n + 1);
        return ANET_OK;
    }
    case K_ENUM:
    case K_CHOICE:
    case K_METHOD: {
        const char *const *choices = key_choices(k, names);
        for (int i = 0; choices[i] != NULL; i++) {
            if (strcmp(choices[i], v) != 0)
                continue;
            if (k->kind == K_ENUM)
                *(int *)field(base_of(c, k), k) = i;
            else if (n < k->size && (k->kind == K_CHOICE || anet_stepper_lookup(v) != NULL ||
                                     strcmp(v, "auto") == 0))
                memcpy(field(base_of(c, k), k), v, n + 1);
            else
                break;
            return ANET_OK;
        }
        list_choices(allowed, sizeof allowed, choices, ", ");
        for (int i = 0; k->later != NULL && k->later[i] != NULL; i++)
            if (strcmp(k->later[i], v) == 0)
                return bad(c, s, kpath, "%s is not available yet: only %s", q, allowed);
        const char *near = closest(v, choices, -1);
        char dym[96] = "";
        if (near != NULL)
            snprintf(dym, sizeof dym, " (did you mean '%s'?)", near);
        return bad(c, s, kpath, "unknown %s %s: must be one of %s%s", leaf(k->path), q, allowed,
                   dym);
    }
    default:
        return bad_type(c, s, kpath, k->kind);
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
    *(double *)field(base_of(c, k), k) = v;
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
            return bad(c, s, kpath, "the list of forces is empty");
        st->list = malloc((size_t)n * sizeof *st->list);
        if (st->list == NULL)
            return report(c->err, ANET_ENOMEM, "%s: out of memory", c->file);
        st->kind = ANET_FORCE_LIST;
        st->n_list = 0;
        for (int i = 0; i < n; i++) {
            const config_setting_t *e = config_setting_get_elem(s, (unsigned)i);
            snprintf(idx, sizeof idx, "[%d]", i);
            join(ip, sizeof ip, kpath, idx);
            if (!config_setting_is_number(e))
                return bad(c, e, ip, "expected a number, got %s", type_name(e));
            int rc = get_number(c, e, ip, &st->list[i]);
            if (rc != ANET_OK)
                return rc;
            st->n_list = i + 1;
        }
        return ANET_OK;
    }
    if (type != CONFIG_TYPE_GROUP)
        return bad_type(c, s, kpath, K_FORCE);
    st->kind = ANET_FORCE_SWEEP;
    for (int i = 0; i < N_KEYS; i++)
        if (has_parent(schema[i].path, k->path))
            *(double *)field(st, &schema[i]) = NAN;
    int rc = walk_group(c, s, k->path, kpath);
    if (rc != ANET_OK)
        return rc;
    for (int i = 0; i < N_KEYS; i++)
        if (has_parent(schema[i].path, k->path) && (schema[i].range & R_REQUIRED) &&
            isnan(*(double *)field(st, &schema[i])))
            return bad(c, s, kpath, "missing key '%s' (a sweep needs from, to and step)",
                       leaf(schema[i].path));
    double count = fabs(st->to - st->from) / fabs(st->step);
    if (count >= SWEEP_MAX)
        return bad(c, s, kpath, "the sweep has %.0f values (at most %d)", floor(count) + 2,
                   SWEEP_MAX);
    return ANET_OK;
}

/* One value of a word kind (K_TIME, an item of K_TIMES, K_AUTO) from e: a
 * number in k's range, or the kind's word. */
static int get_word_number(ctx *c, const config_setting_t *e, const char *kpath, const key *k,
                           double *v)
{
    const word_kind *w = word_of(k->kind);
    if (config_setting_type(e) == CONFIG_TYPE_STRING) {
        const char *s = config_setting_get_string(e);
        if (strcmp(s, w->word) != 0) {
            char q[96], dym[96] = "";
            quote(q, sizeof q, s);
            if (closest(s, &w->word, 1) != NULL)
                snprintf(dym, sizeof dym, " (did you mean '%s'?)", w->word);
            return bad(c, e, kpath, "expected %s, got %s%s", w->what, q, dym);
        }
        *v = w->value;
        return ANET_OK;
    }
    if (!config_setting_is_number(e))
        return bad(c, e, kpath, "expected %s, got %s", w->what, type_name(e));
    int rc = get_number(c, e, kpath, v);
    if (rc != ANET_OK)
        return rc;
    if (!in_range(k, *v)) {
        char t[48], r[96];
        fmt_num(t, sizeof t, *v, 0);
        range_text(r, sizeof r, k);
        return bad(c, e, kpath, "%s is out of range: must be %s or \"%s\"", t, r, w->word);
    }
    return ANET_OK;
}

static int read_word_number(ctx *c, const config_setting_t *s, const char *kpath, const key *k)
{
    double v = 0;
    int rc = get_word_number(c, s, kpath, k, &v);
    if (rc == ANET_OK)
        *(double *)field(base_of(c, k), k) = v;
    return rc;
}

static int read_bool(ctx *c, const config_setting_t *s, const char *kpath, const key *k)
{
    if (config_setting_type(s) != CONFIG_TYPE_BOOL)
        return bad_type(c, s, kpath, k->kind);
    *(int *)field(base_of(c, k), k) = config_setting_get_bool(s) ? 1 : 0;
    return ANET_OK;
}

static int read_times(ctx *c, const config_setting_t *s, const char *kpath, const key *k)
{
    anet_scene_state *state = field(c->scene, k);
    int type = config_setting_type(s);
    int n = 1, single = 1;
    char ip[KEY_MAX], idx[16];
    if (type == CONFIG_TYPE_ARRAY || type == CONFIG_TYPE_LIST) {
        n = config_setting_length(s);
        single = 0;
    } else if (!config_setting_is_number(s) && type != CONFIG_TYPE_STRING) {
        return bad_type(c, s, kpath, K_TIMES);
    }
    if (n == 0)
        return bad(c, s, kpath, "the list of times is empty (give times or \"end\")");
    if (n > ANET_MAX_STATE_TIMES)
        return bad(c, s, kpath, "too many times (%d; at most %d)", n, ANET_MAX_STATE_TIMES);
    for (int i = 0; i < n; i++) {
        const config_setting_t *e = single ? s : config_setting_get_elem(s, (unsigned)i);
        double v = 0;
        snprintf(idx, sizeof idx, "[%d]", i);
        if (single)
            snprintf(ip, sizeof ip, "%s", kpath);
        else
            join(ip, sizeof ip, kpath, idx);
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
    void *f = field(base, k);
    switch (k->kind) {
    case K_INT:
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
    case K_METHOD:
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
    for (int i = 0; i < N_KEYS; i++)
        if (schema[i].in == in && schema[i].kind != K_GROUP && schema[i].kind != K_LIST &&
            schema[i].kind != K_ITEM)
            set_default(base, &schema[i]);
}

/* The setting to blame when a check that spans two keys fails: `main`, the
 * key the message is about, unless only `other` came from a --set (or main
 * is not in the tree). */
static const config_setting_t *blame_of(const config_setting_t *main, const config_setting_t *other)
{
    if (other != NULL && config_setting_get_hook(other) != NULL &&
        (main == NULL || config_setting_get_hook(main) == NULL))
        return other;
    return main != NULL ? main : other;
}

/* After a stage is read: time-relative defaults and bounds. */
static int stage_finish(ctx *c, const config_setting_t *item, const char *kpath)
{
    anet_scene_stage *st = c->item;
    for (int i = 0; i < N_KEYS; i++) {
        const key *k = &schema[i];
        if (k->in != IN_STAGE || !(k->range & R_OF_TIME))
            continue;
        double *v = field(st, k);
        if (isnan(*v)) {
            *v = k->def * st->time;
            continue;
        }
        if (*v <= st->time)
            continue;
        const config_setting_t *sv = item ? config_setting_get_member(item, leaf(k->path)) : NULL;
        const config_setting_t *stime = item ? config_setting_get_member(item, "time") : NULL;
        const config_setting_t *blame = blame_of(sv, stime);
        char kp[KEY_MAX], t[48], tt[48], r[96];
        join(kp, sizeof kp, kpath, leaf(k->path));
        fmt_num(t, sizeof t, *v, 0);
        fmt_num(tt, sizeof tt, st->time, 0);
        range_text(r, sizeof r, k);
        return bad(c, blame, kp, "%s is out of range: must be %s (time = %s)", t, r, tt);
    }
    return ANET_OK;
}

/* A list of groups of the scene: where its items live, its bounds, and the
 * hooks that make one list differ from another. Its key in the schema is a
 * K_LIST whose `items` indexes this table; the keys of an item are
 * "LIST.[].KEY" with `in` the same index. Lists hang off the scene (not off
 * a list item). A list whose items have a K_FILE key is a list of images:
 * no two images of the scene may share a file (image_files_check). */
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

static const list_desc lists[N_IN] = {
    [IN_STAGE] = {.what = "the protocol",
                  .noun = "stage",
                  .items_off = offsetof(anet_scene, stages),
                  .count_off = offsetof(anet_scene, n_stages),
                  .item_size = sizeof(anet_scene_stage),
                  .line_off = offsetof(anet_scene_stage, line),
                  .min = 1,
                  .max = ANET_MAX_STAGES,
                  .too_few = "the protocol is empty: give at least one stage, e.g. "
                             "( { time = 2000.0; } )",
                  .n_default = 1,
                  .finish = stage_finish},
    [IN_SNAPSHOT] = {.what = "outputs.snapshot",
                     .noun = "snapshot",
                     .items_off = offsetof(anet_scene, snapshots),
                     .count_off = offsetof(anet_scene, n_snapshots),
                     .item_size = sizeof(anet_scene_snapshot),
                     .line_off = offsetof(anet_scene_snapshot, line),
                     .min = 0,
                     .max = ANET_MAX_SNAPSHOTS,
                     .n_default = 0},
    [IN_HEATMAP] = {.what = "outputs.heatmap",
                    .noun = "heat map",
                    .items_off = offsetof(anet_scene, heatmaps),
                    .count_off = offsetof(anet_scene, n_heatmaps),
                    .item_size = sizeof(anet_scene_heatmap),
                    .line_off = offsetof(anet_scene_heatmap, line),
                    .min = 0,
                    .max = ANET_MAX_HEATMAPS,
                    .n_default = 0},
};

static int *list_count(anet_scene *sc, const list_desc *l)
{
    return (int *)((char *)sc + l->count_off);
}

static const int *list_count_c(const anet_scene *sc, const list_desc *l)
{
    return (const int *)((const char *)sc + l->count_off);
}

static void *list_item(anet_scene *sc, const list_desc *l, int i)
{
    return (char *)sc + l->items_off + (size_t)i * l->item_size;
}

static const void *list_item_c(const anet_scene *sc, const list_desc *l, int i)
{
    return (const char *)sc + l->items_off + (size_t)i * l->item_size;
}

/* Item i of list l, cleared to its defaults; becomes the current item. */
static void *item_defaults(ctx *c, const list_desc *l, int i)
{
    c->item = list_item(c->scene, l, i);
    memset(c->item, 0, l->item_size);
    set_defaults(c->item, (int)(l - lists));
    return c->item;
}

/* The item keys without a default (R_REQUIRED) must be in the item group e,
 * whose schema path is spath and user path kpath. */
static int check_required(ctx *c, const config_setting_t *e, const char *spath, const char *kpath)
{
    for (int i = 0; i < N_KEYS; i++)
        if (has_parent(schema[i].path, spath) && (schema[i].range & R_REQUIRED) &&
            config_setting_get_member(e, leaf(schema[i].path)) == NULL)
            return bad(c, e, kpath, "missing key '%s' (it has no default)", leaf(schema[i].path));
    return ANET_OK;
}

static int read_list(ctx *c, const config_setting_t *s, const char *kpath, const key *k)
{
    const list_desc *l = &lists[k->items];
    int type = config_setting_type(s);
    char ip[KEY_MAX], idx[16], item_path[KEY_MAX];
    if (type != CONFIG_TYPE_LIST && !(type == CONFIG_TYPE_ARRAY && config_setting_length(s) == 0))
        return bad_type(c, s, kpath, K_LIST);
    int n = config_setting_length(s);
    if (n < l->min)
        return bad(c, s, kpath, "%s", l->too_few);
    if (n > l->max)
        return bad(c, s, kpath, "too many %ss (%d; at most %d)", l->noun, n, l->max);
    join(item_path, sizeof item_path, k->path, "[]");
    int *count = list_count(c->scene, l);
    *count = 0;
    for (int i = 0; i < n; i++) {
        const config_setting_t *e = config_setting_get_elem(s, (unsigned)i);
        snprintf(idx, sizeof idx, "[%d]", i);
        join(ip, sizeof ip, kpath, idx);
        void *item = item_defaults(c, l, i);
        *count = i + 1;
        if (config_setting_type(e) != CONFIG_TYPE_GROUP)
            return bad_type(c, e, ip, K_ITEM);
        *(int *)((char *)item + l->line_off) =
            config_setting_get_hook(e) ? 0 : (int)config_setting_source_line(e);
        int rc = walk_group(c, e, item_path, ip);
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
            return bad_type(c, s, kpath, k->kind);
        if (k->kind == K_OUTPUT)
            *(int *)field(c->scene, k) = 1;
        return walk_group(c, s, k->path, kpath);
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
    case K_METHOD:
        return read_string(c, s, kpath, k);
    case K_FORCE:
        return read_force(c, s, kpath, k);
    case K_TIMES:
        return read_times(c, s, kpath, k);
    case K_TIME:
    case K_AUTO:
        return read_word_number(c, s, kpath, k);
    }
    return ANET_OK;
}

/* Reads every setting of group g, whose schema path is spath ("" for the
 * top level) and user path kpath. */
static int walk_group(ctx *c, const config_setting_t *g, const char *spath, const char *kpath)
{
    int n = config_setting_length(g);
    for (int i = 0; i < n; i++) {
        const config_setting_t *s = config_setting_get_elem(g, (unsigned)i);
        const char *name = config_setting_name(s);
        char sp[KEY_MAX], kp[KEY_MAX];
        join(sp, sizeof sp, spath, name);
        join(kp, sizeof kp, kpath, name);
        const key *k = find_key(sp);
        if (k == NULL || k->kind == K_ITEM) {
            char dym[KEY_MAX + 32], keys[512];
            suggest_key(dym, sizeof dym, spath, kpath, name);
            if (dym[0] != '\0')
                return bad(c, s, kp, "unknown key%s", dym);
            list_keys(keys, sizeof keys, spath);
            return bad(c, s, kp, "unknown key (known keys here: %s)", keys);
        }
        int rc = read_setting(c, s, kp, k);
        if (rc != ANET_OK)
            return rc;
    }
    return ANET_OK;
}

/* Every default of the scene; each list with its default items. */
static void scene_defaults(ctx *c)
{
    set_defaults(c->scene, IN_SCENE);
    for (int i = 0; i < N_KEYS; i++) {
        if (schema[i].kind != K_LIST)
            continue;
        const list_desc *l = &lists[schema[i].items];
        char ip[KEY_MAX];
        *list_count(c->scene, l) = l->n_default;
        for (int j = 0; j < l->n_default; j++) {
            snprintf(ip, sizeof ip, "%s.[%d]", schema[i].path, j);
            item_defaults(c, l, j);
            if (l->finish != NULL)
                l->finish(c, NULL, ip); /* no setting: cannot fail */
        }
        c->item = NULL;
    }
}

/* The sheet's size: rows*cols in [2, 10^7]. */
static int network_check(ctx *c)
{
    const anet_scene_network *nw = &c->scene->network;
    long long nodes = (long long)nw->rows * nw->cols;
    if (nodes >= 2 && nodes <= 10000000)
        return ANET_OK;
    const config_setting_t *rows = config_lookup(c->cfg, "network.rows");
    const config_setting_t *cols = config_lookup(c->cfg, "network.cols");
    const config_setting_t *blame = blame_of(cols, rows);
    return bad(c, blame, blame == rows ? "network.rows" : "network.cols",
               "rows*cols = %lld is out of range: must be in [2, 10^7]", nodes);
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
        fmt_num(t, sizeof t, mv->to, 0);
        fmt_num(f, sizeof f, mv->from, 0);
        return bad(c,
                   blame_of(config_lookup(c->cfg, "outputs.movie.to"),
                            config_lookup(c->cfg, "outputs.movie.from")),
                   "outputs.movie.to", "%s is out of range: must be >= from or \"end\" (from = %s)",
                   t, f);
    }
    return ANET_OK;
}

/* One image the run writes: an item of a list of images, or the movie. */
typedef struct {
    int list;                        /* its list (an index of `lists`); IN_SCENE: the movie */
    int index;                       /* its index in the list */
    const char *file;                /* its file */
    char owner[KEY_MAX];             /* "outputs.snapshot.[0]", "outputs.movie" */
    const char *noun;                /* "snapshot", "movie" */
    const config_setting_t *setting; /* its file in the tree; NULL: the default */
} image;

/* The K_FILE key of the items of list l; NULL if they are not images. */
static const key *item_file_key(int l)
{
    for (int i = 0; i < N_KEYS; i++)
        if (schema[i].in == l && schema[i].kind == K_FILE)
            return &schema[i];
    return NULL;
}

/* The schema path of list l ("outputs.snapshot"). */
static const char *list_path(int l)
{
    for (int i = 0; i < N_KEYS; i++)
        if (schema[i].kind == K_LIST && schema[i].items == l)
            return schema[i].path;
    return "?";
}

/* Image k of the scene (from 0): the items of the lists of images, in the
 * order of `lists`, then the movie if it is on. Returns 0 past the last one.
 * With full, also the owner, noun and setting (for a message). */
static int image_at(const ctx *c, int k, int full, image *im)
{
    const anet_scene *sc = c->scene;
    for (int l = 0; l < N_IN; l++) {
        const key *fk = l == IN_SCENE ? NULL : item_file_key(l);
        int n = fk != NULL ? *list_count_c(sc, &lists[l]) : 0;
        if (k >= n) {
            k -= n;
            continue;
        }
        im->list = l;
        im->index = k;
        im->file = cfield(list_item_c(sc, &lists[l], k), fk);
        if (full) {
            const config_setting_t *list = config_lookup(c->cfg, list_path(l));
            const config_setting_t *item =
                list != NULL ? config_setting_get_elem(list, (unsigned)k) : NULL;
            snprintf(im->owner, sizeof im->owner, "%s.[%d]", list_path(l), k);
            im->noun = lists[l].noun;
            im->setting = item != NULL ? config_setting_get_member(item, leaf(fk->path)) : NULL;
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
            const image *at = blame_of(b.setting, a.setting) == b.setting ? &b : &a;
            const image *other = at == &b ? &a : &b;
            char kp[KEY_MAX], q[96], why[96];
            join(kp, sizeof kp, at->owner, "file");
            quote(q, sizeof q, at->file);
            if (a.list == IN_SCENE || b.list == IN_SCENE)
                snprintf(why, sizeof why, "the movie needs a file of its own");
            else
                snprintf(why, sizeof why, "each %s needs a file of its own", at->noun);
            return bad(c, at->setting, kp, "%s is also the file of %s%s: %s", q, other->owner,
                       other->setting == NULL ? " (its default)" : "", why);
        }
    return ANET_OK;
}

/* Checks that span several keys. */
static int cross_checks(ctx *c)
{
    int rc = network_check(c);
    if (rc == ANET_OK)
        rc = movie_check(c);
    return rc != ANET_OK ? rc : image_files_check(c);
}

/* ------------------------------------------------------------------------ */
/* --set                                                                     */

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
    return k == K_STRING || k == K_FILE || k == K_ENUM || k == K_CHOICE || k == K_METHOD;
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
        return report(c->err, ANET_EINPUT, "--set '%s': %s: %s", o->text, kpath, msg);
    return report(c->err, ANET_EINPUT, "--set '%s': %s", o->text, msg);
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

/* The --set VALUE as a setting "value" of tmp; literal strings for string
 * keys that do not parse as one. */
static int parse_value(ctx *c, const origin *o, const char *kpath, const key *k, const char *value,
                       config_t *tmp, config_setting_t **out)
{
    buf doc = {0};
    anet_error perr;
    anet_error_reset(&perr);
    buf_str(&doc, "value = ");
    buf_str(&doc, value);
    buf_str(&doc, "\n;");
    if (doc.oom) {
        free(doc.p);
        return report(c->err, ANET_ENOMEM, "--set '%s': out of memory", o->text);
    }
    int rc = parse_text("--set", doc.p, doc.n, tmp, &perr, o->text);
    free(doc.p);
    config_setting_t *root = config_root_setting(tmp);
    config_setting_t *v = NULL;
    if (rc == ANET_OK && config_setting_length(root) == 1)
        v = config_setting_get_member(root, "value");
    if (rc == ANET_ENOMEM)
        return report(c->err, rc, "%s", perr.text);
    if (rc == ANET_EINPUT && perr.text[0] != '\0' && !is_string_kind(k->kind))
        return report(c->err, rc, "%s", perr.text);
    char why[160] = "";
    if (v == NULL && rc == ANET_EINPUT && config_error_text(tmp) != NULL)
        snprintf(why, sizeof why, "%s; ", config_error_text(tmp));
    /* a bare word where a string is expected, or for a word kind ("end", "auto") */
    if ((is_string_kind(k->kind) && (v == NULL || config_setting_type(v) != CONFIG_TYPE_STRING)) ||
        (is_word_kind(k->kind) && v == NULL && rc == ANET_EINPUT && perr.text[0] == '\0')) {
        config_destroy(tmp);
        config_init(tmp);
        v = config_setting_add(config_root_setting(tmp), "value", CONFIG_TYPE_STRING);
        if (v == NULL || config_setting_set_string(v, value) != CONFIG_TRUE)
            return report(c->err, ANET_ENOMEM, "--set '%s': out of memory", o->text);
    }
    if (v == NULL) {
        char q[96];
        quote(q, sizeof q, value);
        return set_fail(c, o, kpath, "cannot read the value %s (%sexpected %s)", q, why,
                        expected(k->kind));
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

/* "protocol and outputs.snapshot": the lists, which take an index [N]. */
static void list_names(char *out, size_t n)
{
    int total = 0, k = 0;
    for (int i = 0; i < N_KEYS; i++)
        total += schema[i].kind == K_LIST;
    out[0] = '\0';
    for (int i = 0; i < N_KEYS; i++) {
        if (schema[i].kind != K_LIST)
            continue;
        if (k > 0)
            cat(out, n, k + 1 == total ? " and " : ", ");
        cat(out, n, schema[i].path);
        k++;
    }
}

static int apply_set(ctx *c, config_t *cfg, origin *o)
{
    const char *item = o->text;
    const char *eq = strchr(item, '=');
    component comp[MAX_COMPONENTS];
    int n = 0;
    const key *ks[MAX_COMPONENTS];
    char spath[KEY_MAX] = "", kpaths[MAX_COMPONENTS][KEY_MAX];
    if (eq == NULL)
        return set_fail(c, o, NULL, "expected KEY=VALUE");
    const char *kb = item, *ke = eq;
    while (kb < ke && isspace((unsigned char)*kb))
        kb++;
    while (ke > kb && isspace((unsigned char)ke[-1]))
        ke--;
    if (kb == ke)
        return set_fail(c, o, NULL, "expected KEY=VALUE");
    if (split_key(kb, (size_t)(ke - kb), comp, &n) != 0)
        return set_fail(c, o, NULL,
                        "expected KEY=VALUE with KEY a dotted path such as activity.force or "
                        "protocol.[0].time");

    /* the key against the schema */
    for (int i = 0; i < n; i++) {
        const char *parent_k = i > 0 ? kpaths[i - 1] : "";
        char idx[24];
        const key *up = i > 0 ? ks[i - 1] : NULL;
        if (comp[i].index >= 0) {
            snprintf(idx, sizeof idx, "[%ld]", comp[i].index);
            join(kpaths[i], KEY_MAX, parent_k, idx);
            if (up == NULL || up->kind != K_LIST) {
                char names[256];
                list_names(names, sizeof names);
                return set_fail(c, o, kpaths[i], "an index [N] applies only to %s", names);
            }
            cat(spath, sizeof spath, ".[]");
            ks[i] = find_key(spath);
            continue;
        }
        join(kpaths[i], KEY_MAX, parent_k, comp[i].name);
        char sp[KEY_MAX];
        join(sp, sizeof sp, spath, comp[i].name);
        ks[i] = find_key(sp);
        if (up != NULL && up->kind != K_GROUP && up->kind != K_OUTPUT && up->kind != K_ITEM &&
            up->kind != K_FORCE && up->kind != K_LIST)
            return set_fail(c, o, kpaths[i], "unknown key (%s is a value, not a group)", parent_k);
        if (ks[i] == NULL || ks[i]->kind == K_ITEM) {
            char dym[KEY_MAX + 32];
            suggest_key(dym, sizeof dym, spath, parent_k, comp[i].name);
            return set_fail(c, o, kpaths[i], "unknown key%s", dym);
        }
        snprintf(spath, sizeof spath, "%s", sp);
    }
    const key *target = ks[n - 1];

    config_t tmp;
    config_setting_t *value = NULL;
    int rc = parse_value(c, o, kpaths[n - 1], target, eq + 1, &tmp, &value);
    if (rc != ANET_OK) {
        config_destroy(&tmp);
        return rc;
    }
    if (target->kind == K_ITEM && config_setting_type(value) != CONFIG_TYPE_GROUP) {
        char v[128];
        show_value(v, sizeof v, value);
        rc = set_fail(c, o, kpaths[n - 1], "expected %s, got %s%s", expected(K_ITEM),
                      type_name(value), v);
        goto done;
    }

    /* walk the tree, creating what is missing */
    config_setting_t *cur = config_root_setting(cfg);
    for (int i = 0; i < n; i++) {
        int last = i == n - 1;
        config_setting_t *next;
        if (comp[i].index >= 0) {
            long len = config_setting_length(cur);
            const list_desc *l = &lists[ks[i - 1]->items];
            if (comp[i].index > len) {
                rc = set_fail(c, o, kpaths[i],
                              "index out of range: %s has %ld %s%s (use [%ld] to append one)",
                              l->what, len, l->noun, len == 1 ? "" : "s", len);
                goto done;
            }
            if (comp[i].index == len) {
                next = last ? copy_setting(cur, NULL, value)
                            : config_setting_add(cur, NULL, CONFIG_TYPE_GROUP);
                if (next == NULL)
                    goto oom;
                mark(next, o);
            } else {
                next = config_setting_get_elem(cur, (unsigned)comp[i].index);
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
            if (config_setting_get_member(cur, comp[i].name) != NULL)
                config_setting_remove(cur, comp[i].name);
            next = copy_setting(cur, comp[i].name, value);
            if (next == NULL)
                goto oom;
            mark(next, o);
        } else {
            next = config_setting_get_member(cur, comp[i].name);
            if (next == NULL) {
                int type = ks[i]->kind == K_LIST ? CONFIG_TYPE_LIST : CONFIG_TYPE_GROUP;
                next = config_setting_add(cur, comp[i].name, type);
                if (next == NULL)
                    goto oom;
                /* a list starts as its default (the protocol: one stage), so that
                 * protocol.[0].x works without one */
                for (int j = 0; type == CONFIG_TYPE_LIST && j < lists[ks[i]->items].n_default; j++)
                    if (config_setting_add(next, NULL, CONFIG_TYPE_GROUP) == NULL)
                        goto oom;
                mark(next, o);
            }
        }
        if (!last && !holds(next, ks[i]->kind)) {
            char loc[ANET_PATH_MAX + 64];
            where(c, next, loc, sizeof loc);
            rc = set_fail(c, o, kpaths[i],
                          "cannot set a key inside it: it is %s at %s; set it as a whole",
                          type_name(next), loc);
            goto done;
        }
        cur = next;
    }
    rc = ANET_OK;
done:
    config_destroy(&tmp);
    return rc;
oom:
    config_destroy(&tmp);
    return report(c->err, ANET_ENOMEM, "--set '%s': out of memory", o->text);
}

/* ------------------------------------------------------------------------ */
/* Loading                                                                   */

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

const char *anet_scene_switching_name(anet_switching_kind k)
{
    return (unsigned)k < sizeof switching_names / sizeof *switching_names - 1 ? switching_names[k]
                                                                              : "?";
}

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
        report(err, ANET_EIO, "%s: cannot read: %s", path, strerror(errno));
        return NULL;
    }
    for (;;) {
        size_t got = fread(chunk, 1, sizeof chunk, f);
        buf_add(&b, chunk, got);
        if (got < sizeof chunk)
            break;
    }
    int failed = ferror(f);
    int e = errno;
    fclose(f);
    if (failed) {
        free(b.p);
        report(err, ANET_EIO, "%s: cannot read: %s", path, strerror(e));
        return NULL;
    }
    if (b.oom) {
        free(b.p);
        report(err, ANET_ENOMEM, "%s: out of memory", path);
        return NULL;
    }
    if (b.p == NULL)
        buf_add(&b, "", 0);
    if (b.oom) {
        report(err, ANET_ENOMEM, "%s: out of memory", path);
        return NULL;
    }
    *len = b.n;
    return b.p;
}

anet_scene *anet_scene_load(const char *path, const char *const *sets, int n_sets, anet_error *err)
{
    anet_error local;
    config_t cfg;
    int have_cfg = 0;
    char *text = NULL;
    origin *origins = NULL;
    size_t len = 0;
    anet_scene *sc = NULL;
    ctx c = {0};
    if (err == NULL) {
        err = &local;
        anet_error_reset(err);
    }
    c.err = err;
    c.file = path ? path : DEFAULT_SOURCE;
    if (sets == NULL)
        n_sets = 0;
    if (path != NULL) {
        text = read_file(path, &len, err);
        if (text == NULL)
            return NULL;
    }
    const char *src = text ? text : default_text;
    if (text == NULL)
        len = strlen(default_text);

    sc = calloc(1, sizeof *sc);
    if (sc == NULL || (n_sets > 0 && (origins = calloc((size_t)n_sets, sizeof *origins)) == NULL)) {
        report(err, ANET_ENOMEM, "%s: out of memory", c.file);
        goto fail;
    }
    c.scene = sc;
    snprintf(sc->source, sizeof sc->source, "%s", c.file);
    scene_defaults(&c);

    have_cfg = 1;
    if (parse_text(c.file, src, len, &cfg, err, NULL) != ANET_OK)
        goto fail;
    c.cfg = &cfg;
    for (int i = 0; i < n_sets; i++) {
        origins[i].text = sets[i] ? sets[i] : "";
        if (apply_set(&c, &cfg, &origins[i]) != ANET_OK)
            goto fail;
    }
    if (walk_group(&c, config_root_setting(&cfg), "", "") != ANET_OK)
        goto fail;
    if (cross_checks(&c) != ANET_OK)
        goto fail;
    config_destroy(&cfg);
    free(origins);
    free(text);
    return sc;
fail:
    if (have_cfg)
        config_destroy(&cfg);
    free(origins);
    free(text);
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

/* ------------------------------------------------------------------------ */
/* Writing                                                                   */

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
    fmt_num(t, sizeof t, v, 1);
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

static void write_key(FILE *out, const key *k, int depth, const anet_scene *sc, const void *item)
{
    const void *base = k->in != IN_SCENE ? item : (const void *)sc;
    const anet_scene_stage *st = k->in == IN_STAGE ? item : NULL;
    const char *name = leaf(k->path);
    switch (k->kind) {
    case K_ITEM:
        return;
    case K_OUTPUT:
        if (!*(const int *)cfield(base, k))
            return;
        /* fall through */
    case K_GROUP:
        indent(out, depth);
        fprintf(out, "%s = {\n", name);
        write_group(out, k->path, depth + 1, sc, item);
        indent(out, depth);
        fputs("};\n", out);
        return;
    case K_LIST: {
        const list_desc *l = &lists[k->items];
        int n = *list_count_c(sc, l);
        char item_path[KEY_MAX];
        if (n == 0)
            return; /* a list that may be empty: absent means none */
        join(item_path, sizeof item_path, k->path, "[]");
        indent(out, depth);
        fprintf(out, "%s = (\n", name);
        for (int i = 0; i < n; i++) {
            indent(out, depth + 1);
            fputs("{\n", out);
            write_group(out, item_path, depth + 2, sc, list_item_c(sc, l, i));
            indent(out, depth + 1);
            fputs(i + 1 < n ? "},\n" : "}\n", out);
        }
        indent(out, depth);
        fputs(");\n", out);
        return;
    }
    default:
        break;
    }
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
        fprintf(out, "%d", *(const int *)cfield(base, k));
        break;
    case K_SEED:
        write_seed(out, *(const uint64_t *)cfield(base, k));
        break;
    case K_FLOAT:
        write_float(out, *(const double *)cfield(base, k));
        break;
    case K_BOOL:
        fputs(*(const int *)cfield(base, k) ? "true" : "false", out);
        break;
    case K_STRING:
    case K_FILE:
    case K_CHOICE:
    case K_METHOD:
        write_string(out, cfield(base, k));
        break;
    case K_ENUM: {
        int v = *(const int *)cfield(base, k);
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
        const anet_scene_state *state = cfield(base, k);
        fputs("( ", out);
        for (int i = 0; i < state->n_at; i++) {
            if (i > 0)
                fputs(", ", out);
            write_word_number(out, word_of(K_TIMES), state->at[i]);
        }
        fputs(" )", out);
        break;
    }
    case K_TIME:
    case K_AUTO:
        write_word_number(out, word_of(k->kind), *(const double *)cfield(base, k));
        break;
    default:
        break;
    }
    fputs(";\n", out);
}

static void write_group(FILE *out, const char *parent, int depth, const anet_scene *sc,
                        const void *item)
{
    for (int i = 0; i < N_KEYS; i++)
        if (has_parent(schema[i].path, parent))
            write_key(out, &schema[i], depth, sc, item);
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

/* ------------------------------------------------------------------------ */
/* The protocol's force values                                               */

/* Decimals (at most 12) that represent |x| to 1e-9. */
static int decimals(double x)
{
    x = fabs(x);
    for (int d = 0; d < 12; d++) {
        double p = pow(10.0, d);
        if (fabs(round(x * p) / p - x) <= 1e-9)
            return d;
    }
    return 12;
}

static double round_to(double v, int d)
{
    double p = pow(10.0, d);
    double r = round(v * p) / p;
    return r == 0 ? 0.0 : r; /* no -0 */
}

/* The values of stage st into out (NULL: count only); returns the count. */
static long stage_values(const anet_scene *sc, const anet_scene_stage *st, double *out)
{
    switch (st->kind) {
    case ANET_FORCE_DEFAULT:
        if (out)
            out[0] = sc->activity.force;
        return 1;
    case ANET_FORCE_VALUE:
        if (out)
            out[0] = st->value;
        return 1;
    case ANET_FORCE_LIST:
        if (out)
            memcpy(out, st->list, (size_t)st->n_list * sizeof *out);
        return st->n_list;
    case ANET_FORCE_SWEEP:
        break;
    }
    double span = st->to - st->from;
    double step = fabs(st->step);
    if (!(step > 0) || span == 0) {
        if (out)
            out[0] = st->from;
        return 1;
    }
    double s = span > 0 ? step : -step;
    int d = decimals(st->step);
    int dfrom = decimals(st->from);
    if (dfrom > d)
        d = dfrom;
    long m = (long)floor(fabs(span) / step + 1e-9);
    long count = m + 1;
    double tol = 1e-9 * (step > 1 ? step : 1);
    double last = round_to(st->from + (double)m * s, d);
    if (fabs(last - st->to) > tol)
        count++; /* `to` is not on the grid: it ends the sweep */
    if (out) {
        for (long k = 0; k <= m; k++)
            out[k] = round_to(st->from + (double)k * s, d);
        out[count - 1] = st->to;
    }
    return count;
}

int anet_scene_forces(const anet_scene *scene, double **forces, int **stage_of, int *n)
{
    long total = 0;
    double *f = NULL, *tmp = NULL;
    int *so = NULL;
    *forces = NULL;
    *stage_of = NULL;
    *n = 0;
    long most = 1;
    for (int i = 0; i < scene->n_stages; i++) {
        long c = stage_values(scene, &scene->stages[i], NULL);
        total += c;
        if (c > most)
            most = c;
    }
    f = malloc((size_t)(total > 0 ? total : 1) * sizeof *f);
    so = malloc((size_t)(total > 0 ? total : 1) * sizeof *so);
    tmp = malloc((size_t)most * sizeof *tmp);
    if (f == NULL || so == NULL || tmp == NULL) {
        free(f);
        free(so);
        free(tmp);
        return ANET_ENOMEM;
    }
    long k = 0;
    for (int i = 0; i < scene->n_stages; i++) {
        long c = stage_values(scene, &scene->stages[i], tmp);
        long first = 0;
        /* a stage starting where the previous one ended does not repeat the
         * value, unless it is all the stage has */
        if (k > 0 && c > 1 && tmp[0] == f[k - 1])
            first = 1;
        for (long j = first; j < c; j++) {
            f[k] = tmp[j];
            so[k] = i;
            k++;
        }
    }
    free(tmp);
    *forces = f;
    *stage_of = so;
    *n = (int)k;
    return ANET_OK;
}

/* ------------------------------------------------------------------------ */
/* The Markdown reference                                                    */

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
        const key *k = find_key(out);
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
    case K_METHOD:
        return "string";
    case K_FORCE:
        return "number, list or group";
    case K_TIMES:
        return "list";
    case K_TIME:
    case K_AUTO:
        return "number or string";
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

static void reference_row(FILE *out, const key *k)
{
    char path[KEY_MAX], def[128], allowed[640], r[96];
    const char *names[64];
    concrete(path, sizeof path, k->path, "i");
    if (k->shown != NULL) {
        snprintf(def, sizeof def, "%s", k->shown);
    } else {
        char t[64];
        switch (k->kind) {
        case K_INT:
        case K_SEED:
            snprintf(def, sizeof def, "`%lld`", (long long)k->def);
            break;
        case K_FLOAT:
            fmt_num(t, sizeof t, k->def, 1);
            snprintf(def, sizeof def, "`%s`", t);
            break;
        case K_BOOL:
            snprintf(def, sizeof def, "`%s`", k->def != 0 ? "true" : "false");
            break;
        default:
            snprintf(def, sizeof def, "`\"%s\"`", k->sdef ? k->sdef : "");
        }
    }
    allowed[0] = '\0';
    switch (k->kind) {
    case K_INT:
    case K_SEED:
    case K_FLOAT:
        range_text(r, sizeof r, k);
        cat(allowed, sizeof allowed, r[0] ? r : "finite");
        if (k->allowed) {
            cat(allowed, sizeof allowed, "; ");
            cat(allowed, sizeof allowed, k->allowed);
        }
        break;
    case K_ENUM:
    case K_CHOICE:
    case K_METHOD: {
        const char *const *choices = key_choices(k, names);
        for (int i = 0; choices[i] != NULL; i++) {
            cat(allowed, sizeof allowed, i ? ", `\"" : "`\"");
            cat(allowed, sizeof allowed, choices[i]);
            cat(allowed, sizeof allowed, "\"`");
        }
        for (int i = 0; k->later != NULL && k->later[i] != NULL; i++) {
            cat(allowed, sizeof allowed, i ? ", `\"" : " (`\"");
            cat(allowed, sizeof allowed, k->later[i]);
            cat(allowed, sizeof allowed, "\"`");
            if (k->later[i + 1] == NULL)
                cat(allowed, sizeof allowed, ": not available yet)");
        }
        break;
    }
    case K_FILE:
        cat(allowed, sizeof allowed, "non-empty, no newline");
        break;
    case K_BOOL:
        cat(allowed, sizeof allowed, "`true` or `false`");
        break;
    case K_LIST: {
        const list_desc *l = &lists[k->items];
        snprintf(r, sizeof r, "%d to %d %ss", l->min, l->max, l->noun);
        cat(allowed, sizeof allowed, r);
        if (k->allowed) {
            cat(allowed, sizeof allowed, "; ");
            cat(allowed, sizeof allowed, k->allowed);
        }
        break;
    }
    default:
        cat(allowed, sizeof allowed, k->allowed ? k->allowed : "-");
    }
    fprintf(out, "| `%s` | %s | %s | %s | %s | %s |\n", path, type_text(k->kind), def, allowed,
            k->unit ? k->unit : "-", k->meaning);
}

void anet_scene_reference(FILE *out)
{
    char sec[KEY_MAX], display[KEY_MAX];
    for (int s = -1; s < N_KEYS; s++) {
        const key *sk = s < 0 ? NULL : &schema[s];
        if (sk != NULL && !is_section(sk))
            continue;
        const char *spath = sk ? sk->path : "";
        if (sk == NULL) {
            fputs("\n### Top level\n\n", out);
            fputs("Keys outside any group. A missing group takes its defaults; a missing `outputs` "
                  "writes nothing.\n\n",
                  out);
        } else {
            concrete(display, sizeof display, spath, "i");
            fprintf(out, "\n### `%s`\n\n%s\n\n", display, sk->meaning);
        }
        fputs("| key | type | default | allowed | unit | meaning |\n", out);
        fputs("|---|---|---|---|---|---|\n", out);
        for (int i = 0; i < N_KEYS; i++) {
            if (schema[i].kind == K_ITEM)
                continue;
            section_of(schema[i].path, sec, sizeof sec);
            if (strcmp(sec, spath) == 0)
                reference_row(out, &schema[i]);
        }
    }
    fputc('\n', out);
}
