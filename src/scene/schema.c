/* The schema: one table of every key of a scene (path, kind, where its
 * value goes, default, range, allowed values, meaning), the tables of the
 * names a key allows, the lists of the scene, and the lookups on them that
 * the other files of the scene layer share (scene/schema.h).
 */
#include "scene/schema.h"

#include <ctype.h>
#include <stdio.h>
#include <string.h>

#include "scene/overlay.h"
#include "scene/scene.h"

#define SC(m) .in = IN_SCENE, .off = offsetof(anet_scene, m), .size = sizeof(((anet_scene *)0)->m)
#define ST(m)                                                                                      \
    .in = IN_STAGE, .off = offsetof(anet_scene_stage, m), .size = sizeof(((anet_scene_stage *)0)->m)
#define SN(m)                                                                                      \
    .in = IN_SNAPSHOT, .off = offsetof(anet_scene_snapshot, m),                                    \
    .size = sizeof(((anet_scene_snapshot *)0)->m)
#define HM(m)                                                                                      \
    .in = IN_HEATMAP, .off = offsetof(anet_scene_heatmap, m),                                      \
    .size = sizeof(((anet_scene_heatmap *)0)->m)

#define VY(m)                                                                                      \
    .in = IN_VARY, .off = offsetof(anet_scene_vary, m), .size = sizeof(((anet_scene_vary *)0)->m)

static int seed_key_check(const char *v, char *why, size_t n)
{
    if (anet_scene_key_is_seed(v))
        return 0;
    snprintf(why, n,
             "'%.60s' is not a seed key: activity.seed, activity.pattern_seed, network.seed or "
             "network.jitter_seed",
             v);
    return -1;
}

static int not_empty_check(const char *v, char *why, size_t n)
{
    if (v[strspn(v, " \t")] != '\0')
        return 0;
    snprintf(why, n, "empty");
    return -1;
}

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
static const char *const lod_names[] = {"auto", "links", "faces", NULL};
static const char *const layout_names[] = {"lattice", "network", NULL};
/* The colour maps: the render layer's (render/colormap.h, in its table's
 * order: tests/test_scene.c checks), then the aliases, each with the map it
 * names. "blue-white-red", the one name of earlier versions, is coolwarm. */
static const char *const colormap_names[] = {"coolwarm", "viridis", "blue-white-red", NULL};
static const char *const colormap_maps[] = {"coolwarm", "viridis", "coolwarm", NULL};
static const char *const trajectory_format_names[] = {"auto", "extxyz", "h5md", NULL};
static const char *const preset_names[] = {"ultrafast", "superfast", "veryfast", "faster",
                                           "fast",      "medium",    "slow",     "slower",
                                           "veryslow",  "placebo",   NULL};

/* The stepper names (sim/stepper.c's table, in its order: tests/test_scene.c
 * checks), and with them "auto", which the simulation resolves (sim.c). */
#define METHOD_NAMES                                                                               \
    "euler", "heun", "heun-full", "rk4", "rkc", "backward-euler", "adaptive", "relax"
static const char *const method_names[] = {METHOD_NAMES, NULL};
static const char *const method_choices[] = {METHOD_NAMES, "auto", NULL};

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
    .meaning =                                                                                     \
        "what the colours show: links = each link by its kind (passive blue, active ON "           \
        "red, active OFF pale red); stress = the deformed sheet's triangles shaded by "            \
        "sigma_mean (in its colormap); both = the shaded triangles with the links over them"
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
#define IMAGE_LOD                                                                                  \
    .kind = K_ENUM, .sdef = "auto", .choices = lod_names,                                          \
    .meaning = "how the links are drawn (color = links or both; docs/rendering.md \"Level of "     \
               "detail\"): links = every link; faces = the sheet's triangles, each in the mean "   \
               "colour of its three links and the coverage they would give it, darker where the "  \
               "sheet overlaps itself (folds); auto = faces where the view has at most "           \
               "sqrt(3) (link_width - 1) pixels per b, within [1, 2] (1.73 at the default width: " \
               "the links then cover the flat sheet solidly), else links: links for the 50 x 50 "  \
               "sheet at 1280 x 720 (15 pixels per b), faces for 1000 x 1000 (0.75)"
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
#define IMAGE_COLORMAP                                                                             \
    .kind = K_ENUM, .sdef = "coolwarm", .choices = colormap_names,                                 \
    .meaning = "the colour map of the stress colours and their colour bar (docs/rendering.md): "   \
               "coolwarm = Moreland's diverging blue - light grey - red, blue at -range "          \
               "(compressed), its light grey centre at 0, red at +range (stretched); viridis = "   \
               "sequential dark blue - green - yellow, -range to +range, 0 at its middle "         \
               "(teal); blue-white-red = coolwarm, the name earlier versions used"
