/* The renderer (render.h): GL objects behind one context, one draw per call.
 *
 * View: a world rectangle [xmin, xmax] x [ymin, ymax] of centre (cx, cy) maps
 * to a W x H image with one scale s = min(W / (xmax - xmin), H / (ymax -
 * ymin)) for both axes, the centre onto the image centre:
 *   px = W/2 + s (x - cx),  py = H/2 + s (y - cy)   (py up, GL window space)
 * so the rectangle is centred and the shorter side padded. Instance data is
 * uploaded as floats relative to (cx, cy), subtracted in double, so a view
 * far from the origin keeps full float precision.
 *
 * Pipeline: clear a multisampled RGBA8 renderbuffer to the background; draw
 * the shaded triangles (opaque, colour map from a texture, see
 * shaders/faces.frag) if any; blend in the triangles of colours of their
 * own (shaders/tris.frag, a colour per triangle from a buffer texture),
 * counting them in the stencil buffer, and darken where they overlap
 * (shaders/shade.frag, one full-image pass per layer); blend in the link
 * quads and then the node quads (coverage from the fragment shaders, see
 * shaders/links.frag);
 * resolve into a single-sample FBO with glBlitFramebuffer (with one sample
 * the drawing buffer is read directly); read back with glReadPixels and flip
 * the rows so row 0 is the top of the image.
 */
#include "render/render.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "render/colormap.h"
#include "render/gl.h"
#include "render/glctx.h"
#include "render/shaders.h"

#define MAX_SIDE        16384 /* largest width or height accepted before asking GL */
#define DEFAULT_SAMPLES 4     /* MSAA samples when desc->samples is 0 */
#define DEFAULT_WIDTH   2.0f  /* link width in pixels when desc->link_width is 0 */
#define LINK_FLOATS     7     /* per link instance: x0, y0, x1, y1, r, g, b */
#define NODE_FLOATS     5     /* per node instance: x, y, r, g, b */
#define FACE_FLOATS     3     /* per node vertex of the triangles: x, y, value */
#define TRI_FLOATS      2     /* per node vertex of the coloured triangles: x, y */

typedef struct {
    GLuint prog;
    GLint u_scale, u_center, u_viewport, u_size, u_alpha; /* u_size: half width or radius */
    GLint u_margin;                                       /* quad margin beyond the soft edge */
    GLuint vao, vbo;
} pass;

struct anet_renderer {
    const anet_gl_backend *backend;
    anet_glctx *ctx;
    anet_gl gl;
    int gl_loaded;
    int width, height, samples;
    float link_width, node_radius;
    float passive[3], active_on[3], active_off[3], node[3], background[3];
    double view[4];
    pass links, nodes, faces, tris;
    GLuint faces_ebo, cmap_tex;
    GLint u_range, u_cmap, u_entries;
    /* the coloured triangles: their colours as a buffer texture, the
     * overlap pass, the stencil buffer that counts layers (made at the
     * first draw that needs it) */
    GLuint face_buf, face_tex, shade_prog, shade_vao, rb_stencil;
    GLint u_colors, u_shade_alpha, max_tex_buffer;
    const anet_colormap *cmap;
    float margin; /* pixels the quads reach beyond the soft edge (docs/rendering.md) */
    GLuint fbo_ms, rb_ms, fbo_res, rb_res;
    float *inst; /* instance staging, inst_cap floats */
    size_t inst_cap;
    GLuint *idx; /* triangle index staging, idx_cap entries */
    size_t idx_cap;
    unsigned char *row; /* one image row, for the flip */
    char info[512];
};

const char *anet_renderer_info(const anet_renderer *r)
{
    return r != NULL ? r->info : "";
}

/* ---- checks of the description --------------------------------------- */

static int check_color(const float c[3], const char *name, anet_error *err)
{
    for (int k = 0; k < 3; k++)
        if (!(c[k] >= 0.0f && c[k] <= 1.0f))
            return anet_error_set(err, ANET_EINPUT,
                                  "render: colour %s = (%g, %g, %g): components must lie in [0, 1]",
                                  name, c[0], c[1], c[2]);
    return ANET_OK;
}

/* A world rectangle to show: all zeros (fit the nodes), or finite with
 * xmin < xmax and ymin < ymax. */
static int check_view(const double v[4], anet_error *err)
{
    if (v[0] == 0.0 && v[1] == 0.0 && v[2] == 0.0 && v[3] == 0.0)
        return ANET_OK;
    for (int k = 0; k < 4; k++)
        if (!isfinite(v[k]))
            return anet_error_set(err, ANET_EINPUT, "render: view[%d] is not finite", k);
    if (!(v[1] > v[0] && v[3] > v[2]))
        return anet_error_set(err, ANET_EINPUT,
                              "render: view (%g, %g, %g, %g): need xmin < xmax and ymin < ymax",
                              v[0], v[1], v[2], v[3]);
    return ANET_OK;
}

static int check_desc(const anet_render_desc *d, anet_error *err)
{
    if (d == NULL)
        return anet_error_set(err, ANET_EINPUT, "render: no description");
    if (d->width < 1 || d->height < 1 || d->width > MAX_SIDE || d->height > MAX_SIDE)
        return anet_error_set(err, ANET_EINPUT,
                              "render: image size %d x %d: each side must be in [1, %d]", d->width,
                              d->height, MAX_SIDE);
    if (d->samples < 0)
        return anet_error_set(err, ANET_EINPUT, "render: samples = %d: must be >= 0", d->samples);
    if (!(d->link_width >= 0.0f && d->link_width <= 1000.0f))
        return anet_error_set(err, ANET_EINPUT, "render: link_width = %g: must be in [0, 1000]",
                              d->link_width);
    if (!(d->node_radius >= 0.0f && d->node_radius <= 1000.0f))
        return anet_error_set(err, ANET_EINPUT, "render: node_radius = %g: must be in [0, 1000]",
                              d->node_radius);
    int rc_view = check_view(d->view, err);
    if (rc_view != ANET_OK)
        return rc_view;
    int rc;
    if ((rc = check_color(d->passive, "passive", err)) != ANET_OK ||
        (rc = check_color(d->active_on, "active_on", err)) != ANET_OK ||
        (rc = check_color(d->active_off, "active_off", err)) != ANET_OK ||
        (rc = check_color(d->node, "node", err)) != ANET_OK ||
        (rc = check_color(d->background, "background", err)) != ANET_OK)
        return rc;
    return ANET_OK;
}

