#include "io/csv.h"

#include "io/ckpt.h"

#include <errno.h>
#include <fcntl.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

struct anet_csv {
    int fd;
    char path[1100];
    char *line;
    size_t cap;
    off_t size;        /* bytes of whole rows written */
    unsigned long crc; /* their CRC-32 (anet_csv_cursor) */
};

/* Writes n bytes at the end of c's file, all or nothing: on a short write
 * (a full disk, a file size limit) the file is cut back to its last whole
 * row. ANET_OK or ANET_EIO. */
static int append(anet_csv *c, const char *buf, size_t n, anet_error *err)
{
    size_t done = 0;
    while (done < n) {
        ssize_t w = write(c->fd, buf + done, n - done);
        if (w < 0 && errno == EINTR)
            continue;
        if (w <= 0) {
            int e = w < 0 ? errno : ENOSPC;
            if (ftruncate(c->fd, c->size) == 0)
                lseek(c->fd, c->size, SEEK_SET);
            return anet_error_set(err, ANET_EIO,
                                  "%s: cannot write: %s (the file ends on its last whole row)",
                                  c->path, strerror(e));
        }
        done += (size_t)w;
    }
    c->size += (off_t)n;
    c->crc = anet_crc32(c->crc, buf, n);
    return ANET_OK;
}

/* A CSV of nothing yet but its path; NULL with err set. */
static anet_csv *csv_new(const char *path, anet_error *err)
{
    if (strlen(path) >= sizeof((anet_csv *)0)->path) {
        anet_error_set(err, ANET_EINPUT, "%.60s...: path too long", path);
        return NULL;
    }
    anet_csv *c = calloc(1, sizeof *c);
    if (c == NULL) {
        anet_error_set(err, ANET_ENOMEM, "%s: out of memory", path);
        return NULL;
    }
    snprintf(c->path, sizeof c->path, "%s", path);
    return c;
}