#define IMAGE_LEGEND                                                                               \
    .kind = K_BOOL, .def = 1,                                                                      \
    .meaning = "whether the image names the link colours when links are drawn (color = links "     \
               "or both): a key of passive, active ON and active OFF (the kinds the network "      \
               "has) at the bottom left, in the image's own colours (Legend and scale bar below)"
#define IMAGE_SCALE_BAR(when)                                                                      \
    .kind = K_BOOL, .def = 1,                                                                      \
    .meaning = "whether the image has a scale bar at the bottom right: a length of 1, 2 or 5 "     \
               "times a power of ten b, at most a fifth of the width, labelled in b; " when
#define SCALE_BAR_SNAPSHOT "a snapshot is one frame at one scale, in either view"
#define SCALE_BAR_MOVIE                                                                            \
    "drawn only with view = \"sheet\", where every frame has the same scale (with fit the "        \
    "zoom changes from frame to frame)"
#define IMAGE_OVERLAY(d)                                                                           \
    .kind = K_STRING, .sdef = (d), .check = overlay_check,                                         \
    .allowed = "text with {t}, {f}, {rg}, {step}, {n_on}",                                         \
    .meaning = "a line of text at the top left, placeholders replaced by the frame's time, "       \
               "force, Rg, step and ON links (Text overlay below); \"\" for none"
#define IMAGE_COLOR_KEY(d, what)                                                                   \
    .kind = K_STRING, .sdef = (d), .check = color_check, .allowed = "`\"#rrggbb\"`",               \
    .meaning = "colour of " what " (8-bit sRGB, hexadecimal)"
/* How a snapshot or the movie is drawn: the keys they share, with path
 * prefix P, fields through F, the "auto" range's meaning and when the
 * scale bar is drawn. */
#define IMAGE_DRAWING_KEYS(P, F, RANGE_WHAT, SCALE_BAR_WHEN)                                       \
    {.path = P ".link_width", F(pic.link_width), IMAGE_LINK_WIDTH},                                \
        {.path = P ".node_radius", F(pic.node_radius), IMAGE_NODE_RADIUS},                         \
        {.path = P ".view", F(pic.view), IMAGE_VIEW},                                              \
        {.path = P ".margin", F(pic.margin), IMAGE_MARGIN},                                        \
        {.path = P ".samples", F(pic.samples), IMAGE_SAMPLES},                                     \
        {.path = P ".lod", F(pic.lod), IMAGE_LOD},                                                 \
        {.path = P ".range", F(pic.range), IMAGE_RANGE(RANGE_WHAT)},                               \
        {.path = P ".colorbar", F(pic.colorbar), IMAGE_COLORBAR},                                  \
        {.path = P ".colormap", F(pic.colormap), IMAGE_COLORMAP},                                  \
        {.path = P ".legend", F(pic.legend), IMAGE_LEGEND},                                        \
        {.path = P ".scale_bar", F(pic.scale_bar), IMAGE_SCALE_BAR(SCALE_BAR_WHEN)},               \
        {.path = P ".overlay", F(pic.overlay), IMAGE_OVERLAY(ANET_SCENE_OVERLAY)},                 \
        {.path = P ".font", F(pic.font), IMAGE_FONT},                                              \
    {                                                                                              \
        .path = P ".font_size", F(pic.font_size), IMAGE_FONT_SIZE(20)                              \
    }