/* ---- GL helpers --------------------------------------------------------- */

/* ANET_OK, or ANET_EIO naming the pending GL error and what was being done. */
static int check_gl(anet_renderer *r, const char *what, anet_error *err)
{
    GLenum e = r->gl.GetError();
    if (e == GL_NO_ERROR)
        return ANET_OK;
    while (r->gl.GetError() != GL_NO_ERROR) {
        /* drain the rest, so the next call starts clean */
    }
    return anet_error_set(err, ANET_EIO, "GL: %s (0x%04x) while %s", anet_gl_error_name(e),
                          (unsigned)e, what);
}

/* Copies a GL info log into out (size n) as one line: each run of line
 * breaks becomes "; ", trailing ones go. */
static void one_line(const char *log, char *out, size_t n)
{
    size_t k = 0;
    for (const char *p = log; *p != '\0' && k + 3 < n; p++) {
        if (*p != '\n' && *p != '\r') {
            out[k++] = *p;
            continue;
        }
        while (p[1] == '\n' || p[1] == '\r')
            p++;
        if (p[1] != '\0') {
            out[k++] = ';';
            out[k++] = ' ';
        }
    }
    out[k] = '\0';
}

static GLuint compile(anet_renderer *r, GLenum type, const char *src, const char *name,
                      anet_error *err)
{
    const anet_gl *gl = &r->gl;
    GLuint sh = gl->CreateShader(type);
    if (sh == 0) {
        anet_error_set(err, ANET_EIO, "GL: glCreateShader failed for %s", name);
        return 0;
    }
    gl->ShaderSource(sh, 1, &src, NULL);
    gl->CompileShader(sh);
    GLint ok = GL_FALSE;
    gl->GetShaderiv(sh, GL_COMPILE_STATUS, &ok);
    if (!ok) {
        char log[800] = "", line[800];
        gl->GetShaderInfoLog(sh, sizeof log, NULL, log);
        one_line(log, line, sizeof line);
        anet_error_set(err, ANET_EIO, "GL: compiling shader %s failed: %s", name, line);
        gl->DeleteShader(sh);
        return 0;
    }
    return sh;
}

/* A program from two embedded sources; 0 with err set on failure. */
static GLuint program(anet_renderer *r, const char *vs_src, const char *fs_src, const char *name,
                      anet_error *err)
{
    const anet_gl *gl = &r->gl;
    char vs_name[64], fs_name[64];
    snprintf(vs_name, sizeof vs_name, "%s.vert", name);
    snprintf(fs_name, sizeof fs_name, "%s.frag", name);
    GLuint vs = 0, fs = 0, prog = 0;
    if ((vs = compile(r, GL_VERTEX_SHADER, vs_src, vs_name, err)) == 0)
        goto fail;
    if ((fs = compile(r, GL_FRAGMENT_SHADER, fs_src, fs_name, err)) == 0)
        goto fail;
    if ((prog = gl->CreateProgram()) == 0) {
        anet_error_set(err, ANET_EIO, "GL: glCreateProgram failed for %s", name);
        goto fail;
    }
    gl->AttachShader(prog, vs);
    gl->AttachShader(prog, fs);
    gl->LinkProgram(prog);
    GLint ok = GL_FALSE;
    gl->GetProgramiv(prog, GL_LINK_STATUS, &ok);
    if (!ok) {
        char log[800] = "", line[800];
        gl->GetProgramInfoLog(prog, sizeof log, NULL, log);
        one_line(log, line, sizeof line);
        anet_error_set(err, ANET_EIO, "GL: linking shader program %s failed: %s", name, line);
        goto fail;
    }
    /* The program keeps what it needs; flagged shaders go with it. */
    gl->DeleteShader(vs);
    gl->DeleteShader(fs);
    return prog;

fail:
    if (prog != 0)
        gl->DeleteProgram(prog);
    if (fs != 0)
        gl->DeleteShader(fs);
    if (vs != 0)
        gl->DeleteShader(vs);
    return 0;
}

/* A program, its uniforms and a buffer whose layout is the given attribute
 * sizes (floats), one per location, interleaved: per instance (divisor 1)
 * or per vertex (divisor 0). */
static int make_pass(anet_renderer *r, pass *p, const char *vs, const char *fs, const char *name,
                     const char *size_uniform, const int *sizes, int n_attr, GLuint divisor,
                     anet_error *err)
{
    const anet_gl *gl = &r->gl;
    p->prog = program(r, vs, fs, name, err);
    if (p->prog == 0)
        return ANET_EIO; /* err says why */
    p->u_scale = gl->GetUniformLocation(p->prog, "u_scale");
    p->u_center = gl->GetUniformLocation(p->prog, "u_center");
    p->u_viewport = gl->GetUniformLocation(p->prog, "u_viewport");
    p->u_size = gl->GetUniformLocation(p->prog, size_uniform);
    p->u_alpha = gl->GetUniformLocation(p->prog, "u_alpha");
    p->u_margin = gl->GetUniformLocation(p->prog, "u_margin");

    gl->GenVertexArrays(1, &p->vao);
    gl->GenBuffers(1, &p->vbo);
    gl->BindVertexArray(p->vao);
    gl->BindBuffer(GL_ARRAY_BUFFER, p->vbo);
    int stride = 0;
    for (int i = 0; i < n_attr; i++)
        stride += sizes[i];
    size_t offset = 0;
    for (int i = 0; i < n_attr; i++) {
        gl->EnableVertexAttribArray((GLuint)i);
        gl->VertexAttribPointer((GLuint)i, sizes[i], GL_FLOAT, GL_FALSE,
                                stride * (GLsizei)sizeof(float), (const void *)(uintptr_t)offset);
        gl->VertexAttribDivisor((GLuint)i, divisor);
        offset += (size_t)sizes[i] * sizeof(float);
    }
    gl->BindVertexArray(0);
    gl->BindBuffer(GL_ARRAY_BUFFER, 0);
    return check_gl(r, "setting up the vertex buffers", err);
}

