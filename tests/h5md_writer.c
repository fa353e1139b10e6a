/* A trajectory writer for tests/h5md_check.py: the made-up network of
 * h5md_net.h through src/io/h5md.
 *
 *   h5md_writer create PATH FRAMES DELAY_MS [STRESS]
 *       frames 0 .. FRAMES-1 (variant 0), DELAY_MS after each append
 *   h5md_writer resume PATH KEEP TOTAL [STRESS]
 *       keeps KEEP frames, appends frames KEEP .. TOTAL-1 (variant 1)
 *
 * After each append it prints "appended N" (N frames in the file) and
 * flushes stdout, so a reader or a kill can follow it; "closed" at the end.
 * STRESS: 1 (default) or 0. Exit 0, or 2 with the error on stderr.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "core/error.h"
#include "h5md_net.h"
#include "io/h5md.h"

static void pause_ms(long ms)
{
    struct timespec t = {ms / 1000, (ms % 1000) * 1000000L};
    while (ms > 0 && nanosleep(&t, &t) != 0)
        ;
}

int main(int argc, char **argv)
{
    if (argc < 5 || (strcmp(argv[1], "create") != 0 && strcmp(argv[1], "resume") != 0)) {
        fprintf(stderr, "usage: h5md_writer create PATH FRAMES DELAY_MS [STRESS]\n"
                        "       h5md_writer resume PATH KEEP TOTAL [STRESS]\n");
        return 2;
    }
    int resume = strcmp(argv[1], "resume") == 0;
    long a = atol(argv[3]), b = atol(argv[4]);
    anet_h5md_desc d = net_desc(argc > 5 ? atoi(argv[5]) : 1);
    anet_error err;
    anet_error_reset(&err);
    anet_h5md *h =
        resume ? anet_h5md_resume(argv[2], &d, a, &err) : anet_h5md_create(argv[2], &d, &err);
    if (h == NULL) {
        fprintf(stderr, "h5md_writer: %s\n", err.text);
        return 2;
    }
    long from = resume ? a : 0, to = resume ? b : a, delay = resume ? 0 : b;
    for (long k = from; k < to; k++) {
        net_arrays arr;
        anet_h5md_frame f = net_frame((int)k, resume, &arr);
        if (anet_h5md_append(h, &f, &err) != ANET_OK) {
            fprintf(stderr, "h5md_writer: %s\n", err.text);
            anet_h5md_close(h, NULL);
            return 2;
        }
        printf("appended %lld\n", (long long)anet_h5md_frames(h));
        fflush(stdout);
        pause_ms(delay);
    }
    if (anet_h5md_close(h, &err) != ANET_OK) {
        fprintf(stderr, "h5md_writer: %s\n", err.text);
        return 2;
    }
    printf("closed\n");
    return 0;
}
