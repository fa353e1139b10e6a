/* anet figure's engine (figure.h): the parts' scenes and sweeps, the
 * claims, and what the figures' drawing shares (figure_impl.h). */
#include <errno.h>
#include <math.h>
#include <signal.h>
#include <sys/wait.h>
#include <time.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "study/figure_impl.h"

int anet_figure_count(void)
{
    return anet_fig_n_defs;
}

const char *anet_figure_id(int i)
{
    return i >= 0 && i < anet_fig_n_defs ? anet_fig_defs[i].id : NULL;
}

const char *anet_figure_title(int i)
{
    return i >= 0 && i < anet_fig_n_defs ? anet_fig_defs[i].title : NULL;
}

int anet_figure_find(const char *id)
{
    for (int i = 0; i < anet_fig_n_defs; i++)
        if (strcmp(anet_fig_defs[i].id, id) == 0)
            return i;
    return -1;
}

/* ---- the parts ------------------------------------------------------------------ */

void fig_part_dir(const fig_ctx *c, const fig_part *p, char *buf, size_t n)
{
    snprintf(buf, n, "%s/parts/%s", c->d->outdir, p->name);
}

/* The scene file of part p written into OUT/scenes/ (from the embedded
 * files or the user's folder); its path into path. */
static int part_scene(const fig_ctx *c, const fig_part *p, char *path, size_t n, anet_error *err)
{
    snprintf(path, n, "%s/scenes/%s", c->d->outdir, p->scene);
    char *text = NULL;
    const char *src = NULL;
    int rc = ANET_OK;
    if (c->d->scenes_dir != NULL) {
        char from[ANET_PATH_MAX + 200];
        snprintf(from, sizeof from, "%s/%s", c->d->scenes_dir, p->scene);
        if ((rc = anet_read_file(from, &text, err)) != ANET_OK)
            return rc;
        if (text == NULL)
            return anet_error_set(err, ANET_EINPUT,
                                  "%s: missing: figure %s's part %s reads this scene (--scenes "
                                  "names a folder laid out as the project's scenes/)",
                                  from, c->def->id, p->name);
        src = text;
    } else {
        for (const anet_embedded_text *e = anet_study_scene_files; e->path != NULL; e++)
            if (strcmp(e->path, p->scene) == 0)
                src = e->text;
        if (src == NULL) /* a figure naming a file not built in: a bug */
            return anet_error_set(err, ANET_EUSAGE, "figure %s: no built-in scene %s", c->def->id,
                                  p->scene);
    }
    char dir[ANET_PATH_MAX + 200];
    snprintf(dir, sizeof dir, "%s", path);
    char *slash = strrchr(dir, '/');
    *slash = '\0';
    anet_atomic a;
    if ((rc = anet_mkdirs(dir, err)) == ANET_OK &&
        (rc = anet_atomic_open(&a, path, err)) == ANET_OK) {
        fputs(src, a.f);
        rc = anet_atomic_commit(&a, err);
    }
    free(text);
    return rc;
}

/* What one part's sweep is. */
typedef struct {
    char scene[ANET_PATH_MAX + 200];
    char dir[ANET_PATH_MAX + 200];
    const char *sets[2 * FIG_MAX_SETS + 256];
    int n_sets;
    anet_sweep_axis axes[ANET_SWEEP_MAX_AXES];
    int n_axes, zip, samples;
    char seed_key[ANET_NAME_MAX], shape_from[ANET_DESC_MAX];
    anet_sweep_desc desc;
} part_sweep;

static void part_free(part_sweep *s)
{
    for (int a = 0; a < s->n_axes; a++)
        anet_sweep_axis_free(&s->axes[a]);
    s->n_axes = 0;
}

/* The sweep of part p: its keys, then the quick version's, then the
 * user's; its axes, or the scene's sweep group's. */