/* A framebuffer with one RGBA8 colour renderbuffer of `samples` samples (0:
 * single-sample). */
static int make_target(anet_renderer *r, GLuint *fbo, GLuint *rb, int samples, anet_error *err)
{
    const anet_gl *gl = &r->gl;
    gl->GenRenderbuffers(1, rb);
    gl->BindRenderbuffer(GL_RENDERBUFFER, *rb);
    gl->RenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_RGBA8, r->width, r->height);
    gl->GenFramebuffers(1, fbo);
    gl->BindFramebuffer(GL_FRAMEBUFFER, *fbo);
    gl->FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, *rb);
    GLenum status = gl->CheckFramebufferStatus(GL_FRAMEBUFFER);
    gl->BindFramebuffer(GL_FRAMEBUFFER, 0);
    gl->BindRenderbuffer(GL_RENDERBUFFER, 0);
    if (status != GL_FRAMEBUFFER_COMPLETE)
        return anet_error_set(err, ANET_EIO,
                              "GL: framebuffer %d x %d with %d samples incomplete (0x%04x)",
                              r->width, r->height, samples, (unsigned)status);
    return check_gl(r, "creating the framebuffers", err);
}

/* The colour map as a one-row RGB float texture of its n entries, linear
 * filtering, clamped at the ends (shaders/faces.frag), and the triangles'
 * index buffer, bound to their vertex array. */
static int make_colormap(anet_renderer *r, anet_error *err)
{
    const anet_gl *gl = &r->gl;
    gl->GenTextures(1, &r->cmap_tex);
    gl->BindTexture(GL_TEXTURE_2D, r->cmap_tex);
    gl->TexImage2D(GL_TEXTURE_2D, 0, GL_RGB32F, r->cmap->n, 1, 0, GL_RGB, GL_FLOAT, r->cmap->rgb);
    gl->TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    gl->TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    gl->TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    gl->TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    gl->BindTexture(GL_TEXTURE_2D, 0);
    r->u_cmap = gl->GetUniformLocation(r->faces.prog, "u_cmap");
    r->u_entries = gl->GetUniformLocation(r->faces.prog, "u_entries");
    r->u_range = r->faces.u_size;
    gl->GenBuffers(1, &r->faces_ebo);
    gl->BindVertexArray(r->faces.vao);
    gl->BindBuffer(GL_ELEMENT_ARRAY_BUFFER, r->faces_ebo);
    gl->BindVertexArray(0);
    gl->BindBuffer(GL_ELEMENT_ARRAY_BUFFER, 0);
    return check_gl(r, "setting up the colour map", err);
}

/* The coloured triangles' colour buffer and its buffer texture (RGBA8 per
 * triangle, shaders/tris.frag), the triangles' vertex array sharing the
 * shaded triangles' index buffer, and the overlap pass: its program and an
 * empty vertex array (its vertices come from gl_VertexID). */
static int make_tris(anet_renderer *r, anet_error *err)
{
    const anet_gl *gl = &r->gl;
    gl->BindVertexArray(r->tris.vao);
    gl->BindBuffer(GL_ELEMENT_ARRAY_BUFFER, r->faces_ebo);
    gl->BindVertexArray(0);
    gl->BindBuffer(GL_ELEMENT_ARRAY_BUFFER, 0);
    r->u_colors = gl->GetUniformLocation(r->tris.prog, "u_colors");
    gl->GenBuffers(1, &r->face_buf);
    gl->BindBuffer(GL_TEXTURE_BUFFER, r->face_buf);
    gl->BufferData(GL_TEXTURE_BUFFER, 4, NULL, GL_STREAM_DRAW);
    gl->GenTextures(1, &r->face_tex);
    gl->BindTexture(GL_TEXTURE_BUFFER, r->face_tex);
    gl->TexBuffer(GL_TEXTURE_BUFFER, GL_RGBA8, r->face_buf);
    gl->BindTexture(GL_TEXTURE_BUFFER, 0);
    gl->BindBuffer(GL_TEXTURE_BUFFER, 0);
    gl->GetIntegerv(GL_MAX_TEXTURE_BUFFER_SIZE, &r->max_tex_buffer);
    r->shade_prog = program(r, anet_shader_shade_vert, anet_shader_shade_frag, "shade", err);
    if (r->shade_prog == 0)
        return ANET_EIO; /* err says why */
    r->u_shade_alpha = gl->GetUniformLocation(r->shade_prog, "u_alpha");
    gl->GenVertexArrays(1, &r->shade_vao);
    return check_gl(r, "setting up the coloured triangles", err);
}

/* What the coloured triangles need, made at the first draw that has them
 * (a renderer of links alone compiles no more programs than before): their
 * pass (make_tris) and the stencil buffer of the drawing framebuffer (its
 * samples), which counts them over each sample. */
