/* Scenes: the plain, validated description of one run.
 *
 * A scene file (libconfig syntax) is parsed, every key checked against one
 * schema table (type, range, default), `--set KEY=VALUE` overrides applied to
 * the parsed tree before validation, and the result returned as a plain
 * struct with every default filled in. Nothing downstream reads the file.
 */
#ifndef ANET_SCENE_H
#define ANET_SCENE_H

#include <stddef.h>
#include <stdint.h>

#include "scene/overlay.h"
#include <stdio.h>

#include "core/error.h"

#define ANET_PATH_MAX        1024
#define ANET_NAME_MAX        32
#define ANET_MAX_STAGES      64
#define ANET_MAX_STATE_TIMES 64
#define ANET_DESC_MAX        1024
/* Steps one force value may run: round(time / dt) at most this (about
 * 12 days of the 50 x 50 sheet at 1 us a step). */
#define ANET_MAX_STEPS 1e12
/* The largest scene file read. */
#define ANET_SCENE_MAX_BYTES (16 << 20)

/* The font file of every picture's text when the scene names none
 * (fonts-dejavu-core): the default of the font keys. render/text.h's
 * fallback for callers that pass no font is the same file
 * (tests/test_scene.c checks). */
/* The default colours of every picture ("#rrggbb", 8-bit sRGB): the
 * defaults of the colour keys, and the colours of pictures that have no
 * colour keys (the network heat maps). The only definition: lower layers
 * take colours from their callers. */
#define ANET_SCENE_PASSIVE_COLOR    "#1f59d9"
#define ANET_SCENE_ON_COLOR         "#d91a1a"
#define ANET_SCENE_OFF_COLOR        "#f2a6a6"
#define ANET_SCENE_NODE_COLOR       "#404040"
#define ANET_SCENE_BACKGROUND_COLOR "#ffffff"

/* The default overlay text of the snapshots and the movie (scene/overlay.h):
 * time, force and Rg, so that every picture says when and what it shows. */
#define ANET_SCENE_OVERLAY "t = {t}   f = {f}   Rg = {rg}"

#ifndef ANET_SCENE_DEFAULT_FONT
#define ANET_SCENE_DEFAULT_FONT "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf"
#endif

typedef enum {
    ANET_PATTERN_UNIFORM,
    ANET_PATTERN_CORE,
    ANET_PATTERN_PERIPHERY,
    ANET_PATTERN_PATCHES
} anet_pattern_kind;

typedef enum {
    ANET_SWITCH_TELEGRAPH,
    ANET_SWITCH_MEAN_FIELD,
    ANET_SWITCH_FROZEN,
    ANET_SWITCH_EVENTS
} anet_switching_kind;

typedef enum {
    ANET_FORCE_DEFAULT, /* no force key: uses activity.force */
    ANET_FORCE_VALUE,   /* force = 1.5; */
    ANET_FORCE_LIST,    /* force = [0.5, 1.0, 1.5]; */
    ANET_FORCE_SWEEP    /* force = { from = 0.0; to = 1.2; step = 0.1; }; */
} anet_force_kind;

typedef struct {
    int rows, cols;       /* network.rows, network.cols (>= 1; rows*cols >= 2) */
    double keep;          /* network.keep: bond keep probability p in (0, 1] */
    uint64_t seed;        /* network.seed: dilution seed */
    double jitter;        /* network.jitter: initial random displacement amplitude (b), >= 0 */
    uint64_t jitter_seed; /* network.jitter_seed */
} anet_scene_network;

typedef struct {
    anet_pattern_kind pattern;     /* activity.pattern: "uniform"|"core"|"periphery"|"patches" */
    double phi;                    /* activity.phi: target fraction of active links, [0, 1] */
    double force;                  /* activity.force: f (K b); f > 0 contractile, f < 0 extensile */
    double p_on;                   /* activity.p_on: stationary ON probability P, [0, 1] */
    double tau;                    /* activity.tau: decorrelation time, > 0 */
    anet_switching_kind switching; /* activity.switching: "telegraph"|"mean-field"|"frozen" */
    uint64_t seed;                 /* activity.seed: switching seed */
    uint64_t pattern_seed;         /* activity.pattern_seed: uniform pattern seed */
    double cutoff;                 /* activity.cutoff: soft length of the active force
                                      (sim/bond.h) (b), >= 0 */
} anet_scene_activity;

