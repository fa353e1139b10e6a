#include "render/glctx.h"

#include <stdio.h>
#include <string.h>

/* This build's backends, the default first. OSMesa is in it when CMake found
 * it (ANET_OSMESA, CMakeLists.txt); EGL always is. */
static const anet_gl_backend *const backends[] = {
#ifdef ANET_HAVE_OSMESA
    &anet_gl_backend_osmesa,
#endif
    &anet_gl_backend_egl,
};
#define N_BACKENDS ((int)(sizeof backends / sizeof backends[0]))

const char *anet_gl_osmesa_absent(void)
{
#ifdef ANET_HAVE_OSMESA
    return NULL;
#elif defined(ANET_OSMESA_ABSENT)
    return ANET_OSMESA_ABSENT;
#else
    return "it was built without OSMesa";
#endif
}

const anet_gl_backend *anet_gl_backend_lookup(const char *name)
{
    if (name == NULL || name[0] == '\0')
        return backends[0];
    for (int i = 0; i < N_BACKENDS; i++)
        if (strcmp(backends[i]->name, name) == 0)
            return backends[i];
    return NULL;
}

const anet_gl_backend *anet_gl_backend_find(const char *name, const char *who, int status,
                                            anet_error *err)
{
    const anet_gl_backend *b = anet_gl_backend_lookup(name);
    if (b != NULL)
        return b;
    const char *absent = anet_gl_osmesa_absent();
    if (absent != NULL && strcmp(name, "osmesa") == 0) {
        anet_error_set(err, status,
                       "%s: GL backend 'osmesa': this build of anet has no OSMesa (%s); use "
                       "egl, this build's default, which draws the same pixels, or build anet "
                       "with -DANET_OSMESA=ON where Mesa still ships OSMesa (before Mesa 25.1; "
                       "Debian 12: libosmesa6-dev)",
                       who, absent);
        return NULL;
    }
    char names[128];
    anet_error_set(err, status, "%s: unknown GL backend '%s' (known: %s)", who, name,
                   anet_gl_backend_names(names, sizeof names));
    return NULL;
}

const anet_gl_backend *anet_gl_backend_at(int i)
{
    if (i < 0 || i >= N_BACKENDS)
        return NULL;
    return backends[i];
}

char *anet_gl_backend_names(char *buf, size_t size)
{
    size_t n = 0;
    buf[0] = '\0';
    for (int i = 0; i < N_BACKENDS && n < size; i++) {
        int k = snprintf(buf + n, size - n, "%s%s", i > 0 ? ", " : "", backends[i]->name);
        if (k < 0)
            break;
        n += (size_t)k;
    }
    return buf;
}