/* The five colour keys of an image with path prefix P, fields through F. */
#define IMAGE_COLOR_KEYS(P, F)                                                                     \
    {.path = P ".passive_color",                                                                   \
     F(pic.passive_color),                                                                         \
     IMAGE_COLOR_KEY(ANET_SCENE_PASSIVE_COLOR, "the passive links")},                              \
        {.path = P ".on_color",                                                                    \
         F(pic.on_color),                                                                          \
         IMAGE_COLOR_KEY(ANET_SCENE_ON_COLOR, "the active links while ON")},                       \
        {.path = P ".off_color",                                                                   \
         F(pic.off_color),                                                                         \
         IMAGE_COLOR_KEY(ANET_SCENE_OFF_COLOR, "the active links while OFF")},                     \
        {.path = P ".node_color",                                                                  \
         F(pic.node_color),                                                                        \
         IMAGE_COLOR_KEY(ANET_SCENE_NODE_COLOR, "the node discs")},                                \
    {                                                                                              \
        .path = P ".background", F(pic.background),                                                \
        IMAGE_COLOR_KEY(ANET_SCENE_BACKGROUND_COLOR, "the background")                             \
    }
#define MV(m) SC(outputs.movie.m)
/* A heat map's boolean key that is on by default. */
#define HEATMAP_ON(what) .kind = K_BOOL, .def = 1, .meaning = what
#define IMAGE_FONT                                                                                 \
    .kind = K_STRING, .sdef = ANET_SCENE_DEFAULT_FONT,                                             \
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
_Static_assert(ANET_LOD_AUTO == 0 && ANET_LOD_LINKS == 1 && ANET_LOD_FACES == 2,
               "lod_names follows anet_lod_kind");
_Static_assert(ANET_LAYOUT_LATTICE == 0 && ANET_LAYOUT_NETWORK == 1,
               "layout_names, then layout_later, follow anet_layout_kind");
_Static_assert(sizeof(anet_pattern_kind) == sizeof(int) &&
                   sizeof(anet_switching_kind) == sizeof(int) &&
                   sizeof(anet_view_kind) == sizeof(int) &&
                   sizeof(anet_layout_kind) == sizeof(int) && sizeof(anet_lod_kind) == sizeof(int),
               "enum fields are stored through int");

