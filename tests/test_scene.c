/* Scene parsing, validation, --set overrides, writing and force expansion. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "core/error.h"
#include "core/status.h"
#include "io/movie.h"
#include "render/colormap.h"
#include "render/text.h"
#include "scene/scene.h"
#include "sim/stepper.h"
#include "testutil.h"

static char tmpdir[256];

static int setup(void **state)
{
    (void)state;
    return scratch_make(tmpdir, "test_scene");
}

static int teardown(void **state)
{
    (void)state;
    return scratch_remove(tmpdir);
}

/* Writes text to tmpdir/name and returns the path (static buffer). */
static const char *write_scene(const char *name, const char *text)
{
    static char path[512];
    snprintf(path, sizeof path, "%s/%s", tmpdir, name);
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs(text, f);
    fclose(f);
    return path;
}

static anet_scene *load_text(const char *text, const char *const *sets, int n, anet_error *err)
{
    anet_error_reset(err);
    return anet_scene_load(write_scene("t.scene", text), sets, n, err);
}

static anet_scene *load_ok(const char *text, const char *const *sets, int n)
{
    anet_error err;
    anet_scene *s = text ? load_text(text, sets, n, &err)
                         : (anet_error_reset(&err), anet_scene_load(NULL, sets, n, &err));
    if (s == NULL)
        fail_msg("unexpected error: %s", err.text);
    assert_int_equal(err.status, ANET_OK);
    return s;
}

/* Loading fails with ANET_EINPUT and a one-line message holding every
 * piece (a NULL-terminated list). text NULL: the built-in scene. */
static void expect_error_v(const char *text, const char *const *sets, int n, va_list ap)
{
    anet_error err;
    anet_scene *s;
    if (text != NULL) {
        s = load_text(text, sets, n, &err);
    } else {
        anet_error_reset(&err);
        s = anet_scene_load(NULL, sets, n, &err);
    }
    if (s != NULL) {
        anet_scene_free(s);
        fail_msg("expected an error, the scene loaded");
    }
    assert_int_equal(err.status, ANET_EINPUT);
    assert_null(strchr(err.text, '\n'));
    for (const char *piece = va_arg(ap, const char *); piece != NULL;
         piece = va_arg(ap, const char *))
        if (strstr(err.text, piece) == NULL)
            fail_msg("message \"%s\" lacks \"%s\"", err.text, piece);
}

static void expect_error(const char *text, ...)
{
    va_list ap;
    va_start(ap, text);
    expect_error_v(text, NULL, 0, ap);
    va_end(ap);
}

static void expect_set_error(const char *text, const char *set, ...)
{
    va_list ap;
    const char *sets[] = {set};
    va_start(ap, set);
    expect_error_v(text, sets, 1, ap);
    va_end(ap);
}

/* ------------------------------------------------------------------------ */

/* The defaults a snapshot and the movie share (overlay: the kind's own). */
static void check_picture_defaults(const anet_scene_picture *p, const char *overlay)
{
    assert_true(p->link_width == 2.0);
    assert_true(p->node_radius == 0.0);
    assert_int_equal(p->view, ANET_VIEW_SHEET);
    assert_true(p->margin == 0.05);
    assert_int_equal(p->samples, 0);
    assert_true(p->range == 0.0);
    assert_int_equal(p->colorbar, 1);
    assert_int_equal(p->colormap, 0);
    assert_string_equal(anet_scene_colormap_names()[p->colormap], "coolwarm");
    assert_int_equal(p->legend, 1);
    assert_int_equal(p->scale_bar, 1);
    assert_string_equal(p->overlay, overlay);
    assert_string_equal(p->font, ANET_SCENE_DEFAULT_FONT);
    assert_int_equal(p->font_size, 20);
    assert_string_equal(p->passive_color, "#1f59d9");
    assert_string_equal(p->on_color, "#d91a1a");
    assert_string_equal(p->off_color, "#f2a6a6");
    assert_string_equal(p->node_color, "#404040");
    assert_string_equal(p->background, "#ffffff");
}

static void check_movie_defaults(const anet_scene_movie *mv)
{
    assert_string_equal(mv->file, "movie.mp4");
    assert_true(mv->every == 5.0);
    assert_true(mv->from == 0.0);
    assert_true(mv->to == -1.0);
    assert_int_equal(mv->fps, 30);
    assert_int_equal(mv->pic.width, 1280);
    assert_int_equal(mv->pic.height, 720);
    assert_int_equal(mv->color, 0);
    /* the study's choice (docs/movies.md "Presets and crf"), the same as
     * the movie library's own defaults */
    assert_int_equal(mv->crf, 9);
    assert_string_equal(mv->preset, "veryfast");
    assert_int_equal(mv->crf, ANET_MOVIE_DEFAULT_CRF);
    assert_string_equal(mv->preset, ANET_MOVIE_DEFAULT_PRESET);
    check_picture_defaults(&mv->pic, "t = {t}   f = {f}   Rg = {rg}");
}

static void check_heatmap_defaults(const anet_scene_heatmap *hm)
{
    assert_true(hm->at == -1.0);
    assert_int_equal(hm->layout, ANET_LAYOUT_LATTICE);
    assert_int_equal(hm->scale, 0); /* "auto" */
    assert_int_equal(hm->axes, 1);
    assert_true(hm->pic.range == 0.0);
    assert_int_equal(hm->pic.colormap, 0);
    assert_string_equal(anet_scene_colormap(hm->pic.colormap), "coolwarm");
    assert_int_equal(hm->pic.colorbar, 1);
    assert_int_equal(hm->title, 1);
    assert_int_equal(hm->pic.width, 720);
    assert_int_equal(hm->pic.height, 640);
    assert_int_equal(hm->pic.font_size, 14);
    assert_int_equal(hm->pic.scale_bar, 1);
}

static void check_defaults(const anet_scene *s)
{
    assert_int_equal(s->network.rows, 50);
    assert_int_equal(s->network.cols, 50);
    assert_true(s->network.keep == 1.0);
    assert_true(s->network.seed == 7);
    assert_true(s->network.jitter == 0.0);
    assert_true(s->network.jitter_seed == 3);
    assert_int_equal(s->activity.pattern, ANET_PATTERN_CORE);
    assert_true(s->activity.phi == 0.202);
    assert_true(s->activity.force == 3.0);
    assert_true(s->activity.p_on == 0.5);
    assert_true(s->activity.tau == 1.0);
    assert_int_equal(s->activity.switching, ANET_SWITCH_TELEGRAPH);
    assert_true(s->activity.seed == 1);
    assert_true(s->activity.pattern_seed == 1);
    assert_true(s->activity.cutoff == 0.01);
    assert_string_equal(s->dynamics.method, "heun");
    assert_true(s->dynamics.dt == 0.01);
    assert_true(s->dynamics.check_every == 1.0);
    assert_int_equal(s->n_stages, 1);
    assert_int_equal(s->stages[0].kind, ANET_FORCE_DEFAULT);
    assert_true(s->stages[0].time == 2000.0);
    assert_true(s->stages[0].average_from == 1800.0);
}

static void test_default_scene(void **state)
{
    (void)state;
    anet_scene *s = load_ok(NULL, NULL, 0);
    check_defaults(s);
    assert_string_equal(s->source, "<default>");
    assert_true(strlen(s->description) > 0);
    assert_true(s->stages[0].line > 0);
    assert_true(s->outputs.observables.enabled);
    assert_string_equal(s->outputs.observables.file, "observables.csv");
    assert_true(s->outputs.observables.every == 1.0);
    assert_true(s->outputs.summary.enabled);
    assert_string_equal(s->outputs.summary.file, "summary.csv");
    assert_true(s->outputs.summary.every == 1.0);
    assert_true(s->outputs.state.enabled);
    assert_string_equal(s->outputs.state.file, "state.csv");
    assert_int_equal(s->outputs.state.n_at, 1);
    assert_true(s->outputs.state.at[0] == -1.0);
    /* the built-in scene films Mov1 and keeps its last frame */
    assert_int_equal(s->n_snapshots, 1);
    assert_string_equal(s->snapshots[0].file, "final.png");
    assert_true(s->snapshots[0].at == -1.0);
    assert_true(s->outputs.movie.enabled);
    assert_string_equal(s->outputs.movie.file, "Mov1.mp4");
    assert_true(s->outputs.movie.every == 5.0);
    assert_int_equal(s->outputs.movie.fps, 30);
    assert_int_equal(s->outputs.movie.pic.width, 1280);
    assert_int_equal(s->outputs.movie.pic.height, 720);
    /* and maps the stress of the final shape, on the lattice and on the sheet */
    assert_int_equal(s->n_heatmaps, 2);
    assert_string_equal(s->heatmaps[0].file, "stress.png");
    check_heatmap_defaults(&s->heatmaps[0]);
    assert_true(s->heatmaps[0].line > 0);
    assert_string_equal(s->heatmaps[1].file, "stress_network.png");
    assert_int_equal(s->heatmaps[1].layout, ANET_LAYOUT_NETWORK);
    anet_scene_free(s);
    anet_scene_free(NULL);
}

static void test_empty_file_is_defaults(void **state)
{
    (void)state;
    anet_scene *s = load_ok("# nothing but a comment\n", NULL, 0);
    check_defaults(s);
    assert_string_equal(s->description, "");
    assert_int_equal(s->stages[0].line, 0);
    assert_false(s->outputs.observables.enabled);
    assert_false(s->outputs.summary.enabled);
    assert_false(s->outputs.state.enabled);
    assert_int_equal(s->n_snapshots, 0);
    assert_int_equal(s->n_heatmaps, 0);
    assert_false(s->outputs.movie.enabled);
    check_movie_defaults(&s->outputs.movie);
    anet_scene_free(s);
}

static void test_parse_file(void **state)
{
    (void)state;
    const char *text =
        "description = \"a test\";\n"
        "network = { rows = 12; cols = 10; keep = 0.98; seed = 11; };\n"
        "activity = {\n"
        "  pattern = \"periphery\";\n"
        "  switching = \"mean-field\";\n"
        "  force = -2;        // an integer where a float is expected\n"
        "  tau = 3;\n"
        "};\n"
        "dynamics = { method = \"rk4\"; dt = 0.005; };\n"
        "protocol = (\n"
        "  { force = 1.5; time = 10.0; },\n"
        "  { force = [0.5, 1.0]; time = 20; average_from = 5.0; },\n"
        "  { force = { from = 0; to = 1; step = 0.5; }; }\n"
        ");\n"
        "outputs = { summary = { every = 0.5; }; state = { at = ( 10, \"end\" ); }; };\n";
    anet_scene *s = load_ok(text, NULL, 0);
    assert_string_equal(s->description, "a test");
    assert_int_equal(s->network.rows, 12);
    assert_int_equal(s->network.cols, 10);
    assert_true(s->network.keep == 0.98);
    assert_true(s->network.seed == 11);
    assert_true(s->network.jitter_seed == 3);
    assert_int_equal(s->activity.pattern, ANET_PATTERN_PERIPHERY);
    assert_int_equal(s->activity.switching, ANET_SWITCH_MEAN_FIELD);
    assert_true(s->activity.force == -2.0);
    assert_true(s->activity.tau == 3.0);
    assert_true(s->activity.phi == 0.202);
    assert_string_equal(s->dynamics.method, "rk4");
    assert_true(s->dynamics.dt == 0.005);
    assert_int_equal(s->n_stages, 3);
    assert_int_equal(s->stages[0].kind, ANET_FORCE_VALUE);
    assert_true(s->stages[0].value == 1.5);
    assert_true(s->stages[0].time == 10.0);
    assert_true(s->stages[0].average_from == 9.0);
    assert_int_equal(s->stages[0].line, 11);
    assert_int_equal(s->stages[1].kind, ANET_FORCE_LIST);
    assert_int_equal(s->stages[1].n_list, 2);
    assert_true(s->stages[1].list[0] == 0.5 && s->stages[1].list[1] == 1.0);
    assert_true(s->stages[1].time == 20.0);
    assert_true(s->stages[1].average_from == 5.0);
    assert_int_equal(s->stages[1].line, 12);
    assert_int_equal(s->stages[2].kind, ANET_FORCE_SWEEP);
    assert_true(s->stages[2].from == 0.0 && s->stages[2].to == 1.0 && s->stages[2].step == 0.5);
    assert_true(s->stages[2].time == 2000.0);
    assert_true(s->stages[2].average_from == 1800.0);
    assert_int_equal(s->stages[2].line, 13);
    assert_false(s->outputs.observables.enabled);
    assert_true(s->outputs.summary.enabled);
    assert_string_equal(s->outputs.summary.file, "summary.csv");
    assert_true(s->outputs.summary.every == 0.5);
    assert_true(s->outputs.state.enabled);
    assert_string_equal(s->outputs.state.file, "state.csv");
    assert_int_equal(s->outputs.state.n_at, 2);
    assert_true(s->outputs.state.at[0] == 10.0 && s->outputs.state.at[1] == -1.0);
    assert_true(strstr(s->source, "t.scene") != NULL);
    anet_scene_free(s);
}

static void test_large_seeds(void **state)
{
    (void)state;
    /* libconfig 1.5 alone would wrap 5000000000 to 705032704 */
    anet_scene *s = load_ok("network = { seed = 5000000000; jitter_seed = 0x100000000; };\n"
                            "activity = { seed = 9223372036854775807L; pattern_seed = 4294967295; "
                            "};\n",
                            NULL, 0);
    assert_true(s->network.seed == 5000000000ULL);
    assert_true(s->network.jitter_seed == 0x100000000ULL);
    assert_true(s->activity.seed == 9223372036854775807ULL);
    assert_true(s->activity.pattern_seed == 4294967295ULL);
    anet_scene_free(s);
    expect_error("network = { seed = 99999999999999999999; };\n",
                 "t.scene:1: network.seed:", "out of range", NULL);
    expect_error("network = { seed = -1; };\n", "network.seed: -1 is out of range: must be >= 0",
                 NULL);
}

/* ------------------------------------------------------------------------ */
/* Errors                                                                    */

