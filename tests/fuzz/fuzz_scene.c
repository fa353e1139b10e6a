/* libFuzzer target: the scene parser with --set overrides. The input is a
 * scene file's text, then optionally a NUL byte and --set items, one per
 * line (at most 8). Any input must give a scene or an error, never a crash,
 * a leak or undefined behaviour (ASan and UBSan are on); a scene that loads
 * must write out and load again. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "scene/scene.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char *buf = malloc(size + 1);
    if (buf == NULL)
        return 0;
    memcpy(buf, data, size);
    buf[size] = '\0';
    size_t text_len = strlen(buf); /* up to the first NUL */
    const char *sets[8];
    int n = 0;
    for (char *p = text_len < size ? buf + text_len + 1 : NULL; p != NULL && n < 8;) {
        char *nl = strchr(p, '\n');
        if (nl != NULL)
            *nl = '\0';
        sets[n++] = p;
        p = nl != NULL ? nl + 1 : NULL;
    }
    anet_error err;
    anet_error_reset(&err);
    anet_scene *s = anet_scene_load_text("fuzz.scene", buf, text_len, sets, n, &err);
    if (s != NULL) {
        char *out = NULL;
        size_t len = 0;
        FILE *f = open_memstream(&out, &len);
        if (f != NULL && anet_scene_write(s, f) == ANET_OK) {
            fclose(f);
            anet_scene *again = anet_scene_load_text("written.scene", out, len, NULL, 0, &err);
            if (again == NULL) {
                fprintf(stderr, "a scene that loads wrote one that does not: %s\n", err.text);
                abort();
            }
            anet_scene_free(again);
        } else if (f != NULL) {
            fclose(f);
        }
        free(out);
        anet_scene_free(s);
    }
    free(buf);
    return 0;
}