static int make_stencil(anet_renderer *r, anet_error *err)
{
    if (r->rb_stencil != 0)
        return ANET_OK;
    static const int tri_attrs[] = {2}; /* a_pos */
    if (r->tris.prog == 0 && (make_pass(r, &r->tris, anet_shader_tris_vert, anet_shader_tris_frag,
                                        "tris", "u_size", tri_attrs, 1, 0, err) != ANET_OK ||
                              make_tris(r, err) != ANET_OK))
        return err->status;
    const anet_gl *gl = &r->gl;
    gl->GenRenderbuffers(1, &r->rb_stencil);
    gl->BindRenderbuffer(GL_RENDERBUFFER, r->rb_stencil);
    gl->RenderbufferStorageMultisample(GL_RENDERBUFFER, r->samples, GL_DEPTH24_STENCIL8, r->width,
                                       r->height);
    gl->BindFramebuffer(GL_FRAMEBUFFER, r->fbo_ms);
    gl->FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER,
                                r->rb_stencil);
    GLenum status = gl->CheckFramebufferStatus(GL_FRAMEBUFFER);
    gl->BindFramebuffer(GL_FRAMEBUFFER, 0);
    gl->BindRenderbuffer(GL_RENDERBUFFER, 0);
    if (status != GL_FRAMEBUFFER_COMPLETE)
        return anet_error_set(err, ANET_EIO,
                              "GL: framebuffer %d x %d with %d samples and a stencil buffer "
                              "incomplete (0x%04x)",
                              r->width, r->height, r->samples, (unsigned)status);
    return check_gl(r, "creating the stencil buffer", err);
}

/* ---- alloc / free -------------------------------------------------------- */

void anet_renderer_free(anet_renderer *r)
{
    if (r == NULL)
        return;
    if (r->ctx != NULL) {
        if (r->gl_loaded && r->backend->make_current(r->ctx, NULL) == ANET_OK) {
            const anet_gl *gl = &r->gl;
            /* Names 0 are ignored by glDelete*, so partial setups free alike. */
            gl->DeleteFramebuffers(1, &r->fbo_ms);
            gl->DeleteFramebuffers(1, &r->fbo_res);
            gl->DeleteRenderbuffers(1, &r->rb_ms);
            gl->DeleteRenderbuffers(1, &r->rb_res);
            gl->DeleteVertexArrays(1, &r->links.vao);
            gl->DeleteVertexArrays(1, &r->nodes.vao);
            gl->DeleteBuffers(1, &r->links.vbo);
            gl->DeleteBuffers(1, &r->nodes.vbo);
            gl->DeleteVertexArrays(1, &r->faces.vao);
            gl->DeleteBuffers(1, &r->faces.vbo);
            gl->DeleteBuffers(1, &r->faces_ebo);
            gl->DeleteTextures(1, &r->cmap_tex);
            gl->DeleteVertexArrays(1, &r->tris.vao);
            gl->DeleteBuffers(1, &r->tris.vbo);
            gl->DeleteVertexArrays(1, &r->shade_vao);
            gl->DeleteBuffers(1, &r->face_buf);
            gl->DeleteTextures(1, &r->face_tex);
            gl->DeleteRenderbuffers(1, &r->rb_stencil);
            gl->DeleteProgram(r->links.prog);
            gl->DeleteProgram(r->nodes.prog);
            gl->DeleteProgram(r->faces.prog);
            gl->DeleteProgram(r->tris.prog);
            gl->DeleteProgram(r->shade_prog);
        }
        r->backend->destroy(r->ctx);
    }
    free(r->inst);
    free(r->idx);
    free(r->row);
    free(r);
}