typedef struct {
    char method[ANET_NAME_MAX]; /* dynamics.method: stepper name ("heun", "heun-full", ...) */
    double dt;                  /* dynamics.dt: time step, > 0 */
    double check_every;         /* dynamics.check_every: time between finiteness checks, > 0 */
    double tolerance;           /* dynamics.tolerance: local error tolerance of the adaptive
                                   method (b), > 0 */
    int allow_unstable;         /* dynamics.allow_unstable: run a dt beyond the method's
                                   predicted stability limit */
    int threads;                /* dynamics.threads: threads of one run's force evaluations;
                                   0: auto (anet_sim_auto_threads) */
} anet_scene_dynamics;

typedef struct {
    anet_force_kind kind;
    double value; /* ANET_FORCE_VALUE */
    double *list; /* ANET_FORCE_LIST (owned, n_list values) */
    int n_list;
    double from, to, step; /* ANET_FORCE_SWEEP, step != 0 */
    double time;           /* protocol.[i].time: run time per force value, > 0 */
    double average_from;   /* protocol.[i].average_from: in [0, time] */
    int line;              /* line of the stage in its file (0 if not from a file) */
} anet_scene_stage;

typedef struct {
    int enabled;
    char file[ANET_PATH_MAX];
    double every; /* time between rows / samples, > 0 */
} anet_scene_series;

typedef struct {
    int enabled;
    char file[ANET_PATH_MAX];
    int n_at;
    double at[ANET_MAX_STATE_TIMES]; /* absolute times; negative = "end" */
} anet_scene_state;

typedef enum {
    ANET_COLOR_LINKS,  /* each link by its kind: passive, active ON, active OFF */
    ANET_COLOR_STRESS, /* the deformed sheet's triangles shaded by sigma_mean */
    ANET_COLOR_BOTH    /* the shaded triangles with the links over them */
} anet_color_kind;

/* The keys every picture of the sheet (snapshot, movie, network heat map)
 * has: framing, drawing, the stress colours, text. */
typedef struct {
    int width, height;  /* pixels, in [16, 8192] */
    double link_width;  /* pixels, in (0, 64] */
    double node_radius; /* pixels, in [0, 64]; 0: no nodes drawn */
    int view;           /* anet_view_kind: "sheet" | "fit" */
    double margin;      /* fraction of the box's larger side added on every side, [0, 1] */
    int samples;        /* MSAA samples, 1..16; 0: "auto" (docs/scenes.md) */
    int lod;            /* anet_lod_kind: how the links are drawn (snapshot, movie) */
    double range;       /* stress colours span sigma_mean in [-range, range] (K b^2), > 0;
                           0: "auto" */
    int colorbar;       /* boolean: a colour bar when the colours show stress */
    int colormap;       /* the stress colours: an index of anet_scene_colormap_names() */
    int legend;         /* boolean: the link kinds' legend when links are drawn (snapshot,
                           movie) */
    int scale_bar;      /* boolean: a scale bar in b where the image's scale is fixed
                           (snapshot, movie) */
    char overlay[ANET_OVERLAY_MAX]; /* text template (scene/overlay.h); "": none */
    char font[ANET_PATH_MAX];       /* font file of every text */
    /* colours, "#rrggbb" (8-bit sRGB): passive links, active ON, active OFF,
       nodes, background */
    char passive_color[8], on_color[8], off_color[8], node_color[8], background[8];
    int font_size; /* pixels per em, in [4, 200] */
} anet_scene_picture;

/* A picture's `lod`: the links one by one, or the sheet's triangles in
 * their links' colours (docs/rendering.md "Level of detail"). */