static void test_error_syntax(void **state)
{
    (void)state;
    expect_error("network = {\n  rows = 5 0;\n};\n", "t.scene:2: ", "syntax error", NULL);
    expect_error("network = { rows = 5; rows = 6; };\n", "t.scene:1: ", "duplicate", NULL);
    expect_error("@include \"other.scene\"\n", "t.scene:1: ", "@include", NULL);
    /* the key at fault named, and a hint: a bare word is quoted */
    expect_error("activity = {\n  pattern = core;\n};\n",
                 "t.scene:2: activity.pattern: syntax error; words are written in quotes: "
                 "pattern = \"core\";",
                 NULL);
    /* an array of one type: floats with a point, or a list to mix */
    const char *mixed = "the items of an array [ ] must all be of one type: write floats with a "
                        "point (1.0, not 1), or use a list ( ) to mix numbers and words";
    expect_error("outputs = { state = { at = [1, 2.5]; }; };\n",
                 "t.scene:1: outputs.state.at: mismatched element type in array", mixed, NULL);
    expect_error(
        "# c { (\noutputs = {\n  state = {\n    file = \"a;b\";\n    at = [1.0, \"end\"];\n"
        "  };\n};\n",
        "t.scene:5: outputs.state.at: mismatched", mixed, NULL);
    expect_error("protocol = (\n  { time = 5.0; },\n  { time = 6.0; force = [1, 2.5]; }\n);\n",
                 "t.scene:3: protocol.[1].force: mismatched", mixed, NULL);
    /* and for --set */
    expect_set_error(NULL, "outputs.state.at=[1, 2.5]", "outputs.state.at: cannot read the value",
                     mixed, NULL);
}

static void test_error_missing_file(void **state)
{
    (void)state;
    anet_error err;
    anet_error_reset(&err);
    assert_null(anet_scene_load("/nonexistent/dir/x.scene", NULL, 0, &err));
    assert_int_equal(err.status, ANET_EIO);
    assert_non_null(strstr(err.text, "/nonexistent/dir/x.scene: cannot read: "));
    assert_null(strchr(err.text, '\n'));
}

static void test_error_unknown_key(void **state)
{
    (void)state;
    expect_error("# comment\nactivity = {\n  pattern = \"core\";\n  forse = 2.0;\n};\n",
                 "t.scene:4: activity.forse: unknown key (did you mean 'activity.force'?)", NULL);
    /* the key exists in another group */
    expect_error("force = 2.0;\n", "t.scene:1: force: unknown key (did you mean 'activity.force'?)",
                 NULL);
    expect_error("forse = 2.0;\n", "forse: unknown key (did you mean 'activity.force'?)", NULL);
    expect_error("netwrok = { rows = 5; };\n", "netwrok: unknown key (did you mean 'network'?)",
                 NULL);
    expect_error("protocol = ( { time = 1.0; }, { tme = 5.0; } );\n",
                 "t.scene:1: protocol.[1].tme: unknown key (did you mean 'protocol.[1].time'?)",
                 NULL);
    expect_error("protocol = ( { force = { from = 0.0; to = 1.0; stpe = 0.1; }; } );\n",
                 "protocol.[0].force.stpe: unknown key (did you mean 'protocol.[0].force.step'?)",
                 NULL);
    /* nothing close: the known keys are listed */
    expect_error("network = { xyzzy = 1; };\n", "network.xyzzy: unknown key (known keys here: rows",
                 NULL);
}

static void test_error_type(void **state)
{
    (void)state;
    expect_error("activity = { force = \"strong\"; };\n",
                 "t.scene:1: activity.force: expected a number, got a string", NULL);
    expect_error("network = {\n rows = 2.5;\n};\n",
                 "t.scene:2: network.rows: expected an integer, got a float", NULL);
    expect_error("network = 5;\n", "network: expected a group", NULL);
    expect_error("protocol = { time = 5.0; };\n", "protocol: expected a list of groups", NULL);
    expect_error("protocol = ( { force = \"x\"; } );\n", "protocol.[0].force: expected a number",
                 NULL);
    expect_error("protocol = ( { force = ( 1.0, \"x\" ); } );\n",
                 "protocol.[0].force.[1]: expected a number, got a string", NULL);
    expect_error("outputs = { state = { at = ( 5.0, \"start\" ); }; };\n",
                 "outputs.state.at.[1]: expected a time >= 0 or \"end\"", NULL);
    expect_error("outputs = { state = { file = \"\"; }; };\n", "outputs.state.file:", "empty",
                 NULL);
    expect_error("outputs = { state = { file = \"a\\nb\"; }; };\n",
                 "outputs.state.file:", "newline", NULL);
    expect_error("description = true;\n", "description: expected a string, got a boolean", NULL);
}

static void test_error_range(void **state)
{
    (void)state;
    expect_error("network = {\n  keep = 1.5;\n};\n",
                 "t.scene:2: network.keep: 1.5 is out of range: must be in (0, 1]", NULL);
    expect_error("network = { keep = 0; };\n", "network.keep: 0 is out of range: must be in (0, 1]",
                 NULL);
    expect_error("network = { rows = 0; };\n", "network.rows: 0 is out of range: must be in [1, ",
                 NULL);
    expect_error("network = { rows = 1; cols = 1; };\n", "rows*cols = 1 is out of range", NULL);
    expect_error("network = { rows = 10000; cols = 10000; };\n", "rows*cols = 100000000", NULL);
    expect_error("dynamics = { dt = -0.01; };\n", "dynamics.dt: -0.01 is out of range: must be > 0",
                 NULL);
    expect_error("activity = { force = 1e999; };\n", "activity.force:", "finite", NULL);
    expect_error("protocol = ( { force = { from = 0.0; to = 1.0; step = 0; }; } );\n",
                 "protocol.[0].force.step: 0 is out of range: must be non-zero", NULL);
    expect_error("protocol = ( { force = { from = 0.0; to = 1.0; }; } );\n",
                 "protocol.[0].force: missing key 'step'", NULL);
    expect_error("protocol = ( { force = { from = 0.0; to = 1.0; step = 1e-9; }; } );\n",
                 "protocol.[0].force: the sweep has", NULL);
    expect_error("outputs = { state = { at = ( -2.0 ); }; };\n", "outputs.state.at.[0]: -2",
                 "out of range", NULL);
}

static void test_error_enum(void **state)
{
    (void)state;
    expect_error("activity = {\n  pattern = \"cor\";\n};\n",
                 "t.scene:2: activity.pattern: unknown pattern \"cor\"",
                 "\"uniform\", \"core\", \"periphery\", \"patches\"", "(did you mean 'core'?)",
                 NULL);
    expect_error("activity = { switching = \"meanfield\"; };\n",
                 "activity.switching:", "did you mean 'mean-field'?", NULL);
    expect_error("dynamics = { method = \"huen\"; };\n", "dynamics.method: unknown method \"huen\"",
                 "\"heun\"", "did you mean 'heun'?", NULL);
    expect_error("dynamics = { method = \"atuo\"; };\n", "\"auto\"", "did you mean 'auto'?", NULL);
}

static void test_error_protocol(void **state)
{
    (void)state;
    expect_error(
        "protocol = (\n  { time = 100.0; },\n  { time = 100.0;\n    average_from = 150.0; }\n);\n",
        "t.scene:4: protocol.[1].average_from: 150 is out of range: must be in [0, time]", NULL);
    expect_error("protocol = ();\n", "t.scene:1: protocol:", "empty", NULL);
    expect_error("protocol = [];\n", "protocol:", "empty", NULL);
    expect_error("protocol = ( { force = []; } );\n", "protocol.[0].force:", "empty", NULL);

    char text[4096] = "protocol = (";
    for (int i = 0; i <= ANET_MAX_STAGES; i++)
        strcat(text, i ? ", {}" : "{}");
    strcat(text, ");\n");
    expect_error(text, "protocol: too many stages (65; at most 64)", NULL);
}

/* ------------------------------------------------------------------------ */
/* outputs.snapshot                                                          */

static void check_snapshot_defaults(const anet_scene_snapshot *sn)
{
    assert_true(sn->at == -1.0);
    assert_int_equal(sn->color, 0);
    assert_int_equal(sn->pic.width, 1280);
    assert_int_equal(sn->pic.height, 720);
    /* the movie's overlay (issue 15: a snapshot says when and what it shows) */
    check_picture_defaults(&sn->pic, "t = {t}   f = {f}   Rg = {rg}");
}

static void test_snapshots(void **state)
{
    (void)state;
    /* an item with only its file: every other key at its default */
    anet_scene *s =
        load_ok("\noutputs = { snapshot = ( { file = \"final.png\"; } ); };\n", NULL, 0);
    assert_int_equal(s->n_snapshots, 1);
    assert_string_equal(s->snapshots[0].file, "final.png");
    check_snapshot_defaults(&s->snapshots[0]);
    assert_int_equal(s->snapshots[0].line, 2);
    /* a snapshot list alone enables none of the other outputs */
    assert_false(s->outputs.observables.enabled);
    assert_false(s->outputs.state.enabled);
    anet_scene_free(s);

    /* every key given */
    s = load_ok(
        "outputs = { snapshot = (\n"
        "  { file = \"a.png\"; at = \"end\"; color = \"links\"; width = 1280; height = 720;\n"
        "    link_width = 2.0; node_radius = 0.0; view = \"sheet\"; margin = 0.05; },\n"
        "  { file = \"b.png\"; at = 100; width = 16; height = 8192; link_width = 64;\n"
        "    node_radius = 1.5; view = \"fit\"; margin = 1; color = \"both\"; samples = 2;\n"
        "    range = 1.5; colorbar = false; overlay = \"{{t}} = {t}, {step}\"; font = \"f.ttf\";\n"
        "    font_size = 9; }\n"
        "); };\n",
        NULL, 0);
    assert_int_equal(s->n_snapshots, 2);
    check_snapshot_defaults(&s->snapshots[0]);
    assert_int_equal(s->snapshots[0].line, 2);
    const anet_scene_snapshot *b = &s->snapshots[1];
    assert_string_equal(b->file, "b.png");
    assert_true(b->at == 100.0);
    assert_int_equal(b->pic.width, 16);
    assert_int_equal(b->pic.height, 8192);
    assert_true(b->pic.link_width == 64.0);
    assert_true(b->pic.node_radius == 1.5);
    assert_int_equal(b->pic.view, ANET_VIEW_FIT);
    assert_true(b->pic.margin == 1.0);
    assert_int_equal(b->color, ANET_COLOR_BOTH);
    assert_int_equal(b->pic.samples, 2);
    assert_true(b->pic.range == 1.5);
    assert_int_equal(b->pic.colorbar, 0);
    assert_string_equal(b->pic.overlay, "{{t}} = {t}, {step}");
    assert_string_equal(b->pic.font, "f.ttf");
    assert_int_equal(b->pic.font_size, 9);
    assert_int_equal(b->line, 4);
    anet_scene_free(s);

    /* an empty list: no snapshots */
    s = load_ok("outputs = { snapshot = (); };\n", NULL, 0);
    assert_int_equal(s->n_snapshots, 0);
    anet_scene_free(s);

    /* the maximum */
    char text[8192] = "outputs = { snapshot = (";
    for (int i = 0; i < ANET_MAX_SNAPSHOTS; i++)
        snprintf(text + strlen(text), sizeof text - strlen(text), "%s{ file = \"s%d.png\"; }",
                 i ? ", " : "", i);
    strcat(text, "); };\n");
    s = load_ok(text, NULL, 0);
    assert_int_equal(s->n_snapshots, ANET_MAX_SNAPSHOTS);
    assert_string_equal(s->snapshots[ANET_MAX_SNAPSHOTS - 1].file, "s63.png");
    anet_scene_free(s);
}