anet_renderer *anet_renderer_alloc(const anet_render_desc *desc, anet_error *err)
{
    if (check_desc(desc, err) != ANET_OK)
        return NULL;
    const anet_gl_backend *backend =
        anet_gl_backend_find(desc->backend, "render", ANET_EINPUT, err);
    if (backend == NULL)
        return NULL;

    const anet_colormap *cmap = anet_colormap_lookup(desc->colormap);
    if (cmap == NULL) {
        anet_error_set(err, ANET_EINPUT, "render: unknown colour map '%s'", desc->colormap);
        return NULL;
    }

    anet_renderer *r = calloc(1, sizeof *r);
    if (r == NULL) {
        anet_error_set(err, ANET_ENOMEM, "render: no memory for a renderer");
        return NULL;
    }
    r->backend = backend;
    r->cmap = cmap;
    r->width = desc->width;
    r->height = desc->height;
    r->link_width = desc->link_width > 0.0f ? desc->link_width : DEFAULT_WIDTH;
    r->node_radius = desc->node_radius;
    memcpy(r->view, desc->view, sizeof r->view);
    memcpy(r->passive, desc->passive, sizeof r->passive);
    memcpy(r->active_on, desc->active_on, sizeof r->active_on);
    memcpy(r->active_off, desc->active_off, sizeof r->active_off);
    memcpy(r->node, desc->node, sizeof r->node);
    memcpy(r->background, desc->background, sizeof r->background);

    r->row = malloc((size_t)r->width * 4);
    if (r->row == NULL) {
        anet_error_set(err, ANET_ENOMEM, "render: no memory for a %d-pixel row", r->width);
        goto fail;
    }

    r->ctx = backend->create(r->width, r->height, err);
    if (r->ctx == NULL)
        goto fail;
    if (anet_gl_load(&r->gl, backend, r->ctx, err) != ANET_OK)
        goto fail;
    r->gl_loaded = 1;
    const anet_gl *gl = &r->gl;
    while (gl->GetError() != GL_NO_ERROR) {
        /* start from a clean error state */
    }

    GLint major = 0, minor = 0;
    gl->GetIntegerv(GL_MAJOR_VERSION, &major);
    gl->GetIntegerv(GL_MINOR_VERSION, &minor);
    const char *renderer = (const char *)gl->GetString(GL_RENDERER);
    const char *version = (const char *)gl->GetString(GL_VERSION);
    snprintf(r->info, sizeof r->info, "%s; %s", renderer != NULL ? renderer : "?",
             version != NULL ? version : "?");
    if (major < 3 || (major == 3 && minor < 3)) {
        anet_error_set(err, ANET_EIO, "no GL context (%s): got OpenGL %d.%d (%s), need 3.3 core",
                       backend->name, (int)major, (int)minor, r->info);
        goto fail;
    }

    GLint max_rb = 0, max_samples = 0;
    gl->GetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max_rb);
    gl->GetIntegerv(GL_MAX_SAMPLES, &max_samples);
    if (r->width > max_rb || r->height > max_rb) {
        anet_error_set(err, ANET_EINPUT, "render: image size %d x %d exceeds the GL limit %d",
                       r->width, r->height, (int)max_rb);
        goto fail;
    }
    if (desc->samples == 0)
        r->samples = DEFAULT_SAMPLES < max_samples ? DEFAULT_SAMPLES : (int)max_samples;
    else if (desc->samples > max_samples) {
        anet_error_set(err, ANET_EINPUT, "render: samples = %d exceeds GL_MAX_SAMPLES = %d (%s)",
                       desc->samples, (int)max_samples, r->info);
        goto fail;
    } else
        r->samples = desc->samples;
    if (r->samples < 2)
        r->samples = 0; /* one sample is a plain single-sample buffer */
    /* With MSAA, every sample of a pixel whose centre has coverage must lie
     * inside the quad: a 1-pixel margin. Without, pixel centres are all
     * that is sampled and coverage is 0 half a pixel beyond the edge. */
    r->margin = r->samples > 0 ? 1.0f : 0.5f;

    static const int link_attrs[] = {2, 2, 3}; /* a_p0, a_p1, a_color */
    static const int node_attrs[] = {2, 3};    /* a_center, a_color */
    static const int face_attrs[] = {2, 1};    /* a_pos, a_value */
    if (make_pass(r, &r->links, anet_shader_links_vert, anet_shader_links_frag, "links",
                  "u_half_width", link_attrs, 3, 1, err) != ANET_OK)
        goto fail;
    if (make_pass(r, &r->nodes, anet_shader_nodes_vert, anet_shader_nodes_frag, "nodes", "u_radius",
                  node_attrs, 2, 1, err) != ANET_OK)
        goto fail;
    if (make_pass(r, &r->faces, anet_shader_faces_vert, anet_shader_faces_frag, "faces", "u_range",
                  face_attrs, 2, 0, err) != ANET_OK)
        goto fail;
    if (make_colormap(r, err) != ANET_OK)
        goto fail;
    if (make_target(r, &r->fbo_ms, &r->rb_ms, r->samples, err) != ANET_OK)
        goto fail;
    /* one sample: the drawing buffer is read directly, no resolve */
    if (r->samples > 0 && make_target(r, &r->fbo_res, &r->rb_res, 0, err) != ANET_OK)
        goto fail;
    return r;

fail:
    anet_renderer_free(r);
    return NULL;
}

/* ---- draw ---------------------------------------------------------------- */

static int check_draw_list(const anet_draw_list *dl, anet_error *err)
{
    if (dl == NULL)
        return anet_error_set(err, ANET_EINPUT, "render: no draw list");
    if (dl->n_nodes < 0 || dl->n_links < 0)
        return anet_error_set(err, ANET_EINPUT, "render: draw list with %d nodes and %d links",
                              dl->n_nodes, dl->n_links);
    if (dl->n_nodes > 0 && (dl->x == NULL || dl->y == NULL))
        return anet_error_set(err, ANET_EINPUT, "render: draw list without node positions");
    if (dl->n_links > 0 && (dl->a == NULL || dl->b == NULL || dl->category == NULL))
        return anet_error_set(err, ANET_EINPUT,
                              "render: draw list without link ends or categories");
    for (int i = 0; i < dl->n_nodes; i++)
        if (!isfinite(dl->x[i]) || !isfinite(dl->y[i]))
            return anet_error_set(err, ANET_EINPUT, "render: node %d at (%g, %g) is not finite", i,
                                  dl->x[i], dl->y[i]);
    for (int l = 0; l < dl->n_links; l++) {
        if (dl->a[l] < 0 || dl->a[l] >= dl->n_nodes || dl->b[l] < 0 || dl->b[l] >= dl->n_nodes)
            return anet_error_set(err, ANET_EINPUT,
                                  "render: link %d joins nodes %d and %d, outside [0, %d)", l,
                                  dl->a[l], dl->b[l], dl->n_nodes);
        if (dl->category[l] > ANET_LINK_ACTIVE_OFF)
            return anet_error_set(err, ANET_EINPUT, "render: link %d has category %d", l,
                                  (int)dl->category[l]);
    }
    if (dl->link_value != NULL) {
        if (!(dl->value_range > 0.0 && isfinite(dl->value_range)))
            return anet_error_set(err, ANET_EINPUT,
                                  "render: value range %g: must be > 0 and finite",
                                  dl->value_range);
        for (int l = 0; l < dl->n_links; l++)
            if (!isfinite(dl->link_value[l]))
                return anet_error_set(err, ANET_EINPUT, "render: link %d has value %g", l,
                                      dl->link_value[l]);
    }
    if (dl->n_faces < 0)
        return anet_error_set(err, ANET_EINPUT, "render: draw list with %d triangles", dl->n_faces);
    if (dl->n_faces == 0)
        return ANET_OK;
    if (dl->faces == NULL || (dl->node_value == NULL && dl->face_rgba == NULL))
        return anet_error_set(err, ANET_EINPUT,
                              "render: draw list with triangles but no corners, node values or "
                              "triangle colours");
    if (dl->node_value != NULL && !(dl->value_range > 0.0 && isfinite(dl->value_range)))
        return anet_error_set(err, ANET_EINPUT, "render: value range %g: must be > 0 and finite",
                              dl->value_range);
    if (dl->face_rgba != NULL && !(dl->face_overlap_shade >= 0.0 && dl->face_overlap_shade < 1.0))
        return anet_error_set(err, ANET_EINPUT,
                              "render: face_overlap_shade = %g: must be in [0, 1)",
                              dl->face_overlap_shade);
    for (int t = 0; t < 3 * dl->n_faces; t++)
        if (dl->faces[t] < 0 || dl->faces[t] >= dl->n_nodes)
            return anet_error_set(err, ANET_EINPUT,
                                  "render: triangle %d has corner %d, outside [0, %d)", t / 3,
                                  dl->faces[t], dl->n_nodes);
    for (int i = 0; dl->node_value != NULL && i < dl->n_nodes; i++)
        if (!isfinite(dl->node_value[i]))
            return anet_error_set(err, ANET_EINPUT, "render: node %d has value %g", i,
                                  dl->node_value[i]);
    return ANET_OK;
}