static int part_setup(const fig_ctx *c, const fig_part *p, part_sweep *s, anet_error *err)
{
    memset(s, 0, sizeof *s);
    int rc = part_scene(c, p, s->scene, sizeof s->scene, err);
    if (rc != ANET_OK)
        return rc;
    fig_part_dir(c, p, s->dir, sizeof s->dir);
    const int quick = c->d->quick;
    for (int i = 0; i < FIG_MAX_SETS && p->sets[i] != NULL; i++)
        s->sets[s->n_sets++] = p->sets[i];
    for (int i = 0; quick && i < FIG_MAX_SETS && p->quick_sets[i] != NULL; i++)
        s->sets[s->n_sets++] = p->quick_sets[i];
    if (c->d->n_sets > 256)
        return anet_error_set(err, ANET_EUSAGE, "at most 256 --set items");
    for (int i = 0; i < c->d->n_sets; i++)
        s->sets[s->n_sets++] = c->d->sets[i];
    const char *const *vary = quick && p->quick_vary[0] != NULL ? p->quick_vary : p->vary;
    for (int i = 0; rc == ANET_OK && i < FIG_MAX_AXES && vary[i] != NULL; i++)
        rc = anet_sweep_axis_parse(vary[i], &s->axes[s->n_axes++], err);
    s->zip = p->zip;
    s->samples = quick && p->quick_samples > 0 ? p->quick_samples : p->samples;
    anet_scene *scene = rc == ANET_OK ? anet_scene_load(s->scene, s->sets, s->n_sets, err) : NULL;
    if (rc == ANET_OK && scene == NULL)
        rc = err->status;
    if (rc == ANET_OK && scene->sweep.enabled) {
        if (s->n_axes == 0 &&
            (rc = anet_sweep_axes_of_scene(scene, s->axes, &s->n_axes, err)) == ANET_OK)
            s->zip |= scene->sweep.zip;
        if (s->samples == 0)
            s->samples = scene->sweep.samples;
        snprintf(s->seed_key, sizeof s->seed_key, "%s", scene->sweep.seed_key);
        snprintf(s->shape_from, sizeof s->shape_from, "%s", scene->sweep.shape_from);
    }
    anet_scene_free(scene);
    if (s->samples == 0)
        s->samples = 1;
    s->desc = (anet_sweep_desc){.scene_path = s->scene,
                                .sets = s->sets,
                                .n_sets = s->n_sets,
                                .axes = s->axes,
                                .n_axes = s->n_axes,
                                .zip = s->zip,
                                .samples = s->samples,
                                .seed_key = s->seed_key[0] != '\0' ? s->seed_key : NULL,
                                .jobs = c->d->jobs > 0 ? c->d->jobs : 1,
                                .outdir = s->dir,
                                .shape_from = s->shape_from[0] != '\0' ? s->shape_from : NULL,
                                .stop = c->d->stop,
                                .run_setup = c->d->run_setup};
    if (rc != ANET_OK)
        part_free(s);
    return rc;
}

static int check_desc(const anet_figure_desc *d, anet_error *err)
{
    if (d->figure < 0 || d->figure >= anet_fig_n_defs)
        return anet_error_set(err, ANET_EUSAGE, "no such figure (%d)", d->figure);
    if (d->outdir == NULL || d->outdir[0] == '\0')
        return anet_error_set(err, ANET_EUSAGE, "no output folder");
    return ANET_OK;
}

static int n_parts(const fig_def *def)
{
    int n = 0;
    while (n < FIG_MAX_PARTS && def->parts[n] != NULL)
        n++;
    return n;
}

int anet_figure_estimate(const anet_figure_desc *d, anet_sweep_plan *plan, anet_error *err)
{
    memset(plan, 0, sizeof *plan);
    int rc = check_desc(d, err);
    if (rc != ANET_OK)
        return rc;
    fig_ctx c = {.d = d, .def = &anet_fig_defs[d->figure]};
    static part_sweep s;
    for (int i = 0; rc == ANET_OK && i < n_parts(c.def); i++) {
        if ((rc = part_setup(&c, c.def->parts[i], &s, err)) != ANET_OK)
            break;
        anet_sweep_plan one;
        if ((rc = anet_sweep_estimate(&s.desc, &one, err)) == ANET_OK) {
            plan->points += one.points;
            plan->runs += one.runs;
            plan->done_before += one.done_before;
            plan->to_resume += one.to_resume;
            plan->steps += one.steps;
            plan->samples = one.samples > plan->samples ? one.samples : plan->samples;
            plan->ranks = one.ranks;
        }
        part_free(&s);
    }
    return rc;
}

