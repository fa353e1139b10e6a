/* libFuzzer target: the PNG reader behind `anet compare`. Any input must
 * give an image or an error, never a crash, a leak or undefined behaviour. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>

#include "io/png.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static char path[64];
    if (path[0] == '\0')
        snprintf(path, sizeof path, "/tmp/anet-fuzz-png-%ld.png", (long)getpid());
    FILE *f = fopen(path, "wb");
    if (f == NULL)
        return 0;
    fwrite(data, 1, size, f);
    fclose(f);
    anet_png_image img;
    anet_error err;
    anet_error_reset(&err);
    if (anet_png_read(path, &img, &err) == ANET_OK)
        anet_png_image_free(&img);
    return 0;
}
