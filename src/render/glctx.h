/* GL context backends: how an off-screen OpenGL 3.3+ core-profile context is
 * made, made current, destroyed, and how its GL functions are found.
 *
 * Each backend is a const type table (as GSL's gsl_odeiv2_step_type), picked
 * by name with anet_gl_backend_lookup or anet_gl_backend_find. The table of
 * this build's backends lives in glctx.c; each backend lives in its own file
 * (glctx_osmesa.c, glctx_egl.c: EGL surfaceless, for Mesa builds without
 * OSMesa), so adding one is a new file and one line in that table. OSMesa is
 * optional at build time (CMake's ANET_OSMESA; Mesa 25.1 removed it): a build
 * without it has EGL only, and EGL is then the default. No GL or
 * window-system header leaks through here: the context is opaque and
 * functions come back as a generic pointer, which the caller casts to the
 * right type (render/gl.h does that).
 */
#ifndef ANET_GLCTX_H
#define ANET_GLCTX_H

#include <stddef.h>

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

/* The OSMesa backend (Mesa's off-screen library, software rendering); only
 * in builds with OSMesa (anet_gl_osmesa_absent() == NULL). */
extern const anet_gl_backend anet_gl_backend_osmesa;
/* The EGL backend (Mesa's surfaceless platform, no window system). */
extern const anet_gl_backend anet_gl_backend_egl;

/* The backend called name; NULL or "" gives the default (this build's
 * first: "osmesa" when it has OSMesa, else "egl"). NULL if this build has no
 * backend of that name. */
const anet_gl_backend *anet_gl_backend_lookup(const char *name);

/* As anet_gl_backend_lookup, but a name this build has no backend for is an
 * error (status, the message starting "<who>: "): an unknown name lists this
 * build's backends; "osmesa" in a build without OSMesa says so, why, and how
 * to get it. */
const anet_gl_backend *anet_gl_backend_find(const char *name, const char *who, int status,
                                            anet_error *err);

/* The i-th backend of this build (0, 1, ...; the default first), NULL past
 * the last. */
const anet_gl_backend *anet_gl_backend_at(int i);

/* "osmesa, egl": this build's backends, the default first, into buf (always
 * terminated); returns buf. */
char *anet_gl_backend_names(char *buf, size_t size);

/* NULL when this build has the OSMesa backend; else why not ("it was
 * configured with -DANET_OSMESA=OFF", ...), for messages and tests. */
const char *anet_gl_osmesa_absent(void);

#endif