static void test_error_snapshots(void **state)
{
    (void)state;
    /* no default for the file */
    expect_error("outputs = {\n  snapshot = (\n    { at = 5.0; }\n  );\n};\n",
                 "t.scene:3: outputs.snapshot.[0]: missing key 'file'", NULL);
    expect_error("outputs = { snapshot = ( { file = \"\"; } ); };\n",
                 "outputs.snapshot.[0].file:", "empty", NULL);
    /* at */
    expect_error("outputs = { snapshot = ( { file = \"a.png\"; at = \"start\"; } ); };\n",
                 "t.scene:1: outputs.snapshot.[0].at: expected a time >= 0 or \"end\", got "
                 "\"start\"",
                 NULL);
    expect_error("outputs = { snapshot = ( { file = \"a.png\"; at = -1.0; } ); };\n",
                 "outputs.snapshot.[0].at: -1 is out of range: must be >= 0 or \"end\"", NULL);
    expect_error("outputs = { snapshot = ( { file = \"a.png\"; at = ( 5.0 ); } ); };\n",
                 "outputs.snapshot.[0].at: expected a time >= 0 or \"end\", got a list", NULL);
    /* ranges */
    expect_error("outputs = { snapshot = ( { file = \"a.png\"; width = 8193; } ); };\n",
                 "outputs.snapshot.[0].width: 8193 is out of range: must be in [16, 8192]", NULL);
    expect_error("outputs = { snapshot = ( { file = \"a.png\"; height = 15; } ); };\n",
                 "outputs.snapshot.[0].height: 15 is out of range: must be in [16, 8192]", NULL);
    expect_error("outputs = { snapshot = ( { file = \"a.png\"; width = 640.0; } ); };\n",
                 "outputs.snapshot.[0].width: expected an integer, got a float", NULL);
    expect_error("outputs = { snapshot = ( { file = \"a.png\"; link_width = 0; } ); };\n",
                 "outputs.snapshot.[0].link_width: 0 is out of range: must be in (0, 64]", NULL);
    expect_error("outputs = { snapshot = ( { file = \"a.png\"; node_radius = 65; } ); };\n",
                 "outputs.snapshot.[0].node_radius: 65 is out of range: must be in [0, 64]", NULL);
    expect_error("outputs = { snapshot = ( { file = \"a.png\"; margin = 1.5; } ); };\n",
                 "outputs.snapshot.[0].margin: 1.5 is out of range: must be in [0, 1]", NULL);
    /* enums */
    expect_error("outputs = { snapshot = ( { file = \"a.png\"; view = \"shet\"; } ); };\n",
                 "outputs.snapshot.[0].view: unknown view \"shet\": must be one of \"sheet\", "
                 "\"fit\" (did you mean 'sheet'?)",
                 NULL);
    expect_error(
        "outputs = { snapshot = ( { file = \"a.png\";\n  overlay = \"t = {time}\"; } ); };\n",
        "t.scene:2: outputs.snapshot.[0].overlay: unknown placeholder '{time}' at "
        "character 5: known are {t}, {f}, {rg}, {step}, {n_on}",
        NULL);
    expect_error("outputs = { snapshot = ( { file = \"a.png\"; overlay = \"a } b\"; } ); };\n",
                 "outputs.snapshot.[0].overlay: a '}' without its '{' at character 3", NULL);
    expect_error("outputs = { snapshot = ( { file = \"a.png\"; samples = 17; } ); };\n",
                 "outputs.snapshot.[0].samples: 17 is out of range: must be in [0, 16]", NULL);
    expect_error("outputs = { snapshot = ( { file = \"a.png\"; range = 0.0; } ); };\n",
                 "outputs.snapshot.[0].range: 0 is out of range: must be > 0 or \"auto\"", NULL);
    expect_error("outputs = { snapshot = ( { file = \"a.png\"; color = \"link\"; } ); };\n",
                 "outputs.snapshot.[0].color: unknown color \"link\"", "did you mean 'links'?",
                 NULL);
    /* keys and types */
    expect_error(
        "outputs = { snapshot = ( { file = \"a.png\"; veiw = \"fit\"; } ); };\n",
        "outputs.snapshot.[0].veiw: unknown key (did you mean 'outputs.snapshot.[0].view'?)", NULL);
    expect_error("outputs = { snapshots = ( { file = \"a.png\"; } ); };\n",
                 "outputs.snapshots: unknown key (did you mean 'outputs.snapshot'?)", NULL);
    expect_error("margin = 0.1;\n",
                 "margin: unknown key (did you mean 'outputs.snapshot.[0].margin'?)", NULL);
    expect_error("outputs = { snapshot = { file = \"a.png\"; }; };\n",
                 "outputs.snapshot: expected a list of groups", NULL);
    expect_error("outputs = { snapshot = ( \"a.png\" ); };\n",
                 "outputs.snapshot.[0]: expected a group", NULL);
    /* two snapshots, one file: both indices named, at the second */
    expect_error("outputs = { snapshot = (\n"
                 "  { file = \"a.png\"; },\n"
                 "  { file = \"b.png\"; },\n"
                 "  { at = 5.0;\n"
                 "    file = \"a.png\"; }\n"
                 "); };\n",
                 "t.scene:5: outputs.snapshot.[2].file: \"a.png\" is also the file of "
                 "outputs.snapshot.[0]",
                 NULL);
    /* too many */
    char text[8192] = "outputs = { snapshot = (";
    for (int i = 0; i <= ANET_MAX_SNAPSHOTS; i++)
        snprintf(text + strlen(text), sizeof text - strlen(text), "%s{ file = \"s%d.png\"; }",
                 i ? ", " : "", i);
    strcat(text, "); };\n");
    expect_error(text, "t.scene:1: outputs.snapshot: too many snapshots (65; at most 64)", NULL);
}

/* ------------------------------------------------------------------------ */
/* outputs.movie                                                             */

static void test_movie(void **state)
{
    (void)state;
    /* present and empty: enabled, every key at its default */
    anet_scene *s = load_ok("outputs = { movie = { }; };\n", NULL, 0);
    assert_true(s->outputs.movie.enabled);
    check_movie_defaults(&s->outputs.movie);
    assert_false(s->outputs.observables.enabled);
    assert_int_equal(s->n_snapshots, 0);
    anet_scene_free(s);

    /* every key given, at the values of the defaults */
    s = load_ok("outputs = { movie = { file = \"movie.mp4\"; every = 5.0; fps = 30; width = 1280;\n"
                "  height = 720; color = \"links\"; crf = 9; preset = \"veryfast\";\n"
                "  link_width = 2.0; node_radius = 0.0; view = \"sheet\"; margin = 0.05;\n"
                "  from = 0.0; to = \"end\"; }; };\n",
                NULL, 0);
    assert_true(s->outputs.movie.enabled);
    check_movie_defaults(&s->outputs.movie);
    anet_scene_free(s);

    /* every key given, none at its default; odd sizes are allowed, integers
     * are read as numbers, to may equal from */
    s = load_ok(
        "outputs = {\n"
        "  snapshot = ( { file = \"final.png\"; } );\n"
        "  movie = { file = \"/abs/Mov1.mp4\"; every = 0.25; from = 100; to = 100;\n"
        "            fps = 240; width = 1281; height = 721; crf = 51; preset = \"veryslow\";\n"
        "            link_width = 64; node_radius = 1.5; view = \"fit\"; margin = 1; };\n"
        "};\n",
        NULL, 0);
    const anet_scene_movie *mv = &s->outputs.movie;
    assert_true(mv->enabled);
    assert_string_equal(mv->file, "/abs/Mov1.mp4");
    assert_true(mv->every == 0.25);
    assert_true(mv->from == 100.0);
    assert_true(mv->to == 100.0);
    assert_int_equal(mv->fps, 240);
    assert_int_equal(mv->pic.width, 1281);
    assert_int_equal(mv->pic.height, 721);
    assert_int_equal(mv->crf, 51);
    assert_string_equal(mv->preset, "veryslow");
    assert_true(mv->pic.link_width == 64.0);
    assert_true(mv->pic.node_radius == 1.5);
    assert_int_equal(mv->pic.view, ANET_VIEW_FIT);
    assert_true(mv->pic.margin == 1.0);
    assert_int_equal(s->n_snapshots, 1);
    anet_scene_free(s);

    /* the lower ends, and every preset */
    static const char *const presets[] = {"ultrafast", "superfast", "veryfast", "faster",
                                          "fast",      "medium",    "slow",     "slower",
                                          "veryslow",  "placebo"};
    for (size_t i = 0; i < sizeof presets / sizeof presets[0]; i++) {
        char text[256];
        snprintf(text, sizeof text,
                 "outputs = { movie = { preset = \"%s\"; fps = 1; crf = 0; width = 16;"
                 " height = 16; every = 1e-9; to = 0; }; };\n",
                 presets[i]);
        s = load_ok(text, NULL, 0);
        assert_string_equal(s->outputs.movie.preset, presets[i]);
        assert_int_equal(s->outputs.movie.fps, 1);
        assert_int_equal(s->outputs.movie.crf, 0);
        assert_true(s->outputs.movie.to == 0.0);
        anet_scene_free(s);
    }
}

static void test_error_movie(void **state)
{
    (void)state;
    /* preset */
    expect_error("outputs = {\n  movie = {\n    preset = \"veryfst\";\n  };\n};\n",
                 "t.scene:3: outputs.movie.preset: unknown preset \"veryfst\": must be one of "
                 "\"ultrafast\", \"superfast\", \"veryfast\", \"faster\", \"fast\", "
                 "\"medium\", \"slow\", \"slower\", \"veryslow\", \"placebo\" (did you mean "
                 "'veryfast'?)",
                 NULL);
    expect_error("outputs = { movie = { preset = \"insane\"; }; };\n",
                 "outputs.movie.preset: unknown preset \"insane\"", NULL);
    expect_error("outputs = { movie = { preset = 3; }; };\n",
                 "outputs.movie.preset: expected a string, got an integer (3)", NULL);
    /* ranges */
    expect_error("outputs = { movie = { fps = 0; }; };\n",
                 "t.scene:1: outputs.movie.fps: 0 is out of range: must be in [1, 240]", NULL);
    expect_error("outputs = { movie = { fps = 241; }; };\n",
                 "outputs.movie.fps: 241 is out of range: must be in [1, 240]", NULL);
    expect_error("outputs = { movie = { fps = 29.97; }; };\n",
                 "outputs.movie.fps: expected an integer, got a float", NULL);
    expect_error("outputs = { movie = { crf = 52; }; };\n",
                 "outputs.movie.crf: 52 is out of range: must be in [0, 51]", NULL);
    expect_error("outputs = { movie = { crf = -1; }; };\n",
                 "outputs.movie.crf: -1 is out of range: must be in [0, 51]", NULL);
    expect_error("outputs = { movie = { every = 0; }; };\n",
                 "outputs.movie.every: 0 is out of range: must be > 0", NULL);
    expect_error("outputs = { movie = { every = -5.0; }; };\n",
                 "outputs.movie.every: -5 is out of range: must be > 0", NULL);
    expect_error("outputs = { movie = { from = -1.0; }; };\n",
                 "outputs.movie.from: -1 is out of range: must be >= 0", NULL);
    expect_error("outputs = { movie = { width = 15; }; };\n",
                 "outputs.movie.width: 15 is out of range: must be in [16, 8192]", NULL);
    expect_error("outputs = { movie = { height = 8193; }; };\n",
                 "outputs.movie.height: 8193 is out of range: must be in [16, 8192]", NULL);
    expect_error("outputs = { movie = { link_width = 0; }; };\n",
                 "outputs.movie.link_width: 0 is out of range: must be in (0, 64]", NULL);
    expect_error("outputs = { movie = { node_radius = 65; }; };\n",
                 "outputs.movie.node_radius: 65 is out of range: must be in [0, 64]", NULL);
    expect_error("outputs = { movie = { margin = 1.5; }; };\n",
                 "outputs.movie.margin: 1.5 is out of range: must be in [0, 1]", NULL);
    /* to: a time >= from, or "end" */
    expect_error("outputs = {\n  movie = { from = 100.0;\n    to = 50.0; };\n};\n",
                 "t.scene:3: outputs.movie.to: 50 is out of range: must be >= from or \"end\" "
                 "(from = 100)",
                 NULL);
    expect_error("outputs = { movie = { to = -1.0; }; };\n",
                 "outputs.movie.to: -1 is out of range: must be >= 0 or \"end\"", NULL);
    expect_error("outputs = { movie = { to = \"start\"; }; };\n",
                 "outputs.movie.to: expected a time >= 0 or \"end\", got \"start\"", NULL);
    /* the snapshots' enums */
    expect_error("outputs = { movie = { color = \"stres\"; }; };\n",
                 "outputs.movie.color: unknown color \"stres\": must be one of \"links\", "
                 "\"stress\", \"both\" (did you mean 'stress'?)",
                 NULL);
    expect_error("outputs = { movie = { overlay = \"Rg = {rg\"; }; };\n",
                 "outputs.movie.overlay: unknown placeholder '{rg' at character 6", NULL);
    expect_error("outputs = { movie = { passive_color = \"blue\"; }; };\n",
                 "outputs.movie.passive_color: 'blue' is not a colour: write \"#rrggbb\"", NULL);
    expect_error("outputs = { movie = { background = \"#12345g\"; }; };\n",
                 "outputs.movie.background: '#12345g' is not a colour", NULL);
    expect_error("outputs = { movie = { font_size = 2; }; };\n",
                 "outputs.movie.font_size: 2 is out of range: must be in [4, 200]", NULL);
    expect_error("outputs = { movie = { view = \"shet\"; }; };\n",
                 "outputs.movie.view: unknown view \"shet\": must be one of \"sheet\", \"fit\" "
                 "(did you mean 'sheet'?)",
                 NULL);
    /* the links' level of detail: a clear error naming file, line and key */
    expect_error("outputs = { movie = {\n  lod = \"face\"; }; };\n",
                 "t.scene:2: outputs.movie.lod: unknown lod \"face\": must be one of \"auto\", "
                 "\"links\", \"faces\" (did you mean 'faces'?)",
                 NULL);
    expect_error("outputs = { snapshot = ( { file = \"a.png\";\n lod = \"triangles\"; } ); };\n",
                 "t.scene:2: outputs.snapshot.[0].lod: unknown lod \"triangles\": must be one of "
                 "\"auto\", \"links\", \"faces\"",
                 NULL);
    expect_error("outputs = { movie = { lod = 2; }; };\n", "outputs.movie.lod:", NULL);
    expect_set_error("", "outputs.movie.lod=\"fast\"", "outputs.movie.lod: unknown lod \"fast\"",
                     NULL);
    /* file */
    expect_error("outputs = { movie = { file = \"\"; }; };\n", "outputs.movie.file:", "empty",
                 NULL);
    /* keys and types */
    expect_error("outputs = { movie = { fsp = 30; }; };\n",
                 "outputs.movie.fsp: unknown key (did you mean 'outputs.movie.fps'?)", NULL);
    expect_error("outputs = { moive = { }; };\n",
                 "outputs.moive: unknown key (did you mean 'outputs.movie'?)", NULL);
    expect_error("crf = 20;\n", "crf: unknown key (did you mean 'outputs.movie.crf'?)", NULL);
    expect_error("outputs = { movie = \"a.mp4\"; };\n",
                 "outputs.movie: expected a group { ... }, got a string", NULL);
    expect_error("outputs = { movie = ( { } ); };\n", "outputs.movie: expected a group", NULL);

    /* the file of a snapshot: both named, at the movie's file */
    expect_error("outputs = {\n"
                 "  snapshot = ( { file = \"a.png\"; }, { file = \"b.mp4\"; } );\n"
                 "  movie = {\n"
                 "    file = \"b.mp4\"; };\n"
                 "};\n",
                 "t.scene:4: outputs.movie.file: \"b.mp4\" is also the file of "
                 "outputs.snapshot.[1]: the movie needs a file of its own",
                 NULL);
    /* the movie's default file: at the snapshot's */
    expect_error("outputs = {\n"
                 "  movie = { every = 1.0; };\n"
                 "  snapshot = ( { file = \"movie.mp4\"; } );\n"
                 "};\n",
                 "t.scene:3: outputs.snapshot.[0].file: \"movie.mp4\" is also the file of "
                 "outputs.movie (its default): the movie needs a file of its own",
                 NULL);
    /* no movie, no clash */
    anet_scene *s = load_ok("outputs = { snapshot = ( { file = \"movie.mp4\"; } ); };\n", NULL, 0);
    assert_false(s->outputs.movie.enabled);
    anet_scene_free(s);
}

