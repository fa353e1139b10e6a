#include <errno.h>
#include <stdio.h>
#include <string.h>

#include <gsl/gsl_errno.h>

#include "cli/cli.h"

/* The commands, in the order the help lists them. */
static const struct {
    const char *name;
    int (*fn)(int argc, char **argv);
} commands[] = {
    {"run", anet_cmd_run},         {"info", anet_cmd_info},         {"bench", anet_cmd_bench},
    {"compare", anet_cmd_compare}, {"accuracy", anet_cmd_accuracy}, {"limits", anet_cmd_limits},
    {"sweep", anet_cmd_sweep},     {"figure", anet_cmd_figure},     {"render", anet_cmd_render}};
#define N_COMMANDS ((int)(sizeof commands / sizeof *commands))

/* "run, info, ..., help": every command's name. */
static const char *command_list(void)
{
    static char list[256];
    size_t k = 0;
    for (int i = 0; i < N_COMMANDS; i++)
        k += (size_t)snprintf(list + k, sizeof list - k, "%s, ", commands[i].name);
    snprintf(list + k, sizeof list - k, "help");
    return list;
}

/* The command's exit code, or io if what it printed could not all be
 * written (a full disk, /dev/full, a closed pipe): lost output is an error
 * (4, an I/O failure; anet compare's code for every error is 2). */
static int written(int rc, int io)
{
    if (fflush(stdout) == 0 && !ferror(stdout))
        return rc;
    fprintf(stderr, "anet: cannot write the standard output: %s\n", strerror(errno));
    return rc != 0 ? rc : io;
}

static int run(int argc, char **argv);

int main(int argc, char **argv)
{
    const int rc = run(argc, argv);
    return written(rc, argc > 1 && strcmp(argv[1], "compare") == 0 ? 2 : 4);
}

static int run(int argc, char **argv)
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
        anet_cli_gl_backends(stdout);
        return 0;
    }
    if (strcmp(cmd, "--help") == 0 || strcmp(cmd, "-h") == 0) {
        anet_cli_help(NULL, stdout);
        return 0;
    }
    if (strcmp(cmd, "help") == 0) {
        if (anet_cli_help(argc > 2 ? argv[2] : NULL, stdout) != 0) {
            fprintf(stderr, "anet: no help on '%s' (commands: %s; topics: scene)\n", argv[2],
                    command_list());
            return 2;
        }
        return 0;
    }
    for (int i = 2; i < argc; i++)
        if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0)
            return anet_cli_help(cmd, stdout) ? 2 : 0;
    for (int i = 0; i < N_COMMANDS; i++)
        if (strcmp(cmd, commands[i].name) == 0)
            return commands[i].fn(argc, argv);
    fprintf(stderr, "anet: unknown command '%s' (commands: %s)\n", cmd, command_list());
    return 2;
}
