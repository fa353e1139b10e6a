/* The EGL backend: an OpenGL (not GLES) 3.3+ core-profile context on Mesa's
 * surfaceless platform (EGL_MESA_platform_surfaceless), made current with
 * EGL_NO_SURFACE (EGL_KHR_surfaceless_context). No window system, no
 * pbuffer: the renderer draws into framebuffer objects of its own and never
 * touches the default framebuffer, so the context needs none. This is the
 * way to a headless context on Mesa builds that no longer ship OSMesa
 * (Mesa >= 25.1). Without a GPU (or with LIBGL_ALWAYS_SOFTWARE=1) Mesa runs
 * it on llvmpipe, the same rasteriser as OSMesa.
 */
#include "render/glctx.h"

#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <EGL/egl.h>
#include <EGL/eglext.h>

struct anet_glctx {
    EGLContext ctx;
};

/* One display for all contexts of the process. eglGetPlatformDisplay hands
 * out the same EGLDisplay for the same arguments, and eglTerminate on it
 * would pull it from under every other context still alive, so it is
 * initialised with the first context and terminated with the last one,
 * counted here. The mutex keeps the count right if renderers are made on
 * several threads. */
static pthread_mutex_t display_lock = PTHREAD_MUTEX_INITIALIZER;
static EGLDisplay display = EGL_NO_DISPLAY;
static EGLConfig config;
static int display_users;

/* Test hook (tests/test_render.c declares it): the GL version asked for,
 * so a test can ask for one no implementation has and check the error
 * path honestly. 0 means the normal 3.3. Not part of any header on
 * purpose. */
int anet_glctx_egl_test_major = 0;

static const char *egl_error_name(EGLint code)
{
    switch (code) {
    case EGL_SUCCESS:
        return "EGL_SUCCESS";
    case EGL_NOT_INITIALIZED:
        return "EGL_NOT_INITIALIZED";
    case EGL_BAD_ACCESS:
        return "EGL_BAD_ACCESS";
    case EGL_BAD_ALLOC:
        return "EGL_BAD_ALLOC";
    case EGL_BAD_ATTRIBUTE:
        return "EGL_BAD_ATTRIBUTE";
    case EGL_BAD_CONFIG:
        return "EGL_BAD_CONFIG";
    case EGL_BAD_CONTEXT:
        return "EGL_BAD_CONTEXT";
    case EGL_BAD_CURRENT_SURFACE:
        return "EGL_BAD_CURRENT_SURFACE";
    case EGL_BAD_DISPLAY:
        return "EGL_BAD_DISPLAY";
    case EGL_BAD_MATCH:
        return "EGL_BAD_MATCH";
    case EGL_BAD_NATIVE_PIXMAP:
        return "EGL_BAD_NATIVE_PIXMAP";
    case EGL_BAD_NATIVE_WINDOW:
        return "EGL_BAD_NATIVE_WINDOW";
    case EGL_BAD_PARAMETER:
        return "EGL_BAD_PARAMETER";
    case EGL_BAD_SURFACE:
        return "EGL_BAD_SURFACE";
    case EGL_CONTEXT_LOST:
        return "EGL_CONTEXT_LOST";
    default:
        return "unknown EGL error";
    }
}

/* Records an ANET_EIO "no GL context (EGL): <what> (<EGL error>)" with the
 * error eglGetError reports now (which also clears it). */
static int egl_fail(anet_error *err, const char *what)
{
    EGLint code = eglGetError();
    return anet_error_set(err, ANET_EIO, "no GL context (EGL): %s (%s, 0x%04x)", what,
                          egl_error_name(code), (unsigned)code);
}

/* Whether the space-separated extension list has name as a whole word. */
static int has_extension(const char *list, const char *name)
{
    size_t n = strlen(name);
    for (const char *p = list; p != NULL && *p != '\0';) {
        const char *end = strchr(p, ' ');
        size_t len = end != NULL ? (size_t)(end - p) : strlen(p);
        if (len == n && strncmp(p, name, n) == 0)
            return 1;
        p = end != NULL ? end + 1 : NULL;
    }
    return 0;
}

/* Gets the surfaceless display, initialises it and picks a config. Called
 * with display_lock held and no display yet. */