const key sc_schema[] = {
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
     .range = R_LO | R_HI,
     .lo = 0,
     .hi = 1000, /* far beyond a sheet's own size: 1e308 made the start non-finite */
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
     .kind = K_CHOICE,
     SC(dynamics.method),
     .sdef = "heun",
     .choices = method_choices,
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
    {.path = "dynamics.threads",
     .kind = K_AUTO_INT,
     SC(dynamics.threads),
     .def = 0,
     .shown = "`\"auto\"`",
     .range = R_LO | R_HI,
     .lo = 1,
     .hi = 256,
     .allowed = "an integer in [1, 256] or `\"auto\"`",
     .unwritten = 1,
     .meaning = "threads that share one run's force evaluations, each a block of whole rows; "
                "the results are the same to the last bit for any number, so it is left out of "
                "resolved scenes and sweep manifests; \"auto\": one below the size where "
                "threads pay (docs/benchmarks.md, \"Threads\"), else the cores this run may use "
                "(all of them for `anet run`; a sweep's cores over its jobs); `--threads N` sets "
                "it on the command line"},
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

    {.path = "sweep",
     .kind = K_OUTPUT,
     SC(sweep.enabled),
     .shown = "absent: none",
     .meaning = "The sweep this scene is part of: `anet sweep SCENE` runs it (docs/sweeps.md); "
                "`anet run` runs the scene as written, its base point."},
    {.path = "sweep.vary",
     .kind = K_LIST,
     .items = IN_VARY,
     .shown = "absent: no key varied",
     .allowed = "at most 8 items",
     .meaning = "The keys the sweep varies, one per item; several give their product (or, with "
                "zip, their values taken together)."},
    {.path = "sweep.vary.[]", .kind = K_ITEM, .meaning = "one varied key"},
    {.path = "sweep.vary.[].key",
     .kind = K_STRING,
     VY(key),
     .sdef = "",
     .shown = "required",
     .range = R_REQUIRED,
     .check = not_empty_check,
     .allowed = "a key as --set names it",
     .meaning = "the key, such as \"activity.force\" or \"protocol.[0].time\""},
    {.path = "sweep.vary.[].values",
     .kind = K_STRING,
     VY(values),
     .sdef = "",
     .shown = "required",
     .range = R_REQUIRED,
     .check = not_empty_check,
     .allowed = "`\"V1,V2,...\"` or `\"FROM:TO:STEP\"`",
     .meaning = "its values, as `anet sweep --vary KEY=VALUES` takes them: a list of scene-file "
                "values (bare words for string keys) or a range of numbers, both ends included"},
    {.path = "sweep.samples",
     .kind = K_INT,
     SC(sweep.samples),
     .def = 1,
     .range = R_LO | R_HI,
     .lo = 1,
     .hi = 100000,
     .meaning = "runs of every point; sample s sets seed_key to the scene's seed + s"},
    {.path = "sweep.seed_key",
     .kind = K_STRING,
     SC(sweep.seed_key),
     .sdef = "activity.seed",
     .check = seed_key_check,
     .allowed = "a seed key",
     .meaning = "the seed the samples change"},
    {.path = "sweep.zip",
     .kind = K_BOOL,
     SC(sweep.zip),
     .def = 0,
     .meaning = "whether the varied keys' values are taken together (equal lengths) instead of "
                "their product"},
    {.path = "sweep.shape_from",
     .kind = K_STRING,
     SC(sweep.shape_from),
     .sdef = "",
     .shown = "`\"\"` (each point's own)",
     .allowed = "`\"KEY=VALUE\"` of a varied key",
     .meaning = "the point whose mean shape each sample's deviation O is measured from: the "
                "point with the same values but KEY at VALUE (defects: \"network.keep=1.0\")"},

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
    {.path = "outputs.switches",
     .kind = K_OUTPUT,
     SC(outputs.switches.enabled),
     .shown = "absent (off)",
     .meaning = "Every switch of some active links between ON and OFF, with its time: waiting "
                "times and switch counts (switches.csv below)."},
    {.path = "outputs.switches.file",
     .kind = K_FILE,
     SC(outputs.switches.file),
     .sdef = "switches.csv",
     .meaning = "path of the CSV file"},
    {.path = "outputs.switches.links",
     .kind = K_INT,
     SC(outputs.switches.links),
     .def = 20,
     .range = R_LO | R_HI,
     .lo = 0,
     .hi = 1e7,
     .unit = "links",
     .meaning = "the active links recorded: the first this many (in the order of their "
                "bonds); 0 records every one (a 50 x 50 sheet's 1500 active links switch about "
                "250 times a time unit at tau = 3)"},
    {.path = "outputs.trajectory",
     .kind = K_OUTPUT,
     SC(outputs.trajectory.enabled),
     .shown = "absent (off)",
     .meaning = "Frames of the whole sheet for other tools (OVITO, ASE, h5py) and for `anet "
                "render`: every node's position and, with `stress`, its sigma_mean and stress "
                "tensor; every active link's state; the network (bonds, active links and "
                "nodes) once (trajectory files below)."},
    {.path = "outputs.trajectory.file",
     .kind = K_FILE,
     SC(outputs.trajectory.file),
     .sdef = "trajectory.extxyz",
     .meaning = "path of the trajectory; with extended XYZ the bonds go to `<stem>_bonds.csv` "
                "beside it"},
    {.path = "outputs.trajectory.every",
     .kind = K_FLOAT,
     SC(outputs.trajectory.every),
     .def = 1.0,
     .range = R_LO | R_LO_OPEN,
     .lo = 0,
     .unit = "gamma/K",
     .meaning = "time between frames, counted from the start of the run (each at the nearest "
                "step)"},
    {.path = "outputs.trajectory.format",
     .kind = K_ENUM,
     SC(outputs.trajectory.format),
     .sdef = "auto",
     .choices = trajectory_format_names,
     .meaning = "extxyz = extended XYZ (a frame a block, text); h5md = H5MD 1.1 in HDF5 "
                "(chunked, compressed, readable while the run goes on); auto = h5md for a file "
                "ending in .h5 or .h5md, else extxyz"},
    {.path = "outputs.trajectory.stress",
     .kind = K_BOOL,
     SC(outputs.trajectory.stress),
     .def = 0,
     .meaning = "add each node's sigma_mean and stress tensor (sxx, syy, sxy) to every frame "
                "(the stress costs about as much as a step per frame)"},
    {.path = "outputs.checkpoint",
     .kind = K_GROUP,
     .shown = "all defaults (on)",
     .meaning = "What the run keeps to go on from after an interruption (`anet run --resume "
                "DIR`, docs/reliability.md): the whole state in DIR/checkpoint/state.anet "
                "(positions, switching states and random streams, the protocol's place, the "
                "running averages, every output's place) and the movie so far as parts beside "
                "it; written at the end of every stage, every `every` time units, and when a "
                "signal stops the run; removed when the run completes."},
    {.path = "outputs.checkpoint.enabled",
     .kind = K_BOOL,
     SC(outputs.checkpoint.enabled),
     .def = 1,
     .meaning = "whether checkpoints are written (off: an interrupted run can only start over)"},
    {.path = "outputs.checkpoint.every",
     .kind = K_FLOAT,
     SC(outputs.checkpoint.every),
     .def = 100.0,
     .range = R_LO,
     .lo = 0,
     .unit = "gamma/K",
     .meaning = "simulated time between checkpoints, counted from the start of the run (0: only "
                "at the ends of stages and on a signal); a checkpoint costs about as much as "
                "writing the state once, and the movie gets a key frame there"},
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
    IMAGE_DRAWING_KEYS("outputs.snapshot.[]", SN, RANGE_FROM_DATA, SCALE_BAR_SNAPSHOT),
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
     .def = 9, /* ANET_MOVIE_DEFAULT_CRF (io/movie.h; docs/movies.md "Presets and crf") */
     .range = R_LO | R_HI,
     .lo = 0,
     .hi = 51,
     .meaning = "x264 constant rate factor: 0 is lossless, larger is smaller and coarser; the "
                "default keeps the movies' line art at a luma PSNR of 45 dB or more against "
                "lossless (docs/movies.md)"},
    {.path = "outputs.movie.preset",
     .kind = K_CHOICE,
     SC(outputs.movie.preset),
     .sdef = "veryfast", /* ANET_MOVIE_DEFAULT_PRESET */
     .choices = preset_names,
     .meaning = "x264 preset: slower presets give smaller files at the same quality (on "
                "anet's frames at most 15% smaller than veryfast, for 1.7 to 4 times the time)"},
    IMAGE_DRAWING_KEYS("outputs.movie", MV, RANGE_FROM_FORCE, SCALE_BAR_MOVIE),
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
     .kind = K_AUTO_INT,
     HM(scale),
     .def = 0,
     .shown = "`\"auto\"`",
     .range = R_LO | R_HI,
     .lo = 1,
     .hi = 64,
     .unit = "pixels",
     .allowed = "an integer in [1, 64] or `\"auto\"`",
     .meaning = "layout = \"lattice\": side of a node's cell; \"auto\": 8, or more on a small "
                "sheet, so that the map's longer side is at least 400 pixels (ceil(400 / "
                "max(rows, cols)), at most 64; fewer than 8 only where 8 would make the map longer "
                "than 8192 pixels): a 12 x 12 sheet gets 34, a 50 x 50 one 8 (Heat maps below)"},
    {.path = "outputs.heatmap.[].axes",
     HM(axes),
     HEATMAP_ON("layout = \"lattice\": whether the map has its i axis (node column, below) "
                "and j axis (node row, left), with tick marks at the cells' centres and labels")},
    {.path = "outputs.heatmap.[].range", HM(pic.range), IMAGE_RANGE(RANGE_FROM_DATA)},
    {.path = "outputs.heatmap.[].colormap", HM(pic.colormap), IMAGE_COLORMAP},
    {.path = "outputs.heatmap.[].colorbar", HM(pic.colorbar), IMAGE_COLORBAR},
    {.path = "outputs.heatmap.[].title",
     HM(title),
     HEATMAP_ON("whether a line \"t = ..., f = ...\" is written above the map")},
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
    {.path = "outputs.heatmap.[].scale_bar",
     HM(pic.scale_bar),
     IMAGE_SCALE_BAR("layout = \"network\" only (the lattice map has its i, j axes)")},
    {.path = "outputs.heatmap.[].view", HM(pic.view), IMAGE_VIEW},
    {.path = "outputs.heatmap.[].margin", HM(pic.margin), IMAGE_MARGIN},
    {.path = "outputs.heatmap.[].samples", HM(pic.samples), IMAGE_SAMPLES},
};

