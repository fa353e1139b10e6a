#include <stdio.h>
#include <string.h>

#include <gsl/gsl_errno.h>

#include "cli/cli.h"

int main(int argc, char **argv)
{
    /* library code reports through status codes; GSL must not abort */
    gsl_set_error_handler_off();
    if (argc < 2) {
        anet_cli_help(NULL, stderr);
        return 2;
    }
    const char *cmd = argv[1];
    if (strcmp(cmd, "--version") == 0 || strcmp(cmd, "version") == 0) {
        printf("anet %s\n", ANET_VERSION);
        return 0;
    }
    if (strcmp(cmd, "--help") == 0 || strcmp(cmd, "-h") == 0) {
        anet_cli_help(NULL, stdout);
        return 0;
    }
    if (strcmp(cmd, "help") == 0) {
        if (anet_cli_help(argc > 2 ? argv[2] : NULL, stdout) != 0) {
            fprintf(stderr,
                    "anet: no help on '%s' (commands: run, info, bench, compare, accuracy, limits, "
                    "help; "
                    "topics: scene)\n",
                    argv[2]);
            return 2;
        }
        return 0;
    }
    for (int i = 2; i < argc; i++)
        if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0)
            return anet_cli_help(cmd, stdout) ? 2 : 0;
    if (strcmp(cmd, "run") == 0)
        return anet_cmd_run(argc, argv);
    if (strcmp(cmd, "info") == 0)
        return anet_cmd_info(argc, argv);
    if (strcmp(cmd, "bench") == 0)
        return anet_cmd_bench(argc, argv);
    if (strcmp(cmd, "compare") == 0)
        return anet_cmd_compare(argc, argv);
    if (strcmp(cmd, "accuracy") == 0)
        return anet_cmd_accuracy(argc, argv);
    if (strcmp(cmd, "limits") == 0)
        return anet_cmd_limits(argc, argv);
    fprintf(stderr,
            "anet: unknown command '%s' (commands: run, info, bench, compare, accuracy, limits, "
            "help)\n",
            cmd);
    return 2;
}