anet_csv *anet_csv_open(const char *path, const char *header, anet_error *err)
{
    anet_csv *c = csv_new(path, err);
    if (c == NULL)
        return NULL;
    c->fd = open(path, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (c->fd < 0) {
        anet_error_set(err, ANET_EIO, "%s: cannot create: %s", path, strerror(errno));
        free(c);
        return NULL;
    }
    size_t n = header != NULL ? strlen(header) : 0;
    char *line = malloc(n + 1);
    if (line == NULL || (header != NULL && (memcpy(line, header, n), line[n] = '\n',
                                            append(c, line, n + 1, err)) != ANET_OK)) {
        if (line == NULL)
            anet_error_set(err, ANET_ENOMEM, "%s: out of memory", path);
        free(line);
        close(c->fd);
        free(c);
        return NULL;
    }
    c->line = line;
    c->cap = n + 1;
    return c;
}

anet_csv *anet_csv_resume(const char *path, const anet_csv_cursor *at, anet_error *err)
{
    anet_csv *c = csv_new(path, err);
    if (c == NULL)
        return NULL;
    c->fd = open(path, O_RDWR | O_CLOEXEC);
    struct stat st;
    if (c->fd < 0 || fstat(c->fd, &st) != 0) {
        anet_error_set(err, ANET_EIO, "%s: cannot reopen to resume: %s", path, strerror(errno));
        goto fail;
    }
    if (st.st_size < at->size) {
        anet_error_set(err, ANET_EINPUT,
                       "%s: %lld bytes, shorter than the %lld the checkpoint wrote: it was "
                       "changed since, so the run cannot resume",
                       path, (long long)st.st_size, (long long)at->size);
        goto fail;
    }
    /* the rows the checkpoint counted must be those the run wrote */
    char buf[65536];
    unsigned long crc = 0;
    for (off_t done = 0; done < at->size;) {
        size_t want = at->size - done < (off_t)sizeof buf ? (size_t)(at->size - done) : sizeof buf;
        ssize_t r = pread(c->fd, buf, want, done);
        if (r < 0 && errno == EINTR)
            continue;
        if (r <= 0) {
            anet_error_set(err, ANET_EIO, "%s: cannot read: %s", path,
                           r < 0 ? strerror(errno) : "unexpected end");
            goto fail;
        }
        crc = anet_crc32(crc, buf, (size_t)r);
        done += r;
    }
    if (crc != at->crc) {
        anet_error_set(err, ANET_EINPUT,
                       "%s: its first %lld bytes are not those the run wrote by its checkpoint "
                       "(CRC-32 %08lx, expected %08lx): it was changed since, so the run "
                       "cannot resume",
                       path, (long long)at->size, crc, at->crc);
        goto fail;
    }
    /* what came after the checkpoint is written again */
    if (ftruncate(c->fd, at->size) != 0 || lseek(c->fd, at->size, SEEK_SET) != at->size) {
        anet_error_set(err, ANET_EIO, "%s: cannot cut back to the checkpoint: %s", path,
                       strerror(errno));
        goto fail;
    }
    c->size = at->size;
    c->crc = at->crc;
    return c;
fail:
    if (c->fd >= 0)
        close(c->fd);
    free(c);
    return NULL;
}

int anet_csv_text(anet_csv *c, const char *text, size_t n, anet_error *err)
{
    return append(c, text, n, err);
}

int anet_csv_sync(anet_csv *c, anet_csv_cursor *at, anet_error *err)
{
    if (fsync(c->fd) != 0 && errno != EINVAL && errno != EROFS)
        return anet_error_set(err, ANET_EIO, "%s: cannot write: %s", c->path, strerror(errno));
    at->size = c->size;
    at->crc = c->crc;
    return ANET_OK;
}

int anet_csv_row(anet_csv *c, anet_error *err, const char *fmt, ...)
{
    for (;;) {
        va_list ap;
        va_start(ap, fmt);
        int n = c->cap ? vsnprintf(c->line, c->cap, fmt, ap) : 0;
        va_end(ap);
        if (n < 0)
            return anet_error_set(err, ANET_EIO, "%s: cannot format a row", c->path);
        if (c->cap > 0 && (size_t)n + 1 < c->cap) {
            c->line[n] = '\n';
            return append(c, c->line, (size_t)n + 1, err);
        }
        size_t cap = c->cap ? 2 * c->cap : 256;
        while (cap < (size_t)n + 2)
            cap *= 2;
        char *line = realloc(c->line, cap);
        if (line == NULL)
            return anet_error_set(err, ANET_ENOMEM, "%s: out of memory", c->path);
        c->line = line;
        c->cap = cap;
    }
}

int anet_csv_close(anet_csv *c, anet_error *err)
{
    if (c == NULL)
        return ANET_OK;
    int rc = ANET_OK;
    /* on the disk before the run says it is done (a crash of the machine
     * keeps the rows) */
    if (fsync(c->fd) != 0 && errno != EINVAL && errno != EROFS)
        rc = anet_error_set(err, ANET_EIO, "%s: cannot write: %s", c->path, strerror(errno));
    if (close(c->fd) != 0 && rc == ANET_OK)
        rc = anet_error_set(err, ANET_EIO, "%s: cannot write: %s", c->path, strerror(errno));
    free(c->line);
    free(c);
    return rc;
}

/* Syncs the folder holding path, so a rename into it survives a crash of
 * the machine (best effort: a folder that cannot be opened is left). */
static void sync_folder(const char *path)
{
    char dir[1100];
    snprintf(dir, sizeof dir, "%s", path);
    char *slash = strrchr(dir, '/');
    if (slash == NULL)
        snprintf(dir, sizeof dir, ".");
    else if (slash == dir)
        dir[1] = '\0';
    else
        *slash = '\0';
    int fd = open(dir, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd >= 0) {
        fsync(fd);
        close(fd);
    }
}

int anet_atomic_open(anet_atomic *a, const char *path, anet_error *err)
{
    memset(a, 0, sizeof *a);
    if (strlen(path) >= sizeof a->path)
        return anet_error_set(err, ANET_EINPUT, "%.60s...: path too long (at most %zu bytes)", path,
                              sizeof a->path - 1);
    snprintf(a->path, sizeof a->path, "%s", path);
    snprintf(a->tmp, sizeof a->tmp, "%s.tmp-%ld", path, (long)getpid());
    a->f = fopen(a->tmp, "w");
    if (a->f == NULL)
        return anet_error_set(err, ANET_EIO, "%s: cannot create: %s", path, strerror(errno));
    return ANET_OK;
}

int anet_atomic_commit(anet_atomic *a, anet_error *err)
{
    if (a->f == NULL)
        return anet_error_set(err, ANET_EIO, "%s: not open", a->path);
    int bad = ferror(a->f);
    bad |= fflush(a->f) != 0;
    /* on the disk before it takes the path's name */
    bad |= fsync(fileno(a->f)) != 0 && errno != EINVAL && errno != EROFS;
    bad |= fclose(a->f) != 0;
    a->f = NULL;
    if (bad) {
        int e = errno;
        remove(a->tmp);
        return anet_error_set(err, ANET_EIO, "%s: cannot write: %s", a->path, strerror(e));
    }
    if (rename(a->tmp, a->path) != 0) {
        int e = errno;
        remove(a->tmp);
        return anet_error_set(err, ANET_EIO, "%s: cannot rename into place: %s", a->path,
                              strerror(e));
    }
    sync_folder(a->path);
    return ANET_OK;
}

void anet_atomic_abort(anet_atomic *a)
{
    if (a->f != NULL) {
        fclose(a->f);
        a->f = NULL;
        remove(a->tmp);
    }
}

int anet_mkdirs(const char *path, anet_error *err)
{
    char buf[1100];
    snprintf(buf, sizeof buf, "%s", path);
    for (char *p = buf + 1;; p++) {
        if (*p == '/' || *p == '\0') {
            char c = *p;
            *p = '\0';
            if (mkdir(buf, 0777) != 0 && errno != EEXIST)
                return anet_error_set(err, ANET_EIO, "%s: cannot create directory: %s", buf,
                                      strerror(errno));
            *p = c;
            if (c == '\0')
                break;
        }
    }
    struct stat st;
    if (stat(path, &st) != 0 || !S_ISDIR(st.st_mode))
        return anet_error_set(err, ANET_EIO, "%s: not a directory", path);
    return ANET_OK;
}

void anet_csv_field(FILE *f, const char *v)
{
    if (strpbrk(v, ",\" \t") == NULL) {
        fputs(v, f);
        return;
    }
    fputc('"', f);
    for (; *v != '\0'; v++) {
        if (*v == '"')
            fputc('"', f);
        fputc(*v, f);
    }
    fputc('"', f);
}