const int sc_n_keys = (int)(sizeof sc_schema / sizeof sc_schema[0]);

const key *sc_find_key(const char *path)
{
    for (int i = 0; i < sc_n_keys; i++)
        if (strcmp(sc_schema[i].path, path) == 0)
            return &sc_schema[i];
    return NULL;
}

int anet_scene_key_is_seed(const char *path)
{
    const key *k = sc_find_key(path);
    return k != NULL && k->kind == K_SEED && k->in == IN_SCENE;
}

int anet_scene_seed(const anet_scene *scene, const char *path, uint64_t *seed)
{
    const key *k = sc_find_key(path);
    if (k == NULL || k->kind != K_SEED || k->in != IN_SCENE)
        return ANET_EINPUT;
    memcpy(seed, (const char *)scene + k->off, sizeof *seed);
    return ANET_OK;
}

/* The last component of a dotted path. */
const char *sc_leaf(const char *path)
{
    const char *dot = strrchr(path, '.');
    return dot ? dot + 1 : path;
}

/* Whether path's parent is exactly parent ("" for the top level). */
int sc_has_parent(const char *path, const char *parent)
{
    size_t n = strlen(parent);
    if (n == 0)
        return strchr(path, '.') == NULL;
    return strncmp(path, parent, n) == 0 && path[n] == '.' && strchr(path + n + 1, '.') == NULL;
}