/* The world rectangle shown: desc->view, or when that is all zero the
 * bounding box of the nodes grown by 5% of its longer side on every side. */
static void view_of(const anet_renderer *r, const anet_draw_list *dl, double v[4])
{
    const double *d = r->view;
    if (d[0] != 0.0 || d[1] != 0.0 || d[2] != 0.0 || d[3] != 0.0) {
        memcpy(v, d, 4 * sizeof *v);
        return;
    }
    if (dl->n_nodes == 0) {
        v[0] = v[2] = -1.0;
        v[1] = v[3] = 1.0;
        return;
    }
    v[0] = v[1] = dl->x[0];
    v[2] = v[3] = dl->y[0];
    for (int i = 1; i < dl->n_nodes; i++) {
        v[0] = fmin(v[0], dl->x[i]);
        v[1] = fmax(v[1], dl->x[i]);
        v[2] = fmin(v[2], dl->y[i]);
        v[3] = fmax(v[3], dl->y[i]);
    }
    double m = 0.05 * fmax(v[1] - v[0], v[3] - v[2]);
    if (!(m > 0.0))
        m = 1.0; /* a single point */
    v[0] -= m;
    v[1] += m;
    v[2] -= m;
    v[3] += m;
}

/* Room in the staging buffers for dl: instance floats for the largest pass
 * and the shaded triangles' indices (the coloured ones are uploaded from
 * the draw list). ANET_OK or ANET_ENOMEM with err set. */
static int reserve(anet_renderer *r, const anet_draw_list *dl, anet_error *err)
{
    size_t n = (size_t)dl->n_links * LINK_FLOATS;
    if ((size_t)dl->n_nodes * NODE_FLOATS > n) /* NODE_FLOATS >= FACE_FLOATS, TRI_FLOATS */
        n = (size_t)dl->n_nodes * NODE_FLOATS;
    if (n > r->inst_cap) {
        float *p = realloc(r->inst, n * sizeof *p);
        if (p == NULL)
            return anet_error_set(err, ANET_ENOMEM, "render: no memory for %zu instance floats", n);
        r->inst = p;
        r->inst_cap = n;
    }
    if (dl->node_value != NULL && (size_t)dl->n_faces * 3 > r->idx_cap) {
        GLuint *p = realloc(r->idx, (size_t)dl->n_faces * 3 * sizeof *p);
        if (p == NULL)
            return anet_error_set(err, ANET_ENOMEM, "render: no memory for %d triangles",
                                  dl->n_faces);
        r->idx = p;
        r->idx_cap = (size_t)dl->n_faces * 3;
    }
    return ANET_OK;
}

/* Where a draw puts the world: positions are staged relative to the view
 * centre (cx, cy), in double, and scaled by `scale` pixels per unit. */
typedef struct {
    double cx, cy;
    float scale;
} placement;

static void set_view_uniforms(const anet_renderer *r, const pass *p, float scale)
{
    const anet_gl *gl = &r->gl;
    gl->Uniform2f(p->u_scale, scale, scale);
    gl->Uniform2f(p->u_center, 0.5f * (float)r->width, 0.5f * (float)r->height);
    gl->Uniform2f(p->u_viewport, (float)r->width, (float)r->height);
}

/* Uploads the first n * floats staged floats (r->inst) into pass p's
 * buffer and draws them with p's vertex array (its program and uniforms
 * already set): with indices (n_idx of them, staged in r->idx) as indexed
 * triangles of n vertices, else as n instances of the 4-vertex quad. */
static void upload_and_draw(const anet_renderer *r, const pass *p, int n, int floats, int n_idx)
{
    const anet_gl *gl = &r->gl;
    gl->BindVertexArray(p->vao);
    gl->BindBuffer(GL_ARRAY_BUFFER, p->vbo);
    gl->BufferData(GL_ARRAY_BUFFER, (GLsizeiptr)((size_t)n * floats * sizeof(float)), r->inst,
                   GL_STREAM_DRAW);
    if (n_idx > 0) {
        /* into the index buffer bound to p's vertex array */
        gl->BufferData(GL_ELEMENT_ARRAY_BUFFER, (GLsizeiptr)((size_t)n_idx * sizeof(GLuint)),
                       r->idx, GL_STREAM_DRAW);
        gl->DrawElements(GL_TRIANGLES, n_idx, GL_UNSIGNED_INT, NULL);
    } else
        gl->DrawArraysInstanced(GL_TRIANGLE_STRIP, 0, 4, n);
}

/* The shaded triangles, opaque, one vertex per node with its value, the
 * colour map from its texture. */