/* ------------------------------------------------------------------------ */
/* outputs.heatmap                                                           */

static void test_heatmaps(void **state)
{
    (void)state;
    /* an item with only its file: every other key at its default */
    anet_scene *s =
        load_ok("\noutputs = { heatmap = ( { file = \"stress.png\"; } ); };\n", NULL, 0);
    assert_int_equal(s->n_heatmaps, 1);
    assert_string_equal(s->heatmaps[0].file, "stress.png");
    check_heatmap_defaults(&s->heatmaps[0]);
    assert_int_equal(s->heatmaps[0].line, 2);
    assert_int_equal(s->n_snapshots, 0);
    assert_false(s->outputs.movie.enabled);
    anet_scene_free(s);

    /* every key given: at their defaults, then none at its default */
    s = load_ok("outputs = { heatmap = (\n"
                "  { file = \"a.png\"; at = \"end\"; layout = \"lattice\"; scale = \"auto\";\n"
                "    axes = true; range = \"auto\"; colormap = \"coolwarm\"; colorbar = true;\n"
                "    title = true; },\n"
                "  { file = \"b.png\"; at = 100; scale = 64; range = 2.5; colorbar = false;\n"
                "    title = FALSE; axes = false; colormap = \"viridis\"; },\n"
                "  { file = \"c.png\"; at = 0; scale = 1; range = 1e-3;\n"
                "    colormap = \"blue-white-red\"; }\n"
                "); };\n",
                NULL, 0);
    assert_int_equal(s->n_heatmaps, 3);
    check_heatmap_defaults(&s->heatmaps[0]);
    assert_int_equal(s->heatmaps[0].line, 2);
    const anet_scene_heatmap *b = &s->heatmaps[1];
    assert_string_equal(b->file, "b.png");
    assert_true(b->at == 100.0);
    assert_int_equal(b->scale, 64);
    assert_true(b->pic.range == 2.5);
    assert_int_equal(b->pic.colorbar, 0);
    assert_int_equal(b->title, 0);
    assert_int_equal(b->axes, 0);
    assert_string_equal(anet_scene_colormap(b->pic.colormap), "viridis");
    assert_int_equal(b->line, 5);
    assert_true(s->heatmaps[2].at == 0.0);
    assert_int_equal(s->heatmaps[2].scale, 1);
    assert_true(s->heatmaps[2].pic.range == 1e-3);
    /* the name of earlier versions: kept as written, drawn as coolwarm */
    assert_string_equal(anet_scene_colormap_names()[s->heatmaps[2].pic.colormap], "blue-white-red");
    assert_string_equal(anet_scene_colormap(s->heatmaps[2].pic.colormap), "coolwarm");
    anet_scene_free(s);

    /* beside a snapshot and a movie, each with a file of its own */
    s = load_ok("outputs = { snapshot = ( { file = \"final.png\"; } );\n"
                "  movie = { }; heatmap = ( { file = \"stress.png\"; } ); };\n",
                NULL, 0);
    assert_int_equal(s->n_snapshots, 1);
    assert_int_equal(s->n_heatmaps, 1);
    assert_true(s->outputs.movie.enabled);
    anet_scene_free(s);

    /* an empty list; the maximum */
    s = load_ok("outputs = { heatmap = (); };\n", NULL, 0);
    assert_int_equal(s->n_heatmaps, 0);
    anet_scene_free(s);
    char text[8192] = "outputs = { heatmap = (";
    for (int i = 0; i < ANET_MAX_HEATMAPS; i++)
        snprintf(text + strlen(text), sizeof text - strlen(text), "%s{ file = \"h%d.png\"; }",
                 i ? ", " : "", i);
    strcat(text, "); };\n");
    s = load_ok(text, NULL, 0);
    assert_int_equal(s->n_heatmaps, ANET_MAX_HEATMAPS);
    assert_string_equal(s->heatmaps[ANET_MAX_HEATMAPS - 1].file, "h63.png");
    anet_scene_free(s);
}

static void test_error_heatmaps(void **state)
{
    (void)state;
    /* file: required, non-empty */
    expect_error("outputs = {\n  heatmap = (\n    { scale = 4; }\n  );\n};\n",
                 "t.scene:3: outputs.heatmap.[0]: missing key 'file' (it has no default)", NULL);
    expect_error("outputs = { heatmap = ( { file = \"\"; } ); };\n",
                 "outputs.heatmap.[0].file:", "empty", NULL);
    /* layout: "lattic" a near miss; the network map's size */
    expect_error("outputs = { heatmap = ( { file = \"h.png\";\n  layout = \"network\"; "
                 "width = 8; } ); };\n",
                 "t.scene:2: outputs.heatmap.[0].width: 8 is out of range: must be in [16, 8192]",
                 NULL);
    expect_error("outputs = { heatmap = ( { file = \"h.png\"; layout = \"lattic\"; } ); };\n",
                 "outputs.heatmap.[0].layout: unknown layout \"lattic\": must be one of "
                 "\"lattice\", \"network\" (did you mean 'lattice'?)",
                 NULL);
    expect_error("outputs = { heatmap = ( { file = \"h.png\"; colormap = \"jet\"; } ); };\n",
                 "outputs.heatmap.[0].colormap: unknown colormap \"jet\": must be one of "
                 "\"coolwarm\", \"viridis\", \"blue-white-red\"",
                 NULL);
    expect_error("outputs = { snapshot = ( { file = \"s.png\"; colormap = \"viridi\"; } ); };\n",
                 "outputs.snapshot.[0].colormap: unknown colormap \"viridi\"",
                 "(did you mean 'viridis'?)", NULL);
    expect_error("outputs = { heatmap = ( { file = \"h.png\"; colormap = \"blue-white-rd\"; } ); "
                 "};\n",
                 "did you mean 'blue-white-red'?", NULL);
    /* scale: an integer in [1, 64] or "auto" */
    expect_error("outputs = { heatmap = ( { file = \"h.png\"; scale = 0; } ); };\n",
                 "outputs.heatmap.[0].scale: 0 is out of range: must be in [1, 64] or \"auto\"",
                 NULL);
    expect_error("outputs = { heatmap = ( { file = \"h.png\"; scale = 65; } ); };\n",
                 "outputs.heatmap.[0].scale: 65 is out of range: must be in [1, 64] or \"auto\"",
                 NULL);
    expect_error("outputs = { heatmap = ( { file = \"h.png\"; scale = 8.0; } ); };\n",
                 "outputs.heatmap.[0].scale: expected an integer or \"auto\", got a float", NULL);
    expect_error("outputs = { heatmap = ( { file = \"h.png\"; scale = \"aut\"; } ); };\n",
                 "outputs.heatmap.[0].scale: expected an integer or \"auto\", got \"aut\" (did "
                 "you mean 'auto'?)",
                 NULL);
    /* range: a number > 0 or "auto" */
    expect_error("outputs = { heatmap = ( { file = \"h.png\"; range = -1; } ); };\n",
                 "outputs.heatmap.[0].range: -1 is out of range: must be > 0 or \"auto\"", NULL);
    expect_error("outputs = { heatmap = ( { file = \"h.png\"; range = 0.0; } ); };\n",
                 "outputs.heatmap.[0].range: 0 is out of range: must be > 0 or \"auto\"", NULL);
    expect_error("outputs = { heatmap = ( { file = \"h.png\"; range = \"autoo\"; } ); };\n",
                 "outputs.heatmap.[0].range: expected a number > 0 or \"auto\", got \"autoo\" "
                 "(did you mean 'auto'?)",
                 NULL);
    expect_error("outputs = { heatmap = ( { file = \"h.png\"; range = [1.0]; } ); };\n",
                 "outputs.heatmap.[0].range: expected a number > 0 or \"auto\", got an array",
                 NULL);
    expect_error("outputs = { heatmap = ( { file = \"h.png\"; range = 1e999; } ); };\n",
                 "outputs.heatmap.[0].range:", "not finite", NULL);
    /* at, as a snapshot's */
    expect_error("outputs = { heatmap = ( { file = \"h.png\"; at = \"ende\"; } ); };\n",
                 "outputs.heatmap.[0].at: expected a time >= 0 or \"end\", got \"ende\" (did you "
                 "mean 'end'?)",
                 NULL);
    expect_error("outputs = { heatmap = ( { file = \"h.png\"; at = -5; } ); };\n",
                 "outputs.heatmap.[0].at: -5 is out of range: must be >= 0 or \"end\"", NULL);
    /* booleans */
    expect_error("outputs = { heatmap = ( { file = \"h.png\";\n  colorbar = 1; } ); };\n",
                 "t.scene:2: outputs.heatmap.[0].colorbar: expected true or false, got an "
                 "integer (1)",
                 NULL);
    expect_error("outputs = { heatmap = ( { file = \"h.png\"; title = \"yes\"; } ); };\n",
                 "outputs.heatmap.[0].title: expected true or false, got a string (\"yes\")", NULL);
    /* keys and types */
    expect_error("outputs = { heatmap = ( { file = \"h.png\"; scael = 4; } ); };\n",
                 "outputs.heatmap.[0].scael: unknown key (did you mean "
                 "'outputs.heatmap.[0].scale'?)",
                 NULL);
    expect_error("outputs = { heatmaps = ( { file = \"h.png\"; } ); };\n",
                 "outputs.heatmaps: unknown key (did you mean 'outputs.heatmap'?)", NULL);
    expect_error("outputs = { heatmap = { file = \"h.png\"; }; };\n",
                 "outputs.heatmap: expected a list of groups", NULL);
    expect_error("outputs = { heatmap = ( \"h.png\" ); };\n",
                 "outputs.heatmap.[0]: expected a group", NULL);
    /* files: not another heat map's, a snapshot's or the movie's; both named */
    expect_error("outputs = { heatmap = (\n"
                 "  { file = \"a.png\"; },\n"
                 "  { file = \"a.png\"; }\n"
                 "); };\n",
                 "t.scene:3: outputs.heatmap.[1].file: \"a.png\" is also the file of "
                 "outputs.heatmap.[0]: each heat map needs a file of its own",
                 NULL);
    expect_error("outputs = {\n"
                 "  heatmap = ( { file = \"h.png\"; }, { file = \"final.png\"; } );\n"
                 "  snapshot = ( { file = \"final.png\"; } );\n"
                 "};\n",
                 "t.scene:2: outputs.heatmap.[1].file: \"final.png\" is also the file of "
                 "outputs.snapshot.[0]: each heat map needs a file of its own",
                 NULL);
    expect_error("outputs = {\n"
                 "  movie = {\n"
                 "    file = \"m.png\"; };\n"
                 "  heatmap = ( { file = \"m.png\"; } );\n"
                 "};\n",
                 "t.scene:3: outputs.movie.file: \"m.png\" is also the file of "
                 "outputs.heatmap.[0]: the movie needs a file of its own",
                 NULL);
    expect_error("outputs = { movie = { };\n"
                 "  heatmap = ( { file = \"movie.mp4\"; } ); };\n",
                 "t.scene:2: outputs.heatmap.[0].file: \"movie.mp4\" is also the file of "
                 "outputs.movie (its default): the movie needs a file of its own",
                 NULL);
    /* too many */
    char text[8192] = "outputs = { heatmap = (";
    for (int i = 0; i <= ANET_MAX_HEATMAPS; i++)
        snprintf(text + strlen(text), sizeof text - strlen(text), "%s{ file = \"h%d.png\"; }",
                 i ? ", " : "", i);
    strcat(text, "); };\n");
    expect_error(text, "t.scene:1: outputs.heatmap: too many heat maps (65; at most 64)", NULL);
}