typedef enum {
    ANET_LOD_AUTO,  /* triangles where the view's scale is at most the threshold */
    ANET_LOD_LINKS, /* every link */
    ANET_LOD_FACES  /* the triangles */
} anet_lod_kind;

typedef enum {
    ANET_VIEW_SHEET, /* the undeformed sheet's bounding box plus the margin, fixed */
    ANET_VIEW_FIT    /* the current sheet's bounding box plus the margin */
} anet_view_kind;

/* outputs.movie: an MP4 (H.264) of the sheet, one frame every `every` units
 * of simulated time. Frame k shows t = from + k*every (at the nearest step),
 * for every such t <= to. color and the picture keys mean what they mean
 * for a snapshot. */
typedef struct {
    int enabled;                /* outputs.movie present */
    char file[ANET_PATH_MAX];   /* path of the MP4; never a snapshot's file */
    double every;               /* time between frames, > 0 */
    double from;                /* time of the first frame, >= 0 */
    double to;                  /* time of the last frame, >= from; < 0: "end" */
    int fps;                    /* frames per second of the file, in [1, 240] */
    int color;                  /* anet_color_kind */
    int crf;                    /* x264 constant rate factor, in [0, 51] */
    char preset[ANET_NAME_MAX]; /* x264 preset: "ultrafast" ... "placebo" */
    anet_scene_picture pic;     /* width/height odd: rounded down to even (with a note) */
} anet_scene_movie;

/* outputs.trajectory: frames of the whole sheet every `every` time units,
 * in a format other tools read (run/trajectory.h). */
typedef enum {
    ANET_TRAJ_AUTO,   /* from the file's name: .h5 / .h5md: H5MD, else extended XYZ */
    ANET_TRAJ_EXTXYZ, /* extended XYZ (ASE, OVITO) */
    ANET_TRAJ_H5MD    /* H5MD 1.1 (HDF5) */
} anet_traj_format;

typedef struct {
    int enabled;
    char file[ANET_PATH_MAX];
    double every; /* time between frames, > 0, counted from the start */
    int format;   /* anet_traj_format */
    int stress;   /* per-node sigma_mean and the stress tensor too */
} anet_scene_trajectory;

/* The format a trajectory gets: its format, or when "auto" by the file's
 * name (.h5, .h5md: H5MD; else extended XYZ). */
anet_traj_format anet_scene_trajectory_format(const anet_scene_trajectory *t);

/* outputs.checkpoint: what a run keeps to go on from after an
 * interruption (run/run.h, `anet run --resume`). */
typedef struct {
    int enabled;  /* outputs.checkpoint.enabled */
    double every; /* simulated time between checkpoints, >= 0 (0: only at stage ends and stops) */
} anet_scene_checkpoint;

/* outputs.switches: every switch of some active links (switches.csv). */
typedef struct {
    int enabled;
    char file[ANET_PATH_MAX];
    int links; /* the first this many active links; 0: every one */
} anet_scene_switches;

typedef struct {
    anet_scene_series observables; /* outputs.observables {file, every} */
    int stability;                 /* outputs.observables.stability: the dt limit columns */
    int chatter;                   /* outputs.observables.chatter: the n_chatter column */
    anet_scene_series summary;     /* outputs.summary {file, every}: every = sampling interval */
    anet_scene_state state;        /* outputs.state {file, at} */
    anet_scene_movie movie;        /* outputs.movie */
    anet_scene_trajectory trajectory;
    anet_scene_switches switches;
    anet_scene_checkpoint checkpoint;
} anet_scene_outputs;

#define ANET_MAX_SNAPSHOTS 64

/* One item of outputs.snapshot: a PNG image of the sheet at one time. Items
 * are addressed as `outputs.snapshot.[i].KEY`, in files and in --set. */
typedef struct {
    char file[ANET_PATH_MAX]; /* outputs.snapshot.[i].file: path of the PNG (required) */
    double at;                /* absolute time from the start of the run; < 0: "end" */
    int color;                /* anet_color_kind */
    anet_scene_picture pic;
    int line; /* line of the item in its file (0 if not from a file; not written) */
} anet_scene_snapshot;