/* ---- what the drawing shares ---------------------------------------------------- */

int fig_read(const fig_ctx *c, const fig_part *p, const char *file, anet_table *t, anet_error *err)
{
    char path[ANET_PATH_MAX + 400];
    snprintf(path, sizeof path, "%s/parts/%s/%s", c->d->outdir, p->name, file);
    return anet_table_read(path, t, err);
}

int fig_column(const anet_table *t, const char *file, const char *name, int *col, anet_error *err)
{
    *col = anet_table_column(t->header, name);
    if (*col < 0)
        return anet_error_set(err, ANET_EINPUT, "%s: no column %s", file, name);
    return ANET_OK;
}

int fig_open(const fig_ctx *c, const char *suffix, anet_atomic *a, anet_error *err)
{
    char path[ANET_PATH_MAX + 200];
    snprintf(path, sizeof path, "%s/%s%s", c->d->outdir, c->def->id, suffix);
    return anet_atomic_open(a, path, err);
}

int fig_charts(const fig_ctx *c, const char *base, const char *const *names, int n,
               anet_study_chart_fn body, const void *ctx, anet_error *err)
{
    return anet_study_charts(c->d->outdir, base, names, n, body, ctx, err);
}

static anet_figure_claim *claim_slot(fig_ctx *c, const char *statement, const char *study,
                                     double measured, double ci95, const char *unit,
                                     const char *note, va_list ap)
{
    if (c->n_claims == FIG_MAX_CLAIMS)
        return NULL; /* a figure with more claims than this is a bug; tests list each */
    anet_figure_claim *k = &c->claims[c->n_claims++];
    *k = (anet_figure_claim){.measured = measured, .ci95 = ci95, .unit = unit, .verdict = ""};
    snprintf(k->statement, sizeof k->statement, "%s", statement);
    snprintf(k->study, sizeof k->study, "%s", study);
    vsnprintf(k->note, sizeof k->note, note, ap);
    return k;
}

void fig_claim(fig_ctx *c, const char *statement, const char *study, double lo, double hi,
               double measured, double ci95, const char *unit, const char *note, ...)
{
    va_list ap;
    va_start(ap, note);
    anet_figure_claim *k = claim_slot(c, statement, study, measured, ci95, unit, note, ap);
    va_end(ap);
    if (k == NULL)
        return;
    const double h = isfinite(ci95) ? ci95 : 0.0;
    if (c->d->quick) {
        k->verdict = "quick";
    } else if (!isfinite(measured)) {
        k->verdict = "cannot tell";
    } else if (measured + h >= lo && measured - h <= hi) {
        k->verdict = "agrees";
    } else {
        k->verdict = "disagrees";
        const double gap = measured - h > hi ? measured - h - hi : lo - (measured + h);
        size_t len = strlen(k->note);
        snprintf(k->note + len, sizeof k->note - len, "%sthe interval misses it by %.3g %s",
                 len > 0 ? "; " : "", gap, unit);
    }
}

void fig_claim_open(fig_ctx *c, const char *statement, const char *study, double measured,
                    double ci95, const char *unit, const char *note, ...)
{
    va_list ap;
    va_start(ap, note);
    anet_figure_claim *k = claim_slot(c, statement, study, measured, ci95, unit, note, ap);
    va_end(ap);
    if (k == NULL)
        return;
    k->verdict = c->d->quick ? "quick" : "cannot tell";
}

static void number(FILE *f, double x)
{
    if (isfinite(x))
        fprintf(f, "%.6g", x);
    else
        fputs("nan", f);
}

/* x as the claims' tables write it: 4 significant digits, "-" for none. */
static void md_number(FILE *f, double x, double h, const char *unit)
{
    if (!isfinite(x))
        fputs("-", f);
    else if (isfinite(h))
        fprintf(f, "%.4g +- %.2g%s%s", x, h, unit[0] != '\0' ? " " : "", unit);
    else
        fprintf(f, "%.4g%s%s", x, unit[0] != '\0' ? " " : "", unit);
}