static void test_set_heatmaps(void **state)
{
    (void)state;
    /* the built-in scene's heat map, key by key */
    const char *keys[] = {"outputs.heatmap.[0].range=2.5",   "outputs.heatmap.[0].colorbar=false",
                          "outputs.heatmap.[0].title=false", "outputs.heatmap.[0].scale=3",
                          "outputs.heatmap.[0].at=100",      "outputs.heatmap.[0].layout=lattice"};
    anet_scene *s = load_ok(NULL, keys, 6);
    assert_int_equal(s->n_heatmaps, 2);
    const anet_scene_heatmap *hm = &s->heatmaps[0];
    assert_string_equal(hm->file, "stress.png");
    assert_true(hm->pic.range == 2.5);
    assert_int_equal(hm->pic.colorbar, 0);
    assert_int_equal(hm->title, 0);
    assert_int_equal(hm->scale, 3);
    assert_true(hm->at == 100.0);
    assert_int_equal(hm->layout, ANET_LAYOUT_LATTICE);
    assert_true(hm->line > 0); /* the item keeps its line */
    anet_scene_free(s);

    /* back to the words and to true */
    const char *words[] = {"outputs.heatmap.[0].range=2.5", "outputs.heatmap.[0].range=auto",
                           "outputs.heatmap.[0].at=end", "outputs.heatmap.[0].colorbar=false",
                           "outputs.heatmap.[0].colorbar=true"};
    s = load_ok(NULL, words, 5);
    check_heatmap_defaults(&s->heatmaps[0]);
    anet_scene_free(s);

    /* appending to a scene without heat maps (outputs is created), then
     * filling the new items */
    const char *append[] = {"outputs.heatmap.[0].file=first.png",
                            "outputs.heatmap.[0].range=\"auto\"",
                            "outputs.heatmap.[1]={ file = \"second.png\"; colorbar = false; }",
                            "outputs.heatmap.[1].scale=16"};
    s = load_ok("network = { rows = 4; };\n", append, 4);
    assert_int_equal(s->n_heatmaps, 2);
    assert_string_equal(s->heatmaps[0].file, "first.png");
    check_heatmap_defaults(&s->heatmaps[0]);
    assert_int_equal(s->heatmaps[0].line, 0);
    assert_string_equal(s->heatmaps[1].file, "second.png");
    assert_int_equal(s->heatmaps[1].pic.colorbar, 0);
    assert_int_equal(s->heatmaps[1].scale, 16);
    assert_false(s->outputs.state.enabled);
    anet_scene_free(s);

    /* the whole list */
    const char *none[] = {"outputs.heatmap=()"};
    s = load_ok(NULL, none, 1);
    assert_int_equal(s->n_heatmaps, 0);
    assert_int_equal(s->n_snapshots, 1);
    anet_scene_free(s);

    /* errors */
    expect_set_error(NULL, "outputs.heatmap.[0].colorbar=1",
                     "--set 'outputs.heatmap.[0].colorbar=1': outputs.heatmap.[0].colorbar: "
                     "expected true or false, got an integer (1)",
                     NULL);
    expect_set_error(NULL, "outputs.heatmap.[0].colorbar=yes",
                     "--set 'outputs.heatmap.[0].colorbar=yes': outputs.heatmap.[0].colorbar: "
                     "cannot read the value \"yes\"",
                     "expected true or false", NULL);
    expect_set_error(NULL, "outputs.heatmap.[0].range=autoo",
                     "--set 'outputs.heatmap.[0].range=autoo': outputs.heatmap.[0].range: "
                     "expected a number > 0 or \"auto\", got \"autoo\" (did you mean 'auto'?)",
                     NULL);
    expect_set_error(NULL, "outputs.heatmap.[0].range=-1",
                     "outputs.heatmap.[0].range: -1 is out of range: must be > 0 or \"auto\"",
                     NULL);
    expect_set_error(NULL, "outputs.heatmap.[0].layout=networks",
                     "--set 'outputs.heatmap.[0].layout=networks': outputs.heatmap.[0].layout: "
                     "unknown layout \"networks\"",
                     "did you mean 'network'?", NULL);
    expect_set_error(NULL, "outputs.heatmap.[0].scale=0",
                     "outputs.heatmap.[0].scale: 0 is out of range: must be in [1, 64]", NULL);
    expect_set_error(
        NULL, "outputs.heatmap.[3].scale=4",
        "outputs.heatmap.[3]: index out of range: outputs.heatmap has 2 heat maps (use "
        "[2] to append one)",
        NULL);
    expect_set_error(NULL, "outputs.heatmap.[2].scale=4",
                     "--set 'outputs.heatmap.[2].scale=4': outputs.heatmap.[2]: missing key "
                     "'file'",
                     NULL);
    /* a clash made by a --set names the --set and both images */
    expect_set_error(NULL, "outputs.heatmap.[0].file=final.png",
                     "--set 'outputs.heatmap.[0].file=final.png': outputs.heatmap.[0].file: "
                     "\"final.png\" is also the file of outputs.snapshot.[0]: each heat map needs "
                     "a file of its own",
                     NULL);
    expect_set_error(NULL, "outputs.snapshot.[0].file=stress.png",
                     "--set 'outputs.snapshot.[0].file=stress.png': outputs.snapshot.[0].file: "
                     "\"stress.png\" is also the file of outputs.heatmap.[0]: each snapshot needs "
                     "a file of its own",
                     NULL);
    expect_set_error(NULL, "outputs.movie.file=stress.png",
                     "--set 'outputs.movie.file=stress.png': outputs.movie.file: \"stress.png\" is "
                     "also the file of outputs.heatmap.[0]: the movie needs a file of its own",
                     NULL);
    expect_set_error(NULL, "outputs.heatmap.[2]={ file = \"stress.png\"; }",
                     "outputs.heatmap.[2].file: \"stress.png\" is also the file of "
                     "outputs.heatmap.[0]",
                     NULL);
}

/* ------------------------------------------------------------------------ */
/* --set                                                                     */

static void test_set_scalar(void **state)
{
    (void)state;
    const char *sets[] = {"activity.force=1.5",       "network.rows = 12",
                          "activity.pattern=uniform", "activity.switching=\"frozen\"",
                          "description=two words",    "network.seed=5000000000"};
    anet_scene *s = load_ok(NULL, sets, 6);
    assert_true(s->activity.force == 1.5);
    assert_int_equal(s->network.rows, 12);
    assert_int_equal(s->activity.pattern, ANET_PATTERN_UNIFORM);
    assert_int_equal(s->activity.switching, ANET_SWITCH_FROZEN);
    assert_string_equal(s->description, "two words");
    assert_true(s->network.seed == 5000000000ULL);
    anet_scene_free(s);

    /* sets apply in order; the last one wins */
    const char *twice[] = {"activity.force=1", "activity.force=2"};
    s = load_ok(NULL, twice, 2);
    assert_true(s->activity.force == 2.0);
    anet_scene_free(s);

    /* an override creates the groups it needs, which enables an output */
    const char *out[] = {"outputs.state.at=( 5.0, \"end\" )"};
    s = load_ok("network = { rows = 4; };\n", out, 1);
    assert_int_equal(s->network.rows, 4);
    assert_true(s->outputs.state.enabled);
    assert_false(s->outputs.observables.enabled);
    assert_int_equal(s->outputs.state.n_at, 2);
    assert_true(s->outputs.state.at[0] == 5.0 && s->outputs.state.at[1] == -1.0);
    anet_scene_free(s);

    /* a list of one item takes the bare item, "end" unquoted as other time keys do */
    const char *bare[][2] = {{"outputs.state.at=end", NULL}, {"outputs.state.at=7.5", NULL}};
    const double bare_at[] = {-1.0, 7.5};
    for (int k = 0; k < 2; k++) {
        s = load_ok(NULL, bare[k], 1);
        assert_int_equal(s->outputs.state.n_at, 1);
        assert_true(s->outputs.state.at[0] == bare_at[k]);
        anet_scene_free(s);
    }

    /* the description notes the overrides (it may describe what they changed) */
    const char *rows[] = {"network.rows=12", "activity.force=1.5"};
    s = load_ok("description = \"a 50 x 50 sheet\";\n", rows, 2);
    assert_string_equal(s->description, "a 50 x 50 sheet"); /* the loader leaves it */
    anet_scene_note_overrides(s, rows, 2);
    assert_string_equal(s->description,
                        "a 50 x 50 sheet (with --set network.rows=12, activity.force=1.5)");
    anet_scene_free(s);
    const char *own[] = {"network.rows=12", "description=\"12 x 12\""};
    s = load_ok("description = \"a 50 x 50 sheet\";\n", own, 2);
    anet_scene_note_overrides(s, own, 2);
    assert_string_equal(s->description, "12 x 12");
    anet_scene_free(s);
    s = load_ok("network = { rows = 4; };\n", rows, 1); /* no description: none noted */
    anet_scene_note_overrides(s, rows, 1);
    assert_string_equal(s->description, "");
    anet_scene_free(s);
    const char *many[64];
    char item[64][48];
    for (int k = 0; k < 64; k++) {
        snprintf(item[k], sizeof item[k], "activity.force=%d.000000000000000", k + 1);
        many[k] = item[k];
    }
    s = load_ok("description = \"d\";\n", many, 64);
    anet_scene_note_overrides(s, many, 64);
    assert_int_equal(strlen(s->description), ANET_DESC_MAX - 1);
    assert_string_equal(s->description + ANET_DESC_MAX - 5, "...)");
    assert_true(strncmp(s->description, "d (with --set activity.force=1.0", 32) == 0);
    anet_scene_free(s);

    /* a whole group replaces the group */
    const char *group[] = {"network={ cols = 3; }"};
    s = load_ok("network = { rows = 4; keep = 0.5; };\n", group, 1);
    assert_int_equal(s->network.rows, 50);
    assert_int_equal(s->network.cols, 3);
    assert_true(s->network.keep == 1.0);
    anet_scene_free(s);
}

static void test_set_protocol(void **state)
{
    (void)state;
    const char *time5[] = {"protocol.[0].time=5"};

    /* the built-in scene */
    anet_scene *s = load_ok(NULL, time5, 1);
    assert_int_equal(s->n_stages, 1);
    assert_true(s->stages[0].time == 5.0);
    assert_true(s->stages[0].average_from == 4.5);
    anet_scene_free(s);

    /* [*]: every stage; a list the scene lacks refused */
    const char *every[] = {"protocol.[*].time=5.0", "protocol.[*].average_from=4.0"};
    s = load_ok(
        "protocol = ( { time = 10.0; }, { force = 2.0; time = 20.0; average_from = 0.0; },\n"
        "  { time = 30.0; } );\n",
        every, 2);
    assert_int_equal(s->n_stages, 3);
    for (int k = 0; k < 3; k++)
        assert_true(s->stages[k].time == 5.0 && s->stages[k].average_from == 4.0);
    assert_true(s->stages[1].value == 2.0);
    anet_scene_free(s);
    s = load_ok("network = { rows = 4; };\n", every, 1); /* the default one stage */
    assert_int_equal(s->n_stages, 1);
    assert_true(s->stages[0].time == 5.0);
    anet_scene_free(s);
    expect_set_error("network = { rows = 4; };\n", "outputs.snapshot.[*].width=64",
                     "outputs.snapshot: the scene has no list outputs.snapshot to set every item",
                     NULL);
    expect_set_error(NULL, "protocol.[*].list.[*]=1.0", "[*] stands for every item of a list",
                     NULL);
    expect_set_error(NULL, "protocol.[*].tme=1.0", "protocol.[0].tme: unknown key", NULL);

    /* a file without a protocol: the default protocol is materialised */
    s = load_ok("network = { rows = 4; };\n", time5, 1);
    assert_int_equal(s->n_stages, 1);
    assert_int_equal(s->stages[0].kind, ANET_FORCE_DEFAULT);
    assert_true(s->stages[0].time == 5.0);
    assert_true(s->stages[0].average_from == 4.5);
    assert_int_equal(s->stages[0].line, 0);
    anet_scene_free(s);

    /* a file with one: the stage keeps its other keys and its line */
    s = load_ok("\nprotocol = (\n { force = 2.0; time = 100.0; }\n);\n", time5, 1);
    assert_int_equal(s->n_stages, 1);
    assert_int_equal(s->stages[0].kind, ANET_FORCE_VALUE);
    assert_true(s->stages[0].value == 2.0);
    assert_true(s->stages[0].time == 5.0);
    assert_int_equal(s->stages[0].line, 3);
    anet_scene_free(s);

    /* index == length appends a stage; then it can be filled */
    const char *append[] = {"protocol.[1].force={ from = 0.0; to = 1.0; step = 0.25; }",
                            "protocol.[2]={ force = [1, 2]; time = 7; }", "protocol.[0]={}"};
    s = load_ok("protocol = ( { force = 2.0; time = 100.0; } );\n", append, 3);
    assert_int_equal(s->n_stages, 3);
    assert_int_equal(s->stages[0].kind, ANET_FORCE_DEFAULT);
    assert_true(s->stages[0].time == 2000.0);
    assert_int_equal(s->stages[1].kind, ANET_FORCE_SWEEP);
    assert_true(s->stages[1].step == 0.25);
    assert_int_equal(s->stages[2].kind, ANET_FORCE_LIST);
    assert_int_equal(s->stages[2].n_list, 2);
    assert_true(s->stages[2].time == 7.0);
    anet_scene_free(s);

    /* the whole protocol */
    const char *whole[] = {"protocol=( { force = 1.0; }, { force = 2.0; } )"};
    s = load_ok(NULL, whole, 1);
    assert_int_equal(s->n_stages, 2);
    assert_true(s->stages[1].value == 2.0);
    anet_scene_free(s);
}

static void test_set_snapshots(void **state)
{
    (void)state;
    const char *two = "outputs = { snapshot = (\n"
                      "  { file = \"a.png\"; width = 640; },\n"
                      "  { file = \"b.png\"; at = 10.0; }\n"
                      "); };\n";

    /* a key of an item: the item keeps its other keys and its line */
    const char *at[] = {"outputs.snapshot.[0].at=100.0", "outputs.snapshot.[1].at=end"};
    anet_scene *s = load_ok(two, at, 2);
    assert_int_equal(s->n_snapshots, 2);
    assert_true(s->snapshots[0].at == 100.0);
    assert_int_equal(s->snapshots[0].pic.width, 640);
    assert_string_equal(s->snapshots[0].file, "a.png");
    assert_int_equal(s->snapshots[0].line, 2);
    assert_true(s->snapshots[1].at == -1.0);
    anet_scene_free(s);

    /* appending to a scene without snapshots (outputs is created too), then
     * filling the new items */
    const char *no_images = "outputs = { state = { }; };\n";
    const char *append[] = {"outputs.snapshot.[0].file=first.png",
                            "outputs.snapshot.[0].at=50",
                            "outputs.snapshot.[1]={ file = \"second.png\"; view = \"fit\"; }",
                            "outputs.snapshot.[1].width=320",
                            "outputs.snapshot.[1].view=sheet",
                            "outputs.snapshot.[2]={ file = \"third.png\"; }"};
    s = load_ok(no_images, append, 6);
    assert_int_equal(s->n_snapshots, 3);
    assert_string_equal(s->snapshots[0].file, "first.png");
    assert_true(s->snapshots[0].at == 50.0);
    assert_int_equal(s->snapshots[0].line, 0);
    assert_string_equal(s->snapshots[1].file, "second.png");
    assert_int_equal(s->snapshots[1].pic.width, 320);
    assert_int_equal(s->snapshots[1].pic.view, ANET_VIEW_SHEET);
    assert_string_equal(s->snapshots[2].file, "third.png");
    check_snapshot_defaults(&s->snapshots[2]);
    /* the scene's other outputs are kept */
    assert_true(s->outputs.state.enabled);
    anet_scene_free(s);

    /* an item replaced in place, and the whole list replaced */
    const char *item[] = {"outputs.snapshot.[0]={ file = \"c.png\"; }"};
    s = load_ok(two, item, 1);
    assert_int_equal(s->n_snapshots, 2);
    assert_string_equal(s->snapshots[0].file, "c.png");
    assert_int_equal(s->snapshots[0].pic.width, 1280);
    assert_string_equal(s->snapshots[1].file, "b.png");
    anet_scene_free(s);
    const char *whole[] = {"outputs.snapshot=( { file = \"only.png\"; at = 3.0; } )"};
    s = load_ok(two, whole, 1);
    assert_int_equal(s->n_snapshots, 1);
    assert_string_equal(s->snapshots[0].file, "only.png");
    assert_true(s->snapshots[0].at == 3.0);
    anet_scene_free(s);
    const char *none[] = {"outputs.snapshot=()"};
    s = load_ok(two, none, 1);
    assert_int_equal(s->n_snapshots, 0);
    anet_scene_free(s);

    /* errors */
    expect_set_error(no_images, "outputs.snapshot.[0].at=5",
                     "--set 'outputs.snapshot.[0].at=5': outputs.snapshot.[0]: missing key 'file'",
                     NULL);
    expect_set_error(no_images, "outputs.snapshot.[1].at=5",
                     "--set 'outputs.snapshot.[1].at=5': outputs.snapshot.[1]: index out of range: "
                     "outputs.snapshot has 0 snapshots (use [0] to append one)",
                     NULL);
    expect_set_error(two, "outputs.snapshot.[3]={ file = \"x.png\"; }",
                     "outputs.snapshot.[3]:", "2 snapshots (use [2] to append one)", NULL);
    expect_set_error(
        two, "outputs.snapshot.[1].at=ends",
        "--set 'outputs.snapshot.[1].at=ends': outputs.snapshot.[1].at: expected a time "
        ">= 0 or \"end\", got \"ends\"",
        NULL);
    expect_set_error(two, "outputs.snapshot.[0].view=shet",
                     "--set 'outputs.snapshot.[0].view=shet': outputs.snapshot.[0].view:",
                     "did you mean 'sheet'?", NULL);
    expect_set_error(two, "outputs.snapshot.[0].overlay={x}",
                     "--set 'outputs.snapshot.[0].overlay={x}': outputs.snapshot.[0].overlay: "
                     "unknown placeholder '{x}'",
                     NULL);
    expect_set_error(two, "outputs.snapshot.[0].height=9000",
                     "outputs.snapshot.[0].height: 9000 is out of range", NULL);
    expect_set_error(two, "outputs.snapshot.[0].fiel=x.png",
                     "outputs.snapshot.[0].fiel: unknown key (did you mean "
                     "'outputs.snapshot.[0].file'?)",
                     NULL);
    expect_set_error(
        two, "outputs.snapshot.[2]={ file = \"b.png\"; }",
        "--set 'outputs.snapshot.[2]={ file = \"b.png\"; }': outputs.snapshot.[2].file: "
        "\"b.png\" is also the file of outputs.snapshot.[1]",
        NULL);
    expect_set_error(two, "outputs.snapshot.[0]=5", "outputs.snapshot.[0]: expected a group", NULL);
}