static void draw_faces(anet_renderer *r, const anet_draw_list *dl, const placement *pl)
{
    const anet_gl *gl = &r->gl;
    for (int i = 0; i < dl->n_nodes; i++) {
        float *f = r->inst + (size_t)i * FACE_FLOATS;
        f[0] = (float)(dl->x[i] - pl->cx);
        f[1] = (float)(dl->y[i] - pl->cy);
        f[2] = (float)dl->node_value[i];
    }
    for (int t = 0; t < 3 * dl->n_faces; t++)
        r->idx[t] = (GLuint)dl->faces[t];
    gl->UseProgram(r->faces.prog);
    set_view_uniforms(r, &r->faces, pl->scale);
    gl->Uniform1f(r->u_range, (float)dl->value_range);
    gl->Uniform1f(r->u_entries, (float)r->cmap->n);
    gl->Uniform1i(r->u_cmap, 0);
    gl->ActiveTexture(GL_TEXTURE0);
    gl->BindTexture(GL_TEXTURE_2D, r->cmap_tex);
    upload_and_draw(r, &r->faces, dl->n_nodes, FACE_FLOATS, 3 * dl->n_faces);
    gl->BindTexture(GL_TEXTURE_2D, 0);
}

/* The triangles flat in their own colours (dl->face_rgba), blended, each
 * counted in the stencil buffer (cleared to 0); then, with an overlap
 * shade, one full-image pass for each k = 2 .. ANET_RENDER_MAX_LAYERS
 * darkening by that shade the samples k or more triangles covered. The
 * indices are uploaded unless draw_faces did (uploaded = 1). */
static void draw_tris(anet_renderer *r, const anet_draw_list *dl, const placement *pl, int uploaded)
{
    const anet_gl *gl = &r->gl;
    for (int i = 0; i < dl->n_nodes; i++) {
        float *f = r->inst + (size_t)i * TRI_FLOATS;
        f[0] = (float)(dl->x[i] - pl->cx);
        f[1] = (float)(dl->y[i] - pl->cy);
    }
    gl->UseProgram(r->tris.prog);
    set_view_uniforms(r, &r->tris, pl->scale);
    gl->Uniform1i(r->u_colors, 0);
    gl->BindBuffer(GL_TEXTURE_BUFFER, r->face_buf);
    gl->BufferData(GL_TEXTURE_BUFFER, (GLsizeiptr)((size_t)dl->n_faces * 4), dl->face_rgba,
                   GL_STREAM_DRAW);
    gl->BindBuffer(GL_TEXTURE_BUFFER, 0);
    gl->ActiveTexture(GL_TEXTURE0);
    gl->BindTexture(GL_TEXTURE_BUFFER, r->face_tex);
    gl->BindVertexArray(r->tris.vao);
    gl->BindBuffer(GL_ARRAY_BUFFER, r->tris.vbo);
    gl->BufferData(GL_ARRAY_BUFFER, (GLsizeiptr)((size_t)dl->n_nodes * TRI_FLOATS * sizeof(float)),
                   r->inst, GL_STREAM_DRAW);
    /* the corners are checked to be nodes, so >= 0: as GLuint, the same bits */
    if (!uploaded)
        gl->BufferData(GL_ELEMENT_ARRAY_BUFFER,
                       (GLsizeiptr)((size_t)dl->n_faces * 3 * sizeof(GLuint)), dl->faces,
                       GL_STREAM_DRAW);
    gl->Enable(GL_STENCIL_TEST);
    gl->StencilFunc(GL_ALWAYS, 0, 0xff);
    gl->StencilOp(GL_KEEP, GL_KEEP, GL_INCR);
    gl->DrawElements(GL_TRIANGLES, 3 * dl->n_faces, GL_UNSIGNED_INT, NULL);
    gl->BindTexture(GL_TEXTURE_BUFFER, 0);
    if (dl->face_overlap_shade > 0.0) {
        gl->UseProgram(r->shade_prog);
        gl->Uniform1f(r->u_shade_alpha, (float)dl->face_overlap_shade);
        gl->BindVertexArray(r->shade_vao);
        gl->StencilOp(GL_KEEP, GL_KEEP, GL_KEEP);
        for (int k = 2; k <= ANET_RENDER_MAX_LAYERS; k++) {
            gl->StencilFunc(GL_LEQUAL, k, 0xff); /* k <= the count */
            gl->DrawArrays(GL_TRIANGLES, 0, 3);
        }
    }
    gl->Disable(GL_STENCIL_TEST);
}

/* The links, blended: each in its category's colour, or the colour map's
 * colour of its value when the draw list gives link values. */
static void draw_links(anet_renderer *r, const anet_draw_list *dl, const placement *pl)
{
    const anet_gl *gl = &r->gl;
    const float *colors[3] = {r->passive, r->active_on, r->active_off};
    for (int l = 0; l < dl->n_links; l++) {
        float *f = r->inst + (size_t)l * LINK_FLOATS;
        int a = dl->a[l], b = dl->b[l];
        float mapped[3];
        const float *c = colors[dl->category[l]];
        if (dl->link_value != NULL) {
            anet_colormap_symmetric(r->cmap, dl->link_value[l], dl->value_range, mapped);
            c = mapped;
        }
        f[0] = (float)(dl->x[a] - pl->cx);
        f[1] = (float)(dl->y[a] - pl->cy);
        f[2] = (float)(dl->x[b] - pl->cx);
        f[3] = (float)(dl->y[b] - pl->cy);
        f[4] = c[0];
        f[5] = c[1];
        f[6] = c[2];
    }
    /* Lines under a pixel wide are drawn one pixel wide and fainter. */
    float w = r->link_width;
    gl->UseProgram(r->links.prog);
    set_view_uniforms(r, &r->links, pl->scale);
    gl->Uniform1f(r->links.u_size, 0.5f * (w > 1.0f ? w : 1.0f));
    gl->Uniform1f(r->links.u_alpha, w < 1.0f ? w : 1.0f);
    gl->Uniform1f(r->links.u_margin, r->margin);
    upload_and_draw(r, &r->links, dl->n_links, LINK_FLOATS, 0);
}