#define ANET_MAX_HEATMAPS 64

typedef enum {
    ANET_LAYOUT_LATTICE, /* one cell per node at its lattice place (i, j) */
    ANET_LAYOUT_NETWORK  /* the deformed sheet's triangles shaded */
} anet_layout_kind;

/* One item of outputs.heatmap: a PNG heat map of the per-node stress
 * sigma_mean at one time, addressed as `outputs.heatmap.[i].KEY`. */
typedef struct {
    char file[ANET_PATH_MAX]; /* outputs.heatmap.[i].file: path of the PNG (required); never
                                 the file of another image */
    double at;                /* absolute time from the start of the run; < 0: "end" */
    anet_layout_kind layout;  /* "lattice" | "network" */
    int scale;                /* pixels per node cell, in [1, 64] (lattice); 0: "auto"
                                 (render/raster.h anet_raster_lattice_scale) */
    int axes;                 /* boolean: i and j axes with tick labels (lattice) */
    int title;                /* boolean: a line "t = ..., f = ..." above */
    anet_scene_picture pic;   /* range (0: "auto", from the data: max |sigma_mean| at that
                                 time), colorbar, colormap, font, font_size; the rest for
                                 "network": the map's size and framing */
    int line;                 /* line of the item in its file (0 if not from a file; not written) */
} anet_scene_heatmap;

#define ANET_MAX_VARY 8

/* One item of sweep.vary: a key and the values a sweep gives it. */
typedef struct {
    char key[128];              /* sweep.vary.[i].key: a key as --set names it (required) */
    char values[ANET_DESC_MAX]; /* sweep.vary.[i].values: "V1,V2,..." or "FROM:TO:STEP" */
    int line;                   /* line of the item in its file (0 if not from a file) */
} anet_scene_vary;

/* sweep: the experiment the scene is part of (anet sweep; `anet run`
 * runs the scene as written, its base point). */
typedef struct {
    int enabled; /* the group is present */
    int n_vary;
    anet_scene_vary vary[ANET_MAX_VARY];
    int samples;                    /* runs per point, >= 1 */
    char seed_key[ANET_NAME_MAX];   /* the seed key the samples change */
    int zip;                        /* boolean: the varied keys' values taken together */
    char shape_from[ANET_DESC_MAX]; /* "KEY=VALUE": O from that point's mean shape; "": own */
} anet_scene_sweep;

typedef struct {
    char source[ANET_PATH_MAX]; /* file name the scene came from ("<default>" for the built-in) */
    anet_scene_network network;
    anet_scene_activity activity;
    anet_scene_dynamics dynamics;
    int n_stages;
    anet_scene_stage stages[ANET_MAX_STAGES];
    anet_scene_outputs outputs;
    char description[ANET_DESC_MAX]; /* description: free text ("" by default) */
    int n_snapshots;                 /* outputs.snapshot: 0 when absent */
    anet_scene_snapshot snapshots[ANET_MAX_SNAPSHOTS];
    int n_heatmaps; /* outputs.heatmap: 0 when absent */
    anet_scene_heatmap heatmaps[ANET_MAX_HEATMAPS];
    anet_scene_sweep sweep; /* sweep: enabled when present */
} anet_scene;

/* The built-in default scene as scene-file text (the active-core sheet of Mov1). */
const char *anet_scene_default_text(void);

/* The scene name of a switching kind ("telegraph", "mean-field", "frozen",
 * "events"), from the table the parser reads; "?" for no kind. */
const char *anet_scene_switching_name(anet_switching_kind k);

/* The dynamics.method values other than "auto", in the stepper table's
 * order (sim/stepper.c's anet_stepper_types(); tests/test_scene.c checks
 * the two agree), NULL-terminated: the table the parser reads. */
const char *const *anet_scene_method_names(void);

/* The colormap values a scene accepts (the render layer's maps, in its
 * table's order, then the aliases; tests/test_scene.c checks them against
 * render/colormap.h and docs/rendering.md), NULL-terminated: the table the
 * parser reads; a picture's `colormap` is an index into it. */
