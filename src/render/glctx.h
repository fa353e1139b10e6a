/* GL context backends: how an off-screen OpenGL 3.3+ core-profile context is
 * made, made current, destroyed, and how its GL functions are found.
 *
 * Each backend is a const type table (as GSL's gsl_odeiv2_step_type), picked
 * by name with anet_gl_backend_lookup. The table of known backends lives in
 * glctx.c; each backend lives in its own file (glctx_osmesa.c,
 * glctx_egl.c: EGL surfaceless, for Mesa builds without OSMesa), so adding
 * one is a new file and one line in that table. No GL or window-system header leaks through here:
 * the context is opaque and functions come back as a generic pointer, which the caller casts to the
 * right type (render/gl.h does that).
 */
#ifndef ANET_GLCTX_H
#define ANET_GLCTX_H

#include "core/error.h"

typedef struct anet_glctx anet_glctx; /* one backend's context, opaque */

typedef void (*anet_gl_proc)(void);

typedef struct {
    const char *name;
    /* Creates a context of at least GL 3.3 core profile whose default
     * framebuffer is width x height pixels (RGBA8), and makes it current.
     * NULL with err set (ANET_EIO "no GL context (<backend>): ...") when no
     * such context can be made, ANET_ENOMEM when memory runs out. */
    anet_glctx *(*create)(int width, int height, anet_error *err);
    /* Destroys ctx (releasing it first if it is current); NULL is a no-op. */
    void (*destroy)(anet_glctx *ctx);
    /* Makes ctx current on the calling thread. ANET_OK or ANET_EIO. */
    int (*make_current)(anet_glctx *ctx, anet_error *err);
    /* The address of GL function `name` ("glClear") for ctx, NULL if the
     * implementation has none. */
    anet_gl_proc (*get_proc_address)(anet_glctx *ctx, const char *name);
} anet_gl_backend;

/* The OSMesa backend (Mesa's off-screen library, software rendering). */
extern const anet_gl_backend anet_gl_backend_osmesa;
/* The EGL backend (Mesa's surfaceless platform, no window system). */
extern const anet_gl_backend anet_gl_backend_egl;

/* The backend called name; NULL or "" gives the default (the first known
 * backend, "osmesa"). NULL if no backend has that name. */
const anet_gl_backend *anet_gl_backend_lookup(const char *name);

/* The i-th known backend (0, 1, ...), NULL past the last: for listing the
 * names in messages. */
const anet_gl_backend *anet_gl_backend_at(int i);

#endif