void *sc_field(void *base, const key *k)
{
    return (char *)base + k->off;
}

const void *sc_cfield(const void *base, const key *k)
{
    return (const char *)base + k->off;
}

/* A schema path as the user writes it: "[]" becomes "[<index>]". */
void sc_concrete(char *dst, size_t n, const char *path, const char *index)
{
    dst[0] = '\0';
    for (const char *p = path; *p != '\0'; p++) {
        if (p[0] == '[' && p[1] == ']') {
            sc_cat(dst, n, "[");
            sc_cat(dst, n, index);
            sc_cat(dst, n, "]");
            p++;
        } else {
            char c[2] = {*p, '\0'};
            sc_cat(dst, n, c);
        }
    }
}

/* "in [0, 1]", ">= 1", "non-zero", ... ; "" when unbounded. */
void sc_range_text(char *out, size_t n, const key *k)
{
    char lo[40], hi[40];
    int ints = k->kind == K_INT || k->kind == K_SEED || k->kind == K_AUTO_INT;
    out[0] = '\0';
    if (ints) {
        snprintf(lo, sizeof lo, "%lld", (long long)k->lo);
        snprintf(hi, sizeof hi, "%lld", (long long)k->hi);
    } else {
        sc_fmt_num(lo, sizeof lo, k->lo, 0);
        sc_fmt_num(hi, sizeof hi, k->hi, 0);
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

int sc_in_range(const key *k, double v)
{
    if ((k->range & R_LO) && ((k->range & R_LO_OPEN) ? !(v > k->lo) : !(v >= k->lo)))
        return 0;
    if ((k->range & R_HI) && ((k->range & R_HI_OPEN) ? !(v < k->hi) : !(v <= k->hi)))
        return 0;
    if ((k->range & R_NONZERO) && v == 0)
        return 0;
    return 1;
}

const word_kind *sc_word_of(key_kind kind)
{
    static const word_kind end = {"end", -1.0, "a time >= 0 or \"end\""};
    static const word_kind autov = {"auto", 0.0, "a number > 0 or \"auto\""};
    static const word_kind auto_int = {"auto", 0.0, "an integer or \"auto\""};
    if (kind == K_AUTO_INT)
        return &auto_int;
    return kind == K_AUTO ? &autov : &end; /* K_TIME, and the items of K_TIMES */
}

int sc_is_word_kind(key_kind kind)
{
    /* K_TIMES: a bare "end" item */
    return kind == K_TIME || kind == K_AUTO || kind == K_AUTO_INT || kind == K_TIMES;
}

const list_desc sc_lists[N_IN] = {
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
                  .finish = sc_stage_finish},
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
    [IN_VARY] = {.what = "sweep.vary",
                 .noun = "varied key",
                 .items_off = offsetof(anet_scene, sweep.vary),
                 .count_off = offsetof(anet_scene, sweep.n_vary),
                 .item_size = sizeof(anet_scene_vary),
                 .line_off = offsetof(anet_scene_vary, line),
                 .min = 0,
                 .max = ANET_MAX_VARY,
                 .n_default = 0},
};

int *sc_list_count(anet_scene *sc, const list_desc *l)
{
    return (int *)((char *)sc + l->count_off);
}

const int *sc_list_count_c(const anet_scene *sc, const list_desc *l)
{
    return (const int *)((const char *)sc + l->count_off);
}

void *sc_list_item(anet_scene *sc, const list_desc *l, int i)
{
    return (char *)sc + l->items_off + (size_t)i * l->item_size;
}

const void *sc_list_item_c(const anet_scene *sc, const list_desc *l, int i)
{
    return (const char *)sc + l->items_off + (size_t)i * l->item_size;
}

/* The K_FILE key of the items of list l; NULL if they are not images. */
const key *sc_item_file_key(int l)
{
    for (int i = 0; i < sc_n_keys; i++)
        if (sc_schema[i].in == l && sc_schema[i].kind == K_FILE)
            return &sc_schema[i];
    return NULL;
}

/* The schema path of list l ("outputs.snapshot"). */
const char *sc_list_path(int l)
{
    for (int i = 0; i < sc_n_keys; i++)
        if (sc_schema[i].kind == K_LIST && sc_schema[i].items == l)
            return sc_schema[i].path;
    return "?";
}

const char *const *anet_scene_colormap_names(void)
{
    return colormap_names;
}

const char *anet_scene_colormap(int i)
{
    _Static_assert(sizeof colormap_names == sizeof colormap_maps,
                   "every colormap name names a map");
    int n = (int)(sizeof colormap_maps / sizeof colormap_maps[0]) - 1;
    return i >= 0 && i < n ? colormap_maps[i] : NULL;
}

const char *const *anet_scene_method_names(void)
{
    return method_names;
}

const char *anet_scene_switching_name(anet_switching_kind k)
{
    return (unsigned)k < sizeof switching_names / sizeof *switching_names - 1 ? switching_names[k]
                                                                              : "?";
}