const char *const *anet_scene_colormap_names(void);

/* The render layer's name of colormap value i (an alias gives the map it
 * names: "blue-white-red" is "coolwarm"); NULL past the end. */
const char *anet_scene_colormap(int i);

/* Parses and validates a scene. `path` names a scene file, or is NULL for the
 * built-in default scene. `sets` are n_sets "KEY=VALUE" overrides applied in
 * order to the parsed file before validation (VALUE in scene-file syntax, or
 * a bare word for string keys; list items as `protocol.[0].time`; missing
 * groups are created, `protocol.[N]` with N = the stage count appends one).
 * Returns a new scene (free with anet_scene_free) or NULL with err set to
 * ANET_EINPUT and a one-line message "FILE:LINE: KEY: what is wrong" (with
 * "did you mean" for near-miss key names and enum values; "--set 'KEY=VALUE'"
 * in place of FILE:LINE when the value at fault came from an override;
 * FILE is "<default>" for the built-in scene), ANET_EIO with
 * "FILE: cannot read: reason" if the file cannot be read, or ANET_ENOMEM. */
anet_scene *anet_scene_load(const char *path, const char *const *sets, int n_sets, anet_error *err);

/* As anet_scene_load, from the scene-file text src[0..len-1] (which needs
 * no terminating NUL), named name in messages. */
anet_scene *anet_scene_load_text(const char *name, const char *src, size_t len,
                                 const char *const *sets, int n_sets, anet_error *err);

/* The KEY of a --set item "KEY=VALUE" (the text before its first '=',
 * spaces around it trimmed) as *key, *len: ANET_OK, or ANET_EINPUT if the
 * item has no '=' or an empty key. The parser reads items with it. */
int anet_scene_set_key(const char *item, const char **key, size_t *len);

/* Notes the n_sets overrides the scene was loaded with after its
 * description, which may describe what they changed ("50 x 50" after
 * --set network.rows=12): "... (with --set network.rows=12)", cut short
 * with "...)" at ANET_DESC_MAX. Nothing when an override sets the
 * description itself, or there is none. The note is part of the text, so
 * a run's resolved scene keeps it and a run of that (with no overrides)
 * writes it again unchanged. For what a user runs (anet run, info,
 * render, a sweep's runs); the library's loader leaves the text alone. */
void anet_scene_note_overrides(anet_scene *scene, const char *const *sets, int n_sets);

/* Whether path names a seed key (a key of the scene's seed kind, such as
 * activity.seed or network.seed; list items not included). */
int anet_scene_key_is_seed(const char *path);

/* The value of the seed key path in scene into *seed: ANET_OK, or
 * ANET_EINPUT if path is not a seed key. */
int anet_scene_seed(const anet_scene *scene, const char *path, uint64_t *seed);

/* Frees a scene; NULL is a no-op. */
void anet_scene_free(anet_scene *scene);

/* Writes the fully resolved scene (every key, defaults filled in) in scene-file
 * syntax, so that loading the output gives an identical scene (all but
 * `source` and the stages' `line`); floats are written in their shortest exact
 * form. Writes no header comment: the caller adds its own.
 * Returns ANET_OK or ANET_EIO. */
int anet_scene_write(const anet_scene *scene, FILE *out);

/* anet_scene_write's text in a string of the caller's (free it); NULL if
 * out of memory. */
char *anet_scene_text(const anet_scene *scene);

/* Expands the protocol into the list of force values it runs, in order:
 * forces[k] and stage_of[k] (index into scene->stages) for k < *n. A sweep
 * includes both ends, its values rounded to the step's decimals, the sign of
 * the step taken from the direction; a stage whose first value equals the
 * previous stage's last value skips it. Arrays are malloc'd (caller frees).
 * Returns ANET_OK or ANET_ENOMEM. */
int anet_scene_forces(const anet_scene *scene, double **forces, int **stage_of, int *n);

/* Prints the scene reference (every key, type, default, range, meaning) as
 * Markdown, the source of docs/scenes.md. */
void anet_scene_reference(FILE *out);

#endif