static void test_set_movie(void **state)
{
    (void)state;
    /* a key creates outputs.movie (and enables it); the rest default */
    const char *every[] = {"outputs.movie.every=1.0"};
    const char *no_movie = "outputs = { state = { }; };\n";
    anet_scene *s = load_ok(no_movie, every, 1);
    assert_true(s->outputs.movie.enabled);
    assert_true(s->outputs.movie.every == 1.0);
    assert_string_equal(s->outputs.movie.file, "movie.mp4");
    assert_int_equal(s->outputs.movie.fps, 30);
    assert_true(s->outputs.state.enabled); /* the scene's other outputs are kept */
    anet_scene_free(s);
    s = load_ok("network = { rows = 4; };\n", every, 1);
    assert_true(s->outputs.movie.enabled);
    assert_false(s->outputs.observables.enabled);
    anet_scene_free(s);

    /* a whole group replaces the group */
    const char *movie = "outputs = { movie = { file = \"m.mp4\"; fps = 60; from = 10.0;\n"
                        "  to = 20.0; }; };\n";
    const char *group[] = {"outputs.movie={file=\"a.mp4\";}"};
    s = load_ok(movie, group, 1);
    assert_true(s->outputs.movie.enabled);
    assert_string_equal(s->outputs.movie.file, "a.mp4");
    assert_int_equal(s->outputs.movie.fps, 30);
    assert_true(s->outputs.movie.from == 0.0);
    assert_true(s->outputs.movie.to == -1.0);
    anet_scene_free(s);

    /* bare words for the strings, "end" for to; the file's other keys stay */
    const char *keys[] = {"outputs.movie.preset=slow", "outputs.movie.to=end",
                          "outputs.movie.file=b.mp4", "outputs.movie.view=fit",
                          "outputs.movie.crf=0"};
    s = load_ok(movie, keys, 5);
    assert_string_equal(s->outputs.movie.preset, "slow");
    assert_true(s->outputs.movie.to == -1.0);
    assert_string_equal(s->outputs.movie.file, "b.mp4");
    assert_int_equal(s->outputs.movie.pic.view, ANET_VIEW_FIT);
    assert_int_equal(s->outputs.movie.crf, 0);
    assert_int_equal(s->outputs.movie.fps, 60);
    assert_true(s->outputs.movie.from == 10.0);
    anet_scene_free(s);

    /* errors */
    expect_set_error(NULL, "outputs.movie.preset=veryfst",
                     "--set 'outputs.movie.preset=veryfst': outputs.movie.preset: unknown preset "
                     "\"veryfst\"",
                     "(did you mean 'veryfast'?)", NULL);
    expect_set_error(NULL, "outputs.movie.fps=0",
                     "--set 'outputs.movie.fps=0': outputs.movie.fps: 0 is out of range", NULL);
    expect_set_error(NULL, "outputs.movie.crf=52", "outputs.movie.crf: 52 is out of range", NULL);
    expect_set_error(NULL, "outputs.movie.every=0", "outputs.movie.every: 0 is out of range", NULL);
    expect_set_error(NULL, "outputs.movie.to=ends",
                     "--set 'outputs.movie.to=ends': outputs.movie.to: expected a time >= 0 or "
                     "\"end\", got \"ends\"",
                     NULL);
    expect_set_error(NULL, "outputs.movie.fsp=24",
                     "outputs.movie.fsp: unknown key (did you mean 'outputs.movie.fps'?)", NULL);
    /* a from that makes the file's to too early names the --set */
    expect_set_error(movie, "outputs.movie.from=30",
                     "--set 'outputs.movie.from=30': outputs.movie.to: 20 is out of range: must be "
                     ">= from or \"end\" (from = 30)",
                     NULL);
    expect_set_error(movie, "outputs.movie.to=5",
                     "--set 'outputs.movie.to=5': outputs.movie.to: 5 is out of range", NULL);
    /* a clash made by a --set names the --set, and both outputs */
    expect_set_error("outputs = { snapshot = ( { file = \"a.png\"; } ); };\n",
                     "outputs.movie.file=a.png",
                     "--set 'outputs.movie.file=a.png': outputs.movie.file: \"a.png\" is also the "
                     "file of outputs.snapshot.[0]",
                     NULL);
    expect_set_error(movie, "outputs.snapshot.[0].file=m.mp4",
                     "--set 'outputs.snapshot.[0].file=m.mp4': outputs.snapshot.[0].file: "
                     "\"m.mp4\" is also the file of outputs.movie:",
                     NULL);
    expect_set_error(NULL, "outputs.movie=5", "outputs.movie: expected a group", NULL);
}

static void test_set_errors(void **state)
{
    (void)state;
    expect_set_error(NULL, "activity.forse=1",
                     "--set 'activity.forse=1': activity.forse: unknown key (did you mean "
                     "'activity.force'?)",
                     NULL);
    expect_set_error(NULL, "x", "--set 'x': expected KEY=VALUE", NULL);
    expect_set_error(NULL, "=1", "--set '=1': expected KEY=VALUE", NULL);
    expect_set_error(NULL, "actvity.force=1", "actvity: unknown key (did you mean 'activity'?)",
                     NULL);
    expect_set_error(NULL, "activity.force=abc",
                     "--set 'activity.force=abc': activity.force:", "expected a number", NULL);
    expect_set_error(NULL, "network.keep=1.5",
                     "--set 'network.keep=1.5': network.keep: 1.5 is out of range: must be in (0, "
                     "1]",
                     NULL);
    expect_set_error(NULL, "network.rows=2.5",
                     "--set 'network.rows=2.5': network.rows:", "expected an integer, got a float",
                     NULL);
    expect_set_error(NULL, "activity.pattern=unifrom", "--set 'activity.pattern=unifrom'",
                     "did you mean 'uniform'?", NULL);
    expect_set_error(NULL, "protocol.[3].time=5",
                     "--set 'protocol.[3].time=5': protocol.[3]: index out of range", NULL);
    expect_set_error("protocol = ( {}, {} );\n", "protocol.[5]={}",
                     "protocol.[5]:", "2 stages (use [2] to append one)", NULL);
    expect_set_error(NULL, "network.[0]=1", "network.[0]:", "only to protocol", NULL);
    expect_set_error(NULL, "network.[0]=1",
                     "applies only to protocol, sweep.vary, outputs.snapshot and outputs.heatmap",
                     NULL);
    expect_set_error(NULL, "protocol.time=1", "did you mean 'protocol.[0].time'?", NULL);
    expect_set_error(NULL, "protocol.[0]=5", "protocol.[0]: expected a group", NULL);
    expect_set_error(NULL, "protocol.[0].average_from=3000",
                     "--set 'protocol.[0].average_from=3000': protocol.[0].average_from: 3000 is "
                     "out of range",
                     NULL);
    /* a time from --set that makes the file's average_from too late names the --set */
    expect_set_error("protocol = ( { time = 100.0; average_from = 90.0; } );\n",
                     "protocol.[0].time=50",
                     "--set 'protocol.[0].time=50': protocol.[0].average_from", NULL);
    /* a key inside something that is not a group */
    expect_set_error("protocol = ( { force = 1.0; } );\n", "protocol.[0].force.from=0",
                     "protocol.[0].force: cannot set a key inside it", "t.scene:1", NULL);
    /* an error of the file itself still names the file */
    const char *ok[] = {"activity.force=1"};
    anet_error err;
    assert_null(load_text("network = { keep = 2.0; };\n", ok, 1, &err));
    assert_non_null(strstr(err.text, "t.scene:1: network.keep:"));
}

/* ------------------------------------------------------------------------ */
/* Write -> load                                                             */

static void same_picture(const anet_scene_picture *x, const anet_scene_picture *y)
{
    assert_int_equal(x->width, y->width);
    assert_int_equal(x->height, y->height);
    assert_true(x->link_width == y->link_width);
    assert_true(x->node_radius == y->node_radius);
    assert_int_equal(x->view, y->view);
    assert_true(x->margin == y->margin);
    assert_int_equal(x->samples, y->samples);
    assert_true(x->range == y->range);
    assert_int_equal(x->colorbar, y->colorbar);
    assert_int_equal(x->colormap, y->colormap);
    assert_int_equal(x->legend, y->legend);
    assert_int_equal(x->scale_bar, y->scale_bar);
    assert_string_equal(x->overlay, y->overlay);
    assert_string_equal(x->font, y->font);
    assert_int_equal(x->font_size, y->font_size);
    assert_string_equal(x->passive_color, y->passive_color);
    assert_string_equal(x->on_color, y->on_color);
    assert_string_equal(x->off_color, y->off_color);
    assert_string_equal(x->node_color, y->node_color);
    assert_string_equal(x->background, y->background);
}

static void assert_scene_equal(const anet_scene *a, const anet_scene *b)
{
    assert_string_equal(a->description, b->description);
    assert_int_equal(a->network.rows, b->network.rows);
    assert_int_equal(a->network.cols, b->network.cols);
    assert_true(a->network.keep == b->network.keep);
    assert_true(a->network.seed == b->network.seed);
    assert_true(a->network.jitter == b->network.jitter);
    assert_true(a->network.jitter_seed == b->network.jitter_seed);
    assert_int_equal(a->activity.pattern, b->activity.pattern);
    assert_true(a->activity.phi == b->activity.phi);
    assert_true(a->activity.force == b->activity.force);
    assert_true(a->activity.p_on == b->activity.p_on);
    assert_true(a->activity.tau == b->activity.tau);
    assert_int_equal(a->activity.switching, b->activity.switching);
    assert_true(a->activity.seed == b->activity.seed);
    assert_true(a->activity.pattern_seed == b->activity.pattern_seed);
    assert_true(a->activity.cutoff == b->activity.cutoff);
    assert_string_equal(a->dynamics.method, b->dynamics.method);
    assert_true(a->dynamics.dt == b->dynamics.dt);
    assert_true(a->dynamics.check_every == b->dynamics.check_every);
    assert_int_equal(a->n_stages, b->n_stages);
    for (int i = 0; i < a->n_stages; i++) {
        const anet_scene_stage *x = &a->stages[i], *y = &b->stages[i];
        assert_int_equal(x->kind, y->kind);
        assert_true(x->value == y->value);
        assert_int_equal(x->n_list, y->n_list);
        for (int k = 0; k < x->n_list; k++)
            assert_true(x->list[k] == y->list[k]);
        assert_true(x->from == y->from);
        assert_true(x->to == y->to);
        assert_true(x->step == y->step);
        assert_true(x->time == y->time);
        assert_true(x->average_from == y->average_from);
    }
    const anet_scene_sweep *wa = &a->sweep, *wb = &b->sweep;
    assert_int_equal(wa->enabled, wb->enabled);
    assert_int_equal(wa->n_vary, wb->n_vary);
    for (int i = 0; i < wa->n_vary; i++) {
        assert_string_equal(wa->vary[i].key, wb->vary[i].key);
        assert_string_equal(wa->vary[i].values, wb->vary[i].values);
    }
    assert_int_equal(wa->samples, wb->samples);
    assert_string_equal(wa->seed_key, wb->seed_key);
    assert_int_equal(wa->zip, wb->zip);
    const anet_scene_series *sa[] = {&a->outputs.observables, &a->outputs.summary};
    const anet_scene_series *sb[] = {&b->outputs.observables, &b->outputs.summary};
    for (int i = 0; i < 2; i++) {
        assert_int_equal(sa[i]->enabled, sb[i]->enabled);
        assert_string_equal(sa[i]->file, sb[i]->file);
        assert_true(sa[i]->every == sb[i]->every);
    }
    assert_int_equal(a->outputs.state.enabled, b->outputs.state.enabled);
    assert_string_equal(a->outputs.state.file, b->outputs.state.file);
    assert_int_equal(a->outputs.state.n_at, b->outputs.state.n_at);
    for (int k = 0; k < a->outputs.state.n_at; k++)
        assert_true(a->outputs.state.at[k] == b->outputs.state.at[k]);
    assert_int_equal(a->n_snapshots, b->n_snapshots);
    for (int i = 0; i < a->n_snapshots; i++) {
        const anet_scene_snapshot *x = &a->snapshots[i], *y = &b->snapshots[i];
        assert_string_equal(x->file, y->file);
        assert_true(x->at == y->at);
        assert_int_equal(x->color, y->color);
        same_picture(&x->pic, &y->pic);
    }
    assert_int_equal(a->n_heatmaps, b->n_heatmaps);
    for (int i = 0; i < a->n_heatmaps; i++) {
        const anet_scene_heatmap *x = &a->heatmaps[i], *y = &b->heatmaps[i];
        assert_string_equal(x->file, y->file);
        assert_true(x->at == y->at);
        assert_int_equal(x->layout, y->layout);
        assert_int_equal(x->scale, y->scale);
        assert_int_equal(x->axes, y->axes);
        same_picture(&x->pic, &y->pic);
        assert_int_equal(x->title, y->title);
    }
    const anet_scene_movie *ma = &a->outputs.movie, *mb = &b->outputs.movie;
    assert_int_equal(ma->enabled, mb->enabled);
    assert_string_equal(ma->file, mb->file);
    assert_true(ma->every == mb->every);
    assert_true(ma->from == mb->from);
    assert_true(ma->to == mb->to);
    assert_int_equal(ma->fps, mb->fps);
    same_picture(&ma->pic, &mb->pic);
    assert_int_equal(ma->color, mb->color);
    assert_int_equal(ma->crf, mb->crf);
    assert_string_equal(ma->preset, mb->preset);
}