/* OUT/<id>_claims.md: the claims as a Markdown table (docs/study.md's). */
static int write_claims_md(fig_ctx *c, anet_error *err)
{
    anet_atomic a;
    int rc = fig_open(c, "_claims.md", &a, err);
    if (rc != ANET_OK)
        return rc;
    fputs("| the study says | its value | anet measures (95 % interval) | verdict | how |\n"
          "|---|---|---|---|---|\n",
          a.f);
    for (int i = 0; i < c->n_claims; i++) {
        const anet_figure_claim *k = &c->claims[i];
        fprintf(a.f, "| %s | %s | ", k->statement, k->study);
        md_number(a.f, k->measured, k->ci95, k->unit);
        fprintf(a.f, " | **%s** | %s |\n", k->verdict, k->note);
    }
    return anet_atomic_commit(&a, err);
}

/* OUT/<id>_claims.csv from the claims the drawing recorded. */
static int write_claims(fig_ctx *c, anet_error *err)
{
    anet_atomic a;
    int rc = fig_open(c, "_claims.csv", &a, err);
    if (rc != ANET_OK)
        return rc;
    fputs("figure,statement,study,measured,ci95,unit,verdict,note\n", a.f);
    for (int i = 0; i < c->n_claims; i++) {
        const anet_figure_claim *k = &c->claims[i];
        const char *text[] = {c->def->id, k->statement, k->study,   NULL,
                              NULL,       k->unit,      k->verdict, k->note};
        const double num[] = {0, 0, 0, k->measured, k->ci95, 0, 0, 0};
        for (int f = 0; f < 8; f++) {
            if (f > 0)
                fputc(',', a.f);
            if (text[f] != NULL)
                anet_csv_field(a.f, text[f]);
            else
                number(a.f, num[f]);
        }
        fputc('\n', a.f);
    }
    return anet_atomic_commit(&a, err);
}

/* The parts one after another, each sweep on every job (and under mpirun,
 * on every rank). */
static int parts_in_turn(fig_ctx *c, const anet_figure_observer *obs, int *rank, anet_error *err)
{
    static part_sweep s;
    const int n = n_parts(c->def);
    int rc = ANET_OK;
    for (int i = 0; rc == ANET_OK && i < n; i++) {
        if ((rc = part_setup(c, c->def->parts[i], &s, err)) != ANET_OK)
            break;
        s.desc.rank = rank;
        if (obs != NULL && obs->part != NULL && anet_sweep_launched_rank() == 0)
            rc = obs->part(obs->ctx, c->def->parts[i]->name, i, n, err);
        if (rc == ANET_OK)
            rc = anet_sweep_run(&s.desc, obs != NULL ? &obs->sweep : NULL, err);
        part_free(&s);
    }
    return rc;
}

/* A part's sweep, as a child process's work. */
typedef struct {
    part_sweep s;
    const anet_sweep_observer *obs;
    anet_study_child ch;
    int left; /* runs not done before */
    int jobs; /* its share of the jobs while it runs */
} part_job;

static int part_child(void *ctx, anet_error *err)
{
    part_job *j = ctx;
    return anet_sweep_run(&j->s.desc, j->obs, err);
}

static part_job jobs_of[FIG_MAX_PARTS];

/* Whether the parts go together: on one machine with more than one job,
 * when some part has runs left but fewer than the jobs (Fig. 6's loops are
 * a run each: in turn, all but one core would wait). Sets up every part's
 * sweep in jobs_of (freed by parts_together). */
static int together(fig_ctx *c, const anet_figure_observer *obs)
{
    const int n = n_parts(c->def);
    if (n < 2 || c->d->jobs < 2 || anet_sweep_launched_ranks() > 1)
        return 0;
    int small = 0;
    for (int i = 0; i < n; i++) {
        part_job *j = &jobs_of[i];
        anet_error scratch;
        anet_error_reset(&scratch);
        anet_sweep_plan pl;
        /* a part that cannot be set up is run in turn, which reports it */
        if (part_setup(c, c->def->parts[i], &j->s, &scratch) != ANET_OK) {
            for (int k = 0; k < i; k++)
                part_free(&jobs_of[k].s);
            return 0;
        }
        j->obs = obs != NULL ? &obs->sweep : NULL;
        j->ch.pid = -1;
        j->left = anet_sweep_estimate(&j->s.desc, &pl, &scratch) == ANET_OK
                      ? pl.runs - pl.done_before
                      : c->d->jobs;
        small |= j->left > 0 && j->left < c->d->jobs;
    }
    if (!small)
        for (int i = 0; i < n; i++)
            part_free(&jobs_of[i].s);
    return small;
}