/* The node discs, blended over the links, all in the node colour. */
static void draw_nodes(anet_renderer *r, const anet_draw_list *dl, const placement *pl)
{
    const anet_gl *gl = &r->gl;
    for (int i = 0; i < dl->n_nodes; i++) {
        float *f = r->inst + (size_t)i * NODE_FLOATS;
        f[0] = (float)(dl->x[i] - pl->cx);
        f[1] = (float)(dl->y[i] - pl->cy);
        f[2] = r->node[0];
        f[3] = r->node[1];
        f[4] = r->node[2];
    }
    /* Discs under a pixel across are drawn one pixel across, fainter by
     * the ratio of the areas. */
    float rad = r->node_radius;
    gl->UseProgram(r->nodes.prog);
    set_view_uniforms(r, &r->nodes, pl->scale);
    gl->Uniform1f(r->nodes.u_size, rad > 0.5f ? rad : 0.5f);
    gl->Uniform1f(r->nodes.u_alpha, rad < 0.5f ? 4.0f * rad * rad : 1.0f);
    gl->Uniform1f(r->nodes.u_margin, r->margin);
    upload_and_draw(r, &r->nodes, dl->n_nodes, NODE_FLOATS, 0);
}

/* Resolves the drawing buffer (with MSAA) and reads it back into rgba, top
 * row first. ANET_OK or ANET_EIO with err set. */
static int read_back(anet_renderer *r, unsigned char *rgba, anet_error *err)
{
    const anet_gl *gl = &r->gl;
    if (r->samples > 0) {
        gl->BindFramebuffer(GL_READ_FRAMEBUFFER, r->fbo_ms);
        gl->BindFramebuffer(GL_DRAW_FRAMEBUFFER, r->fbo_res);
        gl->BlitFramebuffer(0, 0, r->width, r->height, 0, 0, r->width, r->height,
                            GL_COLOR_BUFFER_BIT, GL_NEAREST);
    }
    gl->BindFramebuffer(GL_READ_FRAMEBUFFER, r->samples > 0 ? r->fbo_res : r->fbo_ms);
    gl->PixelStorei(GL_PACK_ALIGNMENT, 1);
    gl->ReadPixels(0, 0, r->width, r->height, GL_RGBA, GL_UNSIGNED_BYTE, rgba);
    gl->BindFramebuffer(GL_FRAMEBUFFER, 0);
    int rc = check_gl(r, "resolving and reading back the image", err);
    if (rc != ANET_OK)
        return rc;

    /* GL's first row is the bottom one. */
    size_t stride = (size_t)r->width * 4;
    for (int j = 0; j < r->height / 2; j++) {
        unsigned char *top = rgba + (size_t)j * stride;
        unsigned char *bottom = rgba + (size_t)(r->height - 1 - j) * stride;
        memcpy(r->row, top, stride);
        memcpy(top, bottom, stride);
        memcpy(bottom, r->row, stride);
    }
    return ANET_OK;
}

int anet_renderer_draw(anet_renderer *r, const anet_draw_list *dl, unsigned char *rgba,
                       anet_error *err)
{
    if (r == NULL || rgba == NULL)
        return anet_error_set(err, ANET_EINPUT, "render: no renderer or no image buffer");
    int rc;
    if ((rc = check_draw_list(dl, err)) != ANET_OK || (rc = reserve(r, dl, err)) != ANET_OK ||
        (rc = r->backend->make_current(r->ctx, err)) != ANET_OK)
        return rc;
    const anet_gl *gl = &r->gl;

    int tris = dl->n_faces > 0 && dl->face_rgba != NULL;
    if (tris && (rc = make_stencil(r, err)) != ANET_OK)
        return rc;
    if (tris && dl->n_faces > r->max_tex_buffer)
        return anet_error_set(err, ANET_EINPUT,
                              "render: %d coloured triangles exceed GL_MAX_TEXTURE_BUFFER_SIZE = "
                              "%d (%s)",
                              dl->n_faces, (int)r->max_tex_buffer, r->info);
    double v[4];
    view_of(r, dl, v);
    placement pl = {0.5 * (v[0] + v[1]), 0.5 * (v[2] + v[3]),
                    (float)fmin(r->width / (v[1] - v[0]), r->height / (v[3] - v[2]))};

    gl->BindFramebuffer(GL_FRAMEBUFFER, r->fbo_ms);
    gl->Viewport(0, 0, r->width, r->height);
    gl->ClearColor(r->background[0], r->background[1], r->background[2], 1.0f);
    gl->ClearStencil(0);
    gl->Clear(GL_COLOR_BUFFER_BIT | (tris ? GL_STENCIL_BUFFER_BIT : 0));
    int shaded = dl->n_faces > 0 && dl->node_value != NULL;
    if (shaded)
        draw_faces(r, dl, &pl);
    gl->Enable(GL_BLEND);
    /* Colour: coverage-weighted over; alpha stays 1 on the opaque background. */
    gl->BlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
    if (tris)
        draw_tris(r, dl, &pl, shaded);
    if (dl->n_links > 0)
        draw_links(r, dl, &pl);
    if (r->node_radius > 0.0f && dl->n_nodes > 0)
        draw_nodes(r, dl, &pl);
    gl->BindVertexArray(0);
    gl->BindBuffer(GL_ARRAY_BUFFER, 0);
    gl->UseProgram(0);
    gl->Disable(GL_BLEND);
    if ((rc = check_gl(r, "drawing", err)) != ANET_OK)
        return rc;
    return read_back(r, rgba, err);
}

int anet_renderer_set_view(anet_renderer *r, const double view[4], anet_error *err)
{
    int rc = check_view(view, err);
    if (rc == ANET_OK)
        memcpy(r->view, view, sizeof r->view);
    return rc;
}
