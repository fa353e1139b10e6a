#include "render/glctx.h"

#include <string.h>

/* Known backends, the default first. */
static const anet_gl_backend *const backends[] = {
    &anet_gl_backend_osmesa,
    &anet_gl_backend_egl,
};
#define N_BACKENDS ((int)(sizeof backends / sizeof backends[0]))

const anet_gl_backend *anet_gl_backend_lookup(const char *name)
{
    if (name == NULL || name[0] == '\0')
        return backends[0];
    for (int i = 0; i < N_BACKENDS; i++)
        if (strcmp(backends[i]->name, name) == 0)
            return backends[i];
    return NULL;
}

const anet_gl_backend *anet_gl_backend_at(int i)
{
    if (i < 0 || i >= N_BACKENDS)
        return NULL;
    return backends[i];
}