/* The parts at once, each sweep in a child process with a share of the
 * jobs (its runs left, at most what is free), the next part started as
 * jobs come free. A stop asked for is passed to the parts going (SIGTERM:
 * each stops its runs with their checkpoints). The first failure is
 * returned once every part has ended. */
static int parts_together(fig_ctx *c, const anet_figure_observer *obs, anet_error *err)
{
    const int n = n_parts(c->def);
    int rc = ANET_OK, pool = c->d->jobs, next = 0, running = 0, told = 0;
    while (next < n || running > 0) {
        const int stopping = c->d->stop != NULL && c->d->stop();
        while (rc == ANET_OK && !stopping && next < n && pool > 0) {
            part_job *j = &jobs_of[next];
            j->jobs = j->left < 1 ? 1 : j->left < pool ? j->left : pool;
            j->s.desc.jobs = j->jobs;
            if (obs != NULL && obs->part != NULL)
                rc = obs->part(obs->ctx, c->def->parts[next]->name, next, n, err);
            if (rc == ANET_OK &&
                (rc = anet_study_child_start(part_child, j, &j->ch, err)) == ANET_OK) {
                pool -= j->jobs;
                running++;
            }
            next++;
        }
        if ((rc != ANET_OK || stopping) && next < n) { /* start no more */
            for (int i = next; i < n; i++)
                part_free(&jobs_of[i].s);
            if (rc == ANET_OK)
                rc = anet_error_set(err, ANET_EINTR,
                                    "figure %s stopped: run the same command again to go on",
                                    c->def->id);
            next = n;
        }
        if (running == 0)
            break;
        if (stopping && !told) {
            for (int i = 0; i < n; i++)
                if (i < next && jobs_of[i].ch.pid > 0)
                    kill(jobs_of[i].ch.pid, SIGTERM);
            told = 1;
        }
        int st = 0;
        const pid_t pid = waitpid(-1, &st, WNOHANG);
        if (pid <= 0) {
            if (pid < 0 && errno != EINTR && errno != ECHILD)
                break;
            nanosleep(&(struct timespec){0, 100000000}, NULL);
            continue;
        }
        for (int i = 0; i < next; i++) {
            part_job *j = &jobs_of[i];
            if (j->ch.pid != pid)
                continue;
            anet_error e;
            anet_error_reset(&e);
            const int r = anet_study_child_wait(&j->ch, 1, st, &e);
            if (r != ANET_OK && rc == ANET_OK) {
                rc = r;
                if (err != NULL)
                    *err = e;
            }
            pool += j->jobs;
            running--;
            part_free(&j->s);
        }
    }
    return rc;
}

int anet_figure_run(const anet_figure_desc *d, const anet_figure_observer *obs, anet_error *err)
{
    int rc = check_desc(d, err);
    if (rc != ANET_OK)
        return rc;
    static fig_ctx c;
    c = (fig_ctx){.d = d, .def = &anet_fig_defs[d->figure]};
    if ((rc = anet_mkdirs(d->outdir, err)) != ANET_OK)
        return rc;
    int rank = 0;
    rc = together(&c, obs) ? parts_together(&c, obs, err) : parts_in_turn(&c, obs, &rank, err);
    if (d->rank != NULL)
        *d->rank = rank;
    if (rank > 0) /* rank 0 draws */
        return ANET_OK;
    if (rc == ANET_OK)
        rc = c.def->draw(&c, err);
    if (rc == ANET_OK)
        rc = write_claims(&c, err);
    if (rc == ANET_OK)
        rc = write_claims_md(&c, err);
    for (int i = 0; rc == ANET_OK && obs != NULL && obs->claim != NULL && i < c.n_claims; i++)
        rc = obs->claim(obs->ctx, &c.claims[i], err);
    return rc;
}