static anet_scene *round_trip(const anet_scene *a)
{
    char path[512];
    snprintf(path, sizeof path, "%s/resolved.scene", tmpdir);
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    assert_int_equal(anet_scene_write(a, f), ANET_OK);
    fclose(f);
    anet_error err;
    anet_error_reset(&err);
    anet_scene *b = anet_scene_load(path, NULL, 0, &err);
    if (b == NULL)
        fail_msg("the written scene does not load: %s", err.text);
    assert_scene_equal(a, b);
    return b;
}

/* The picture keys of a heat map at their defaults, as written. */
#define HEATMAP_PICTURE_DEFAULTS                                                                   \
    "            font = \"" ANET_SCENE_DEFAULT_FONT "\";\n"                                        \
    "            font_size = 14;\n"                                                                \
    "            width = 720;\n"                                                                   \
    "            height = 640;\n"                                                                  \
    "            scale_bar = true;\n"                                                              \
    "            view = \"sheet\";\n"                                                              \
    "            margin = 0.05;\n"                                                                 \
    "            samples = 0;\n"

static void test_write_round_trip(void **state)
{
    (void)state;
    anet_scene *a = load_ok(NULL, NULL, 0);
    anet_scene_free(round_trip(a));
    anet_scene_free(a);

    const char *text =
        "description = \"quotes \\\" and \\\\ and a\\nnewline\";\n"
        "network = { rows = 7; cols = 9; keep = 0.97; seed = 12345678901234; jitter = 0.1; "
        "jitter_seed = 4294967296; };\n"
        "activity = { pattern = \"patches\"; phi = 0.3333333333333333; force = -0.1; p_on = 0.25;"
        " tau = 3; switching = \"frozen\"; seed = 0; pattern_seed = 2147483648; cutoff = 0; };\n"
        "dynamics = { method = \"euler\"; dt = 1e-7; check_every = 0.3; };\n"
        "sweep = { vary = ( { key = \"activity.force\"; values = \"0:1.2:0.1\"; },\n"
        "                   { key = \"activity.pattern\"; values = \"core, \\\"periphery\\\"\"; } "
        ");\n"
        "          samples = 30; seed_key = \"network.seed\"; zip = true; };\n"
        "protocol = (\n"
        "  { force = { from = 1.2; to = -1.2; step = 0.1; }; time = 123.456; },\n"
        "  { force = ( 0.1, 0.2, 1e-300, -4 ); average_from = 0; },\n"
        "  { force = 0.30000000000000004; time = 1e5; average_from = 99999.999; },\n"
        "  { }\n"
        ");\n"
        "outputs = { observables = { file = \"/abs/path/obs.csv\"; every = 0.1; };\n"
        "            state = { file = \"snap.csv\"; at = ( 0, 2.5, \"end\", 1e3 ); };\n"
        "            snapshot = ( { file = \"final \\\"shape\\\".png\"; },\n"
        "                         { file = \"/abs/t.png\"; at = 0.30000000000000004; width = 16;\n"
        "                           height = 8192; link_width = 0.1; node_radius = 1e-3;\n"
        "                           view = \"fit\"; margin = 0; } );\n"
        "            movie = { file = \"Mov 1.mp4\"; every = 0.30000000000000004; from = 1e-3;\n"
        "                      to = 2000; fps = 24; width = 1279; height = 17; crf = 0;\n"
        "                      preset = \"ultrafast\"; link_width = 0.5; node_radius = 64;\n"
        "                      view = \"fit\"; margin = 1e-9; };\n"
        "            heatmap = ( { file = \"stress.png\"; },\n"
        "                        { file = \"/abs/h 2.png\"; at = 0.30000000000000004; scale = 1;\n"
        "                          range = 1e-300; colorbar = false; title = false; } ); };\n";
    a = load_ok(text, NULL, 0);
    assert_int_equal(a->stages[1].kind, ANET_FORCE_LIST);
    assert_int_equal(a->stages[0].kind, ANET_FORCE_SWEEP);
    assert_int_equal(a->n_snapshots, 2);
    assert_string_equal(a->snapshots[0].file, "final \"shape\".png");
    assert_int_equal(a->snapshots[1].pic.view, ANET_VIEW_FIT);
    assert_true(a->outputs.movie.enabled);
    assert_true(a->outputs.movie.to == 2000.0);
    assert_int_equal(a->n_heatmaps, 2);
    assert_true(a->heatmaps[1].pic.range == 1e-300);
    assert_true(a->sweep.enabled);
    assert_int_equal(a->sweep.n_vary, 2);
    assert_string_equal(a->sweep.vary[1].values, "core, \"periphery\"");
    assert_int_equal(a->sweep.samples, 30);
    assert_string_equal(a->sweep.seed_key, "network.seed");
    assert_true(a->sweep.zip);
    anet_scene *b = round_trip(a);
    /* and again: writing is stable */
    anet_scene *c = round_trip(b);
    anet_scene_free(c);
    anet_scene_free(b);
    anet_scene_free(a);

    /* a movie at its defaults: written whole ("end" too), read back enabled */
    a = load_ok("outputs = { movie = { }; };\n", NULL, 0);
    b = round_trip(a);
    assert_true(b->outputs.movie.enabled);
    check_movie_defaults(&b->outputs.movie);
    anet_scene_free(b);
    anet_scene_free(a);
    /* the written movie group, key by key */
    char *text_out = NULL;
    size_t text_len = 0;
    FILE *mem = open_memstream(&text_out, &text_len);
    assert_non_null(mem);
    a = load_ok("outputs = { movie = { to = 50; }; };\n", NULL, 0);
    assert_int_equal(anet_scene_write(a, mem), ANET_OK);
    fclose(mem);
    assert_non_null(strstr(text_out, "    movie = {\n"
                                     "        file = \"movie.mp4\";\n"
                                     "        every = 5.0;\n"
                                     "        from = 0.0;\n"
                                     "        to = 50.0;\n"
                                     "        fps = 30;\n"
                                     "        width = 1280;\n"
                                     "        height = 720;\n"
                                     "        color = \"links\";\n"
                                     "        crf = 9;\n"
                                     "        preset = \"veryfast\";\n"
                                     "        link_width = 2.0;\n"
                                     "        node_radius = 0.0;\n"
                                     "        view = \"sheet\";\n"
                                     "        margin = 0.05;\n"
                                     "        samples = 0;\n"
                                     "        lod = \"auto\";\n"
                                     "        range = \"auto\";\n"
                                     "        colorbar = true;\n"
                                     "        colormap = \"coolwarm\";\n"
                                     "        legend = true;\n"
                                     "        scale_bar = true;\n"
                                     "        overlay = \"t = {t}   f = {f}   Rg = {rg}\";\n"
                                     "        font = \"" ANET_SCENE_DEFAULT_FONT "\";\n"
                                     "        font_size = 20;\n"
                                     "        passive_color = \"#1f59d9\";\n"
                                     "        on_color = \"#d91a1a\";\n"
                                     "        off_color = \"#f2a6a6\";\n"
                                     "        node_color = \"#404040\";\n"
                                     "        background = \"#ffffff\";\n"
                                     "    };\n"));
    free(text_out);
    anet_scene_free(a);

    /* the written heat maps, key by key: booleans as true/false, "auto" and "end" as words */
    text_out = NULL;
    mem = open_memstream(&text_out, &text_len);
    assert_non_null(mem);
    a = load_ok("outputs = { heatmap = ( { file = \"h.png\"; },\n"
                "  { file = \"g.png\"; at = 5; range = 2; colorbar = false; scale = 12;\n"
                "    colormap = \"viridis\"; } ); };\n",
                NULL, 0);
    assert_int_equal(anet_scene_write(a, mem), ANET_OK);
    fclose(mem);
    assert_non_null(strstr(text_out,
                           "    heatmap = (\n"
                           "        {\n"
                           "            file = \"h.png\";\n"
                           "            at = \"end\";\n"
                           "            layout = \"lattice\";\n"
                           "            scale = \"auto\";\n"
                           "            axes = true;\n"
                           "            range = \"auto\";\n"
                           "            colormap = \"coolwarm\";\n"
                           "            colorbar = true;\n"
                           "            title = true;\n" HEATMAP_PICTURE_DEFAULTS "        },\n"
                           "        {\n"
                           "            file = \"g.png\";\n"
                           "            at = 5.0;\n"
                           "            layout = \"lattice\";\n"
                           "            scale = 12;\n"
                           "            axes = true;\n"
                           "            range = 2.0;\n"
                           "            colormap = \"viridis\";\n"
                           "            colorbar = false;\n"
                           "            title = true;\n" HEATMAP_PICTURE_DEFAULTS "        }\n"
                           "    );\n"));
    b = round_trip(a);
    anet_scene_free(b);
    free(text_out);
    anet_scene_free(a);
}

/* ------------------------------------------------------------------------ */
/* Force expansion                                                           */

static void forces_of(const char *protocol, double **f, int **so, int *n)
{
    char text[1024];
    snprintf(text, sizeof text, "activity = { force = 2.5; };\nprotocol = ( %s );\n", protocol);
    anet_scene *s = load_ok(text, NULL, 0);
    assert_int_equal(anet_scene_forces(s, f, so, n), ANET_OK);
    anet_scene_free(s);
}

static void test_forces_sweep(void **state)
{
    (void)state;
    double *f;
    int *so, n;
    forces_of("{ force = { from = 0.0; to = 1.2; step = 0.1; }; }", &f, &so, &n);
    assert_int_equal(n, 13);
    for (int k = 0; k < n; k++) {
        char want[16];
        snprintf(want, sizeof want, "%.1f", 0.1 * k);
        assert_true(f[k] == strtod(want, NULL)); /* exactly the decimal */
        assert_int_equal(so[k], 0);
    }
    assert_true(f[3] == 0.3);
    assert_true(f[12] == 1.2);
    free(f);
    free(so);

    /* reverse direction with a positive step */
    forces_of("{ force = { from = 1.0; to = 0.0; step = 0.25; }; }", &f, &so, &n);
    assert_int_equal(n, 5);
    assert_true(f[0] == 1.0 && f[1] == 0.75 && f[2] == 0.5 && f[3] == 0.25 && f[4] == 0.0);
    free(f);
    free(so);

    /* the sign of the step does not matter */
    forces_of("{ force = { from = 0.0; to = 0.3; step = -0.1; }; }", &f, &so, &n);
    assert_int_equal(n, 4);
    assert_true(f[3] == 0.3);
    free(f);
    free(so);

    /* not a multiple: the last value is `to` */
    forces_of("{ force = { from = 0.0; to = 1.0; step = 0.3; }; }", &f, &so, &n);
    assert_int_equal(n, 5);
    assert_true(f[0] == 0.0 && f[1] == 0.3 && f[2] == 0.6 && f[3] == 0.9 && f[4] == 1.0);
    free(f);
    free(so);

    /* from == to: one value */
    forces_of("{ force = { from = 0.5; to = 0.5; step = 0.1; }; }", &f, &so, &n);
    assert_int_equal(n, 1);
    assert_true(f[0] == 0.5);
    free(f);
    free(so);
}

static void test_forces_hysteresis(void **state)
{
    (void)state;
    double *f;
    int *so, n;
    forces_of("{ force = { from = 0.0; to = 1.2; step = 0.1; }; },"
              "{ force = { from = 1.2; to = -1.2; step = 0.1; }; },"
              "{ force = { from = -1.2; to = 1.2; step = 0.1; }; }",
              &f, &so, &n);
    assert_int_equal(n, 13 + 24 + 24);
    assert_true(f[12] == 1.2 && so[12] == 0);
    assert_true(f[13] == 1.1 && so[13] == 1); /* 1.2 not repeated */
    assert_true(f[36] == -1.2 && so[36] == 1);
    assert_true(f[37] == -1.1 && so[37] == 2);
    assert_true(f[60] == 1.2 && so[60] == 2);
    assert_true(f[12 + 12] == 0.0); /* back through zero exactly */
    free(f);
    free(so);
}

