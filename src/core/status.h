/* Status codes shared by every module, and the process exit code each maps to.
 *
 * One X-macro list generates the enum, the messages and the exit codes:
 *   exit 0 success, 1 comparison found a difference, 2 bad input,
 *   3 numerical failure, 4 system or I/O failure.
 */
#ifndef ANET_STATUS_H
#define ANET_STATUS_H

#define ANET_STATUS_LIST(X)                                                                        \
    X(ANET_OK, 0, "success")                                                                       \
    X(ANET_EDIFF, 1, "images differ")                                                              \
    X(ANET_EINPUT, 2, "bad input")                                                                 \
    X(ANET_EUSAGE, 2, "bad command line")                                                          \
    X(ANET_ENUMERIC, 3, "numerical failure")                                                       \
    X(ANET_ENOMEM, 4, "out of memory")                                                             \
    X(ANET_EIO, 4, "input/output failure")                                                         \
    X(ANET_EINTR, 130, "interrupted")

typedef enum {
#define ANET_X_ENUM(name, code, msg) name,
    ANET_STATUS_LIST(ANET_X_ENUM)
#undef ANET_X_ENUM
        ANET_STATUS_COUNT
} anet_status;

/* The message of a status code ("unknown status" for values outside the list). */
const char *anet_status_message(int status);

/* The process exit code (0-4) a status code maps to. */
int anet_status_exit_code(int status);

#endif