static int open_display(anet_error *err)
{
    /* Client extensions (on EGL_NO_DISPLAY) say which platforms the EGL
     * library knows; NULL means it predates client extensions, so it has no
     * platform displays at all. */
    const char *client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    if (client == NULL)
        return egl_fail(err, "the EGL library has no client extensions, so no surfaceless "
                             "platform");
    if (!has_extension(client, "EGL_MESA_platform_surfaceless"))
        return anet_error_set(err, ANET_EIO,
                              "no GL context (EGL): the EGL library has no surfaceless platform "
                              "(EGL_MESA_platform_surfaceless missing; is libegl-mesa0 "
                              "installed?)");

    /* The EXT entry point when listed (Mesa always lists it), else the EGL
     * 1.5 core one; both through eglGetProcAddress so that linking does not
     * need a 1.5 libEGL. They differ in the attribute list's type (EGLint,
     * EGLAttrib), so each is called through its own pointer type. */
    EGLDisplay dpy = EGL_NO_DISPLAY;
    const char *get_name = has_extension(client, "EGL_EXT_platform_base")
                               ? "eglGetPlatformDisplayEXT"
                               : "eglGetPlatformDisplay";
    anet_gl_proc get = (anet_gl_proc)eglGetProcAddress(get_name);
    if (get == NULL)
        return anet_error_set(err, ANET_EIO, "no GL context (EGL): the EGL library has no %s",
                              get_name);
    if (strcmp(get_name, "eglGetPlatformDisplayEXT") == 0)
        dpy = ((PFNEGLGETPLATFORMDISPLAYEXTPROC)get)(EGL_PLATFORM_SURFACELESS_MESA,
                                                     EGL_DEFAULT_DISPLAY, NULL);
    else
        dpy = ((PFNEGLGETPLATFORMDISPLAYPROC)get)(EGL_PLATFORM_SURFACELESS_MESA,
                                                  EGL_DEFAULT_DISPLAY, NULL);
    if (dpy == EGL_NO_DISPLAY)
        return egl_fail(err, "eglGetPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA) gave no "
                             "display");

    EGLint major = 0, minor = 0;
    if (!eglInitialize(dpy, &major, &minor)) {
        /* Mesa tries a GPU first, then llvmpipe; it only fails when neither
         * starts, most often because GALLIUM_DRIVER names one that cannot. */
        const char *drv = getenv("GALLIUM_DRIVER");
        char what[256];
        if (drv != NULL && drv[0] != '\0')
            snprintf(what, sizeof what,
                     "eglInitialize of the surfaceless display failed (GALLIUM_DRIVER=%s: no "
                     "such driver can start; unset it)",
                     drv);
        else
            snprintf(what, sizeof what,
                     "eglInitialize of the surfaceless display failed (no Mesa driver starts; "
                     "LIBGL_ALWAYS_SOFTWARE=1 skips the GPU)");
        return egl_fail(err, what);
    }

    /* From here on a failure must terminate the display again. */
    const char *what = NULL;
    int code_known = 0; /* 1: what needs no EGL error code appended */
    const char *ext = eglQueryString(dpy, EGL_EXTENSIONS);
    if (ext == NULL)
        what = "eglQueryString(EGL_EXTENSIONS) failed";
    else if (!has_extension(ext, "EGL_KHR_surfaceless_context")) {
        what = "the display lacks EGL_KHR_surfaceless_context (a context without a surface)";
        code_known = 1;
    } else if ((major < 1 || (major == 1 && minor < 5)) &&
               !has_extension(ext, "EGL_KHR_create_context")) {
        /* The version and profile attributes of eglCreateContext come from
         * EGL 1.5 or this extension. */
        what = "the display has neither EGL 1.5 nor EGL_KHR_create_context (no way to ask for "
               "a core profile)";
        code_known = 1;
    } else {
        const char *apis = eglQueryString(dpy, EGL_CLIENT_APIS);
        if (apis == NULL || !has_extension(apis, "OpenGL")) {
            what = "the display offers no desktop OpenGL API (EGL_CLIENT_APIS lacks OpenGL)";
            code_known = 1;
        }
    }
    if (what == NULL) {
        /* Any config that can make desktop GL contexts: the renderer never
         * draws into a surface, so colour depth and surface type do not
         * matter (EGL_SURFACE_TYPE 0 matches every config; the default,
         * EGL_WINDOW_BIT, would match none on this platform). */
        static const EGLint attribs[] = {EGL_RENDERABLE_TYPE,
                                         EGL_OPENGL_BIT,
                                         EGL_SURFACE_TYPE,
                                         0,
                                         EGL_RED_SIZE,
                                         8,
                                         EGL_GREEN_SIZE,
                                         8,
                                         EGL_BLUE_SIZE,
                                         8,
                                         EGL_NONE};
        EGLint n = 0;
        if (!eglChooseConfig(dpy, attribs, &config, 1, &n))
            what = "eglChooseConfig failed";
        else if (n < 1) {
            what = "no EGL config supports desktop OpenGL (EGL_OPENGL_BIT, RGB8)";
            code_known = 1;
        }
    }
    if (what != NULL) {
        int rc = code_known ? anet_error_set(err, ANET_EIO, "no GL context (EGL): %s", what)
                            : egl_fail(err, what);
        eglTerminate(dpy);
        return rc;
    }
    display = dpy;
    return ANET_OK;
}