static void test_forces_other_stages(void **state)
{
    (void)state;
    double *f;
    int *so, n;
    forces_of("{ force = [0.5, 1.0, 1.5]; }, { }, { force = 4.0; }, { force = 4.0; },"
              "{ force = [4.0, 5.0]; }",
              &f, &so, &n);
    /* a single value equal to the previous one still runs; a list's first
     * value equal to the previous last one is skipped */
    assert_int_equal(n, 3 + 1 + 1 + 1 + 1);
    double want[] = {0.5, 1.0, 1.5, 2.5, 4.0, 4.0, 5.0};
    int stage[] = {0, 0, 0, 1, 2, 3, 4};
    for (int k = 0; k < n; k++) {
        assert_true(f[k] == want[k]);
        assert_int_equal(so[k], stage[k]);
    }
    free(f);
    free(so);

    /* the default stage runs activity.force */
    anet_scene *s = load_ok(NULL, NULL, 0);
    assert_int_equal(anet_scene_forces(s, &f, &so, &n), ANET_OK);
    assert_int_equal(n, 1);
    assert_true(f[0] == 3.0 && so[0] == 0);
    free(f);
    free(so);
    anet_scene_free(s);
}

/* The name of each switching kind is the one the parser reads into it. */
static void test_switching_names(void **state)
{
    (void)state;
    const char *names[] = {"telegraph", "mean-field", "frozen", "events"};
    for (int i = 0; i < 4; i++) {
        char set[64];
        snprintf(set, sizeof set, "activity.switching=\"%s\"", names[i]);
        const char *sets[] = {set};
        anet_scene *sc = load_ok(NULL, sets, 1);
        assert_string_equal(anet_scene_switching_name(sc->activity.switching), names[i]);
        anet_scene_free(sc);
    }
    assert_string_equal(anet_scene_switching_name((anet_switching_kind)99), "?");
}

/* The scene layer's table of methods is the stepper table's names, in its
 * order; dynamics.method takes each of them and "auto", and lists them in
 * that order when a name is unknown. */
static void test_method_names(void **state)
{
    (void)state;
    const anet_stepper_type *const *types = anet_stepper_types();
    const char *const *names = anet_scene_method_names();
    char all[512] = "";
    int i = 0;
    for (; types[i] != NULL; i++) {
        assert_non_null(names[i]);
        assert_string_equal(names[i], types[i]->name);
        char set[64];
        snprintf(set, sizeof set, "dynamics.method=%s", names[i]);
        const char *sets[] = {set};
        anet_scene *sc = load_ok(NULL, sets, 1);
        assert_string_equal(sc->dynamics.method, types[i]->name);
        anet_scene_free(sc);
        snprintf(all + strlen(all), sizeof all - strlen(all), "\"%s\", ", types[i]->name);
    }
    assert_null(names[i]);
    strncat(all, "\"auto\"", sizeof all - strlen(all) - 1);
    expect_set_error(NULL, "dynamics.method=x",
                     "--set 'dynamics.method=x': dynamics.method: unknown method \"x\": must be "
                     "one of ",
                     all, NULL);
    const char *sets[] = {"dynamics.method=auto"};
    anet_scene *sc = load_ok("", sets, 1);
    assert_string_equal(sc->dynamics.method, "auto");
    anet_scene_free(sc);
}

/* The text of the repository file rel (from tests/), malloc'd. */
static char *repo_file(const char *rel)
{
    char path[1024];
    size_t len;
    repo_path(path, sizeof path, rel);
    return slurp(path, &len);
}

/* One truth about the colour maps (issue 15): the names a scene accepts
 * are the renderer's maps (render/colormap.h, in its table's order) and
 * then the aliases; docs/rendering.md's table of colour maps lists exactly
 * the renderer's maps, and names every alias with the map it stands for;
 * every name loads as a snapshot's, the movie's and a heat map's colormap,
 * "coolwarm" is the default, and an unknown name lists them all. */
static void test_colormap_names(void **state)
{
    (void)state;
    const char *const *names = anet_scene_colormap_names();
    int n_maps = 0;
    while (anet_colormap_at(n_maps) != NULL) {
        assert_non_null(names[n_maps]);
        assert_string_equal(names[n_maps], anet_colormap_at(n_maps)->name);
        assert_string_equal(anet_scene_colormap(n_maps), names[n_maps]);
        n_maps++;
    }
    int n = n_maps;
    for (; names[n] != NULL; n++) /* aliases: a map of the renderer's by another name */
        assert_non_null(anet_colormap_lookup(anet_scene_colormap(n)));
    assert_null(anet_scene_colormap(n));
    assert_int_equal(n, n_maps + 1);
    assert_string_equal(names[n_maps], "blue-white-red");
    assert_string_equal(anet_scene_colormap(n_maps), "coolwarm");

    /* docs/rendering.md: the rows of the table under "### Colour maps" */
    char *doc = repo_file("../docs/rendering.md");
    char *sec = strstr(doc, "### Colour maps");
    assert_non_null(sec);
    char *end = strstr(sec + 1, "\n### ");
    if (end != NULL)
        *end = '\0';
    char *row = strstr(sec, "\n|------");
    assert_non_null(row);
    int documented = 0;
    for (row = strchr(row + 1, '\n'); row != NULL && strncmp(row, "\n| `", 4) == 0;
         row = strchr(row + 1, '\n')) {
        char name[64];
        assert_int_equal(sscanf(row, "\n| `%63[^`]`", name), 1);
        print_message("docs/rendering.md colour map %d: %s\n", documented, name);
        assert_true(documented < n_maps);
        assert_string_equal(name, names[documented]);
        documented++;
    }
    assert_int_equal(documented, n_maps);
    assert_non_null(strstr(sec, "| `coolwarm` (default) |"));
    for (int i = n_maps; i < n; i++) { /* "`blue-white-red` ... `coolwarm`" in one sentence */
        char alias[96];
        snprintf(alias, sizeof alias, "`%s` is `%s`", names[i], anet_scene_colormap(i));
        if (strstr(sec, alias) == NULL)
            fail_msg("docs/rendering.md, Colour maps: no \"%s\"", alias);
    }
    free(doc);

    char all[256] = "";
    for (int i = 0; i < n; i++) {
        char text[512];
        snprintf(text, sizeof text,
                 "outputs = { snapshot = ( { file = \"s.png\"; colormap = \"%s\"; } );\n"
                 "  movie = { colormap = \"%s\"; };\n"
                 "  heatmap = ( { file = \"h.png\"; colormap = \"%s\"; } ); };\n",
                 names[i], names[i], names[i]);
        anet_scene *sc = load_ok(text, NULL, 0);
        assert_int_equal(sc->snapshots[0].pic.colormap, i);
        assert_int_equal(sc->outputs.movie.pic.colormap, i);
        assert_int_equal(sc->heatmaps[0].pic.colormap, i);
        anet_scene_free(sc);
        snprintf(all + strlen(all), sizeof all - strlen(all), "%s\"%s\"", i ? ", " : "", names[i]);
    }
    anet_scene *sc = load_ok("outputs = { heatmap = ( { file = \"h.png\"; } ); };\n", NULL, 0);
    assert_string_equal(names[sc->heatmaps[0].pic.colormap], "coolwarm");
    anet_scene_free(sc);
    expect_error("outputs = { movie = { colormap = \"rainbow\"; }; };\n",
                 "outputs.movie.colormap: unknown colormap \"rainbow\": must be one of ", all,
                 NULL);
}

/* The key of a --set item, as the parser and the commands read it. */
static void test_set_key(void **state)
{
    (void)state;
    static const struct {
        const char *item, *key;
    } ok[] = {{"activity.force=2", "activity.force"},
              {"  activity.force \t= 2", "activity.force"},
              {"protocol.[0].time=1=2", "protocol.[0].time"},
              {"a.b=", "a.b"}};
    for (size_t i = 0; i < sizeof ok / sizeof *ok; i++) {
        const char *k = NULL;
        size_t len = 0;
        if (anet_scene_set_key(ok[i].item, &k, &len) != ANET_OK)
            fail_msg("'%s': no key", ok[i].item);
        if (len != strlen(ok[i].key) || strncmp(k, ok[i].key, len) != 0)
            fail_msg("'%s': key '%.*s', expected '%s'", ok[i].item, (int)len, k, ok[i].key);
    }
    static const char *const bad[] = {"activity.force", "=2", "  = 2", ""};
    for (size_t i = 0; i < sizeof bad / sizeof *bad; i++) {
        const char *k;
        size_t len;
        if (anet_scene_set_key(bad[i], &k, &len) != ANET_EINPUT)
            fail_msg("'%s': a key where there is none", bad[i]);
    }
}

/* Every picture's font key starts at the scene's default font (the only
 * definition of it: the text code takes a font file, never a default of
 * its own). */
static void test_default_font(void **state)
{
    (void)state;
    anet_scene *sc = load_ok("outputs = { movie = {}; snapshot = ( { file = \"a.png\"; } ); "
                             "heatmap = ( { file = \"b.png\"; } ); };\n",
                             NULL, 0);
    assert_string_equal(sc->outputs.movie.pic.font, ANET_SCENE_DEFAULT_FONT);
    assert_string_equal(sc->snapshots[0].pic.font, ANET_SCENE_DEFAULT_FONT);
    assert_string_equal(sc->heatmaps[0].pic.font, ANET_SCENE_DEFAULT_FONT);
    anet_scene_free(sc);
}

/* ------------------------------------------------------------------------ */
/* docs/scenes.md                                                            */

static void test_docs_in_sync(void **state)
{
    (void)state;
    static const char begin[] = "<!-- BEGIN KEY REFERENCE -->\n";
    static const char end[] = "<!-- END KEY REFERENCE -->";
    char path[1024];
    repo_path(path, sizeof path, "../docs/scenes.md");

    char *ref = NULL;
    size_t ref_len = 0;
    FILE *mem = open_memstream(&ref, &ref_len);
    assert_non_null(mem);
    anet_scene_reference(mem);
    fclose(mem);

    size_t doc_len;
    char *doc = slurp(path, &doc_len);

    char *b = strstr(doc, begin);
    char *e = b ? strstr(b, end) : NULL;
    if (b == NULL || e == NULL)
        fail_msg("%s lacks the key reference markers", path);
    b += strlen(begin);
    size_t n = (size_t)(e - b);
    if (n != ref_len || memcmp(b, ref, n) != 0) {
        if (getenv("ANET_UPDATE_DOCS") != NULL) {
            /* regenerate the section in place */
            FILE *o = fopen(path, "wb");
            assert_non_null(o);
            fwrite(doc, 1, (size_t)(b - doc), o);
            fwrite(ref, 1, ref_len, o);
            fputs(e, o);
            fclose(o);
            print_message("updated %s\n", path);
        } else {
            FILE *o = fopen("scenes_reference.md", "wb");
            if (o) {
                fwrite(ref, 1, ref_len, o);
                fclose(o);
            }
            fail_msg("%s is out of date: its key reference differs from anet_scene_reference() "
                     "(written to scenes_reference.md; rerun with ANET_UPDATE_DOCS=1 to update)",
                     path);
        }
    }
    free(doc);
    free(ref);
}

/* The overlay template: placeholders replaced with fixed decimals, doubled
 * braces literal, {rg} detected, bad templates refused with the reason. */
static void test_overlay_template(void **state)
{
    (void)state;
    anet_overlay_values v = {1250.04, 3.0, 12.34567, 125004, 17};
    char out[256], why[256];
    int rg = -1;
    assert_int_equal(anet_overlay_check("{{t}} = {t}, f = {f}, Rg = {rg}, {step}, {n_on} on", &rg,
                                        why, sizeof why),
                     0);
    assert_int_equal(rg, 1);
    anet_overlay_format("{{t}} = {t}, f = {f}, Rg = {rg}, {step}, {n_on} on", &v, out, sizeof out);
    assert_string_equal(out, "{t} = 1250.0, f = 3, Rg = 12.346, 125004, 17 on");
    assert_int_equal(anet_overlay_check("t = {t}", &rg, why, sizeof why), 0);
    assert_int_equal(rg, 0);
    anet_overlay_format("", &v, out, sizeof out);
    assert_string_equal(out, "");
    anet_overlay_format("t = {t} and more", &v, out, 9);
    assert_string_equal(out, "t = 1250");
    assert_int_equal(anet_overlay_check("x {T}", NULL, why, sizeof why), -1);
    assert_non_null(strstr(why, "unknown placeholder '{T}' at character 3"));
    assert_int_equal(anet_overlay_check("{t", NULL, why, sizeof why), -1);
    assert_int_equal(anet_overlay_check("}", NULL, why, sizeof why), -1);
    assert_non_null(strstr(why, "'}' without its '{'"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_overlay_template),
        cmocka_unit_test(test_default_scene),
        cmocka_unit_test(test_switching_names),
        cmocka_unit_test(test_method_names),
        cmocka_unit_test(test_colormap_names),
        cmocka_unit_test(test_default_font),
        cmocka_unit_test(test_set_key),
        cmocka_unit_test(test_empty_file_is_defaults),
        cmocka_unit_test(test_parse_file),
        cmocka_unit_test(test_large_seeds),
        cmocka_unit_test(test_error_syntax),
        cmocka_unit_test(test_error_missing_file),
        cmocka_unit_test(test_error_unknown_key),
        cmocka_unit_test(test_error_type),
        cmocka_unit_test(test_error_range),
        cmocka_unit_test(test_error_enum),
        cmocka_unit_test(test_error_protocol),
        cmocka_unit_test(test_snapshots),
        cmocka_unit_test(test_error_snapshots),
        cmocka_unit_test(test_movie),
        cmocka_unit_test(test_error_movie),
        cmocka_unit_test(test_heatmaps),
        cmocka_unit_test(test_error_heatmaps),
        cmocka_unit_test(test_set_heatmaps),
        cmocka_unit_test(test_set_scalar),
        cmocka_unit_test(test_set_protocol),
        cmocka_unit_test(test_set_snapshots),
        cmocka_unit_test(test_set_movie),
        cmocka_unit_test(test_set_errors),
        cmocka_unit_test(test_write_round_trip),
        cmocka_unit_test(test_forces_sweep),
        cmocka_unit_test(test_forces_hysteresis),
        cmocka_unit_test(test_forces_other_stages),
        cmocka_unit_test(test_docs_in_sync),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