/* Drops one user of the display, terminating it with the last. Called with
 * display_lock held. */
static void release_display(void)
{
    if (--display_users == 0) {
        eglTerminate(display);
        display = EGL_NO_DISPLAY;
        /* Frees this thread's EGL state too; the next context starts anew. */
        eglReleaseThread();
    }
}

static void egl_destroy(anet_glctx *c)
{
    if (c == NULL)
        return;
    pthread_mutex_lock(&display_lock);
    /* The API is per thread: bind it so the current-context query and the
     * release below are about OpenGL contexts, not GLES ones. */
    eglBindAPI(EGL_OPENGL_API);
    /* A context is only freed once no thread has it current; release it here
     * so destroying really frees it (and nothing dangles for the next). */
    if (eglGetCurrentContext() == c->ctx)
        eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    eglDestroyContext(display, c->ctx);
    release_display();
    pthread_mutex_unlock(&display_lock);
    free(c);
}

static int egl_make_current(anet_glctx *c, anet_error *err)
{
    if (!eglBindAPI(EGL_OPENGL_API))
        return egl_fail(err, "eglBindAPI(EGL_OPENGL_API) failed");
    /* Mesa's eglMakeCurrent does nothing when EGL already has ctx current,
     * but OSMesa (or anything else built on Mesa's libglapi) may have made
     * its own context current since, behind EGL's back: GL calls would then
     * go to that context. Releasing first forces a real bind. */
    if (eglGetCurrentContext() == c->ctx)
        eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    if (!eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, c->ctx))
        return egl_fail(err, "eglMakeCurrent with EGL_NO_SURFACE failed");
    return ANET_OK;
}

static anet_glctx *egl_create(int width, int height, anet_error *err)
{
    /* The size is not used (no default framebuffer), but checked like the
     * other backend does, so both refuse the same requests. */
    if (width < 1 || height < 1) {
        anet_error_set(err, ANET_EINPUT, "GL context size %d x %d: must be at least 1 x 1", width,
                       height);
        return NULL;
    }
    anet_glctx *c = calloc(1, sizeof *c);
    if (c == NULL) {
        anet_error_set(err, ANET_ENOMEM, "no memory for a GL context");
        return NULL;
    }

    pthread_mutex_lock(&display_lock);
    if (display_users == 0 && open_display(err) != ANET_OK) {
        pthread_mutex_unlock(&display_lock);
        free(c);
        return NULL;
    }
    display_users++;

    /* eglCreateContext makes a context of the API bound on this thread;
     * the default is GLES. */
    if (!eglBindAPI(EGL_OPENGL_API)) {
        egl_fail(err, "eglBindAPI(EGL_OPENGL_API) failed (no desktop OpenGL in this EGL)");
        goto fail;
    }
    const int major = anet_glctx_egl_test_major > 0 ? anet_glctx_egl_test_major : 3;
    const EGLint attribs[] = {EGL_CONTEXT_MAJOR_VERSION,
                              major,
                              EGL_CONTEXT_MINOR_VERSION,
                              3,
                              EGL_CONTEXT_OPENGL_PROFILE_MASK,
                              EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                              EGL_NONE};
    c->ctx = eglCreateContext(display, config, EGL_NO_CONTEXT, attribs);
    if (c->ctx == EGL_NO_CONTEXT) {
        char what[128];
        snprintf(what, sizeof what, "eglCreateContext gave no OpenGL %d.3 core-profile context",
                 major);
        egl_fail(err, what);
        goto fail;
    }
    pthread_mutex_unlock(&display_lock);
    if (egl_make_current(c, err) != ANET_OK) {
        egl_destroy(c);
        return NULL;
    }
    return c;

fail:
    release_display();
    pthread_mutex_unlock(&display_lock);
    free(c);
    return NULL;
}

static anet_gl_proc egl_get_proc_address(anet_glctx *c, const char *name)
{
    (void)c; /* EGL's GL entry points dispatch to whichever context is current */
    return (anet_gl_proc)eglGetProcAddress(name);
}

const anet_gl_backend anet_gl_backend_egl = {
    .name = "egl",
    .create = egl_create,
    .destroy = egl_destroy,
    .make_current = egl_make_current,
    .get_proc_address = egl_get_proc_address,
};
