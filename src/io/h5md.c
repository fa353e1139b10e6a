#include "io/h5md.h"

#include <errno.h>
#include <fcntl.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <hdf5.h>

/* The time-dependent datasets, in the order an append writes them:
 * position/step last, so a reader counting its rows sees whole frames. */
enum {
    TD_POS,
    TD_SIGMA,
    TD_STRESS,
    TD_ON,
    TD_FORCE,
    TD_RG,
    TD_ENERGY,
    TD_NON,
    TD_TIME,
    TD_STEP,
    TD_COUNT
};

static const struct {
    const char *element; /* the H5MD element (a group) */
    const char *name;    /* the dataset in it */
} td_names[TD_COUNT] = {
    [TD_POS] = {"/particles/all/position", "value"},
    [TD_SIGMA] = {"/particles/all/sigma_mean", "value"},
    [TD_STRESS] = {"/particles/all/stress", "value"},
    [TD_ON] = {"/observables/active_links_on", "value"},
    [TD_FORCE] = {"/observables/force", "value"},
    [TD_RG] = {"/observables/rg", "value"},
    [TD_ENERGY] = {"/observables/energy", "value"},
    [TD_NON] = {"/observables/n_on", "value"},
    [TD_TIME] = {"/particles/all/position", "time"},
    [TD_STEP] = {"/particles/all/position", "step"},
};

/* Rows of step, time and the scalar observables per chunk (the per-node
 * and per-link data take one frame per chunk). */
#define SCALAR_CHUNK 256
/* Bytes read at a time when a resume copies frames into a rebuilt file. */
#define COPY_BYTES (4u << 20)

struct anet_h5md {
    hid_t file;
    hid_t ds[TD_COUNT]; /* H5I_INVALID_HID for datasets this layout has not */
    int rank[TD_COUNT];
    hsize_t dims[TD_COUNT][3]; /* frames, then the shape of one row */
    int n_nodes, n_active, stress;
    int64_t frames, last_step;
    double *row; /* 3 n_nodes: a frame's positions or stress interleaved */
    /* a reader's (anet_h5md_open_read): the frame read; NULL for a writer */
    double *x, *y;
    unsigned char *on;
    char path[1100];
};

/* Where HDF5 calls are made, for messages: the file, its path, the report. */
typedef struct {
    hid_t file;
    const char *path;
    anet_error *err;
} ctx;

/* ---- messages ---------------------------------------------------------- */

/* H5Ewalk2 callback: the innermost entry's text into data (256 bytes),
 * only the system's message of a failed open ("unable to open file: name
 * = ..., errno = 2, error message = 'No such file or directory', ..."). */
static herr_t first_reason(unsigned n, const H5E_error2_t *e, void *data)
{
    if (n != 0 || e->desc == NULL)
        return 0;
    const char *sys = strstr(e->desc, "error message = '");
    if (sys != NULL) {
        sys += strlen("error message = '");
        const char *end = strchr(sys, '\'');
        snprintf(data, 256, "%.*s", (int)(end != NULL ? end - sys : 200), sys);
    } else {
        snprintf(data, 256, "%s", e->desc);
    }
    return 0;
}

/* Reports (ANET_EIO) that what (printf format) failed in c's file, with the
 * innermost reason on HDF5's error stack, which must be that of the call
 * that failed (so nothing else is called on HDF5 before this). */
static int h5fail(const ctx *c, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static int h5fail(const ctx *c, const char *fmt, ...)
{
    char what[512], reason[256] = "";
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(what, sizeof what, fmt, ap);
    va_end(ap);
    H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, first_reason, reason);
    if (reason[0] != '\0')
        return anet_error_set(c->err, ANET_EIO, "%s: %s: %s", c->path, what, reason);
    return anet_error_set(c->err, ANET_EIO, "%s: %s", c->path, what);
}

/* ---- the layout -------------------------------------------------------- */

/* Whether description d has time-dependent dataset i. */
static int td_present(const anet_h5md_desc *d, int i)
{
    if (i == TD_SIGMA || i == TD_STRESS)
        return d->stress;
    if (i == TD_ON)
        return d->n_active > 0;
    return 1;
}

/* The shape of dataset i under d: its rank, and in dims after the frames
 * (dims[0], left 0) the shape of one row. */
static int td_shape(const anet_h5md_desc *d, int i, hsize_t dims[3])
{
    dims[0] = 0;
    switch (i) {
    case TD_POS:
    case TD_STRESS:
        dims[1] = (hsize_t)d->n_nodes;
        dims[2] = i == TD_POS ? 2 : 3;
        return 3;
    case TD_SIGMA:
        dims[1] = (hsize_t)d->n_nodes;
        return 2;
    case TD_ON:
        dims[1] = (hsize_t)d->n_active;
        return 2;
    default:
        return 1;
    }
}

/* The file type of dataset i (the library's own, not to be closed). */
static hid_t td_file_type(int i)
{
    switch (i) {
    case TD_ON:
        return H5T_STD_U8LE;
    case TD_NON:
        return H5T_STD_I32LE;
    case TD_STEP:
        return H5T_STD_I64LE;
    default:
        return H5T_IEEE_F64LE;
    }
}

/* The memory type appends and copies of dataset i use. */
static hid_t td_mem_type(int i)
{
    switch (i) {
    case TD_ON:
        return H5T_NATIVE_UCHAR;
    case TD_NON:
        return H5T_NATIVE_INT;
    case TD_STEP:
        return H5T_NATIVE_INT64;
    default:
        return H5T_NATIVE_DOUBLE;
    }
}

/* "element/name" of dataset i in buf (128 bytes). */
static const char *td_path(int i, char buf[128])
{
    snprintf(buf, 128, "%s/%s", td_names[i].element, td_names[i].name);
    return buf;
}

/* ANET_EINPUT unless d holds together: counts, arrays and node indices. */
static int check_desc(const char *path, const anet_h5md_desc *d, anet_error *err)
{
    if (d->n_nodes < 1 || d->n_bonds < 0 || d->n_active < 0 || d->n_active > d->n_bonds)
        return anet_error_set(err, ANET_EINPUT,
                              "%s: a trajectory of %d nodes, %d bonds and %d active links: "
                              "needs a node and at most as many active links as bonds",
                              path, d->n_nodes, d->n_bonds, d->n_active);
    if (d->node_active == NULL || (d->n_bonds > 0 && (d->bond_a == NULL || d->bond_b == NULL)) ||
        (d->n_active > 0 && (d->active_a == NULL || d->active_b == NULL)))
        return anet_error_set(err, ANET_EINPUT, "%s: a trajectory's description lacks an array",
                              path);
    for (int k = 0; k < d->n_bonds + d->n_active; k++) {
        int a = k < d->n_bonds ? d->bond_a[k] : d->active_a[k - d->n_bonds];
        int b = k < d->n_bonds ? d->bond_b[k] : d->active_b[k - d->n_bonds];
        if (a < 0 || a >= d->n_nodes || b < 0 || b >= d->n_nodes)
            return anet_error_set(err, ANET_EINPUT, "%s: %s %d joins nodes %d and %d, of %d", path,
                                  k < d->n_bonds ? "bond" : "active link",
                                  k < d->n_bonds ? k : k - d->n_bonds, a, b, d->n_nodes);
    }
    return ANET_OK;
}

/* A file access list for the latest format (SWMR needs it); -1 on failure. */
static hid_t latest_fapl(void)
{
    hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
    if (fapl < 0)
        return -1;
    if (H5Pset_libver_bounds(fapl, H5F_LIBVER_LATEST, H5F_LIBVER_LATEST) < 0) {
        H5Pclose(fapl);
        return -1;
    }
    return fapl;
}

/* A fixed-length, null-terminated string type for s (close it); -1. */
static hid_t string_type(const char *s, int utf8)
{
    hid_t t = H5Tcopy(H5T_C_S1);
    if (t < 0)
        return -1;
    if (H5Tset_size(t, strlen(s) + 1) < 0 || H5Tset_strpad(t, H5T_STR_NULLTERM) < 0 ||
        (utf8 && H5Tset_cset(t, H5T_CSET_UTF8) < 0)) {
        H5Tclose(t);
        return -1;
    }
    return t;
}

/* A dataspace of rank dims (0: scalar); -1. */
static hid_t make_space(int rank, const hsize_t *dims)
{
    return rank == 0 ? H5Screate(H5S_SCALAR) : H5Screate_simple(rank, dims, NULL);
}

static int make_group(const ctx *c, const char *path)
{
    hid_t g = H5Gcreate2(c->file, path, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if (g < 0)
        return h5fail(c, "cannot create group %s", path);
    H5Gclose(g);
    return ANET_OK;
}

/* Attribute name of object obj: type ftype, shape rank dims, v in mtype. */
static int put_attr(const ctx *c, const char *obj, const char *name, hid_t ftype, hid_t mtype,
                    int rank, const hsize_t *dims, const void *v)
{
    int rc = ANET_OK;
    hid_t s = make_space(rank, dims), a = -1;
    if (s < 0 ||
        (a = H5Acreate_by_name(c->file, obj, name, ftype, s, H5P_DEFAULT, H5P_DEFAULT,
                               H5P_DEFAULT)) < 0 ||
        H5Awrite(a, mtype, v) < 0)
        rc = h5fail(c, "cannot write attribute %s of %s", name, obj);
    if (a >= 0)
        H5Aclose(a);
    if (s >= 0)
        H5Sclose(s);
    return rc;
}

static int put_attr_string(const ctx *c, const char *obj, const char *name, const char *v)
{
    hid_t t = string_type(v, 0);
    if (t < 0)
        return h5fail(c, "cannot make the type of attribute %s of %s", name, obj);
    int rc = put_attr(c, obj, name, t, t, 0, NULL, v);
    H5Tclose(t);
    return rc;
}

/* A dataset written whole (contiguous): type ftype, shape rank dims, data
 * in mtype (not read when it has no elements). */
static int put_dataset(const ctx *c, const char *path, hid_t ftype, hid_t mtype, int rank,
                       const hsize_t *dims, const void *data)
{
    int rc = ANET_OK;
    hsize_t n = 1;
    for (int k = 0; k < rank; k++)
        n *= dims[k];
    hid_t s = make_space(rank, dims), ds = -1;
    if (s < 0 ||
        (ds = H5Dcreate2(c->file, path, ftype, s, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT)) < 0 ||
        (n > 0 && H5Dwrite(ds, mtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0))
        rc = h5fail(c, "cannot write %s", path);
    if (ds >= 0)
        H5Dclose(ds);
    if (s >= 0)
        H5Sclose(s);
    return rc;
}

/* The pairs (a[k], b[k]) as the tuples dataset path, with its
 * particles_group reference to /particles/all. */
static int put_pairs(const ctx *c, const char *path, int n, const int *a, const int *b)
{
    int *pairs = malloc(2 * (size_t)(n > 0 ? n : 1) * sizeof *pairs);
    if (pairs == NULL)
        return anet_error_set(c->err, ANET_ENOMEM, "%s: out of memory", c->path);
    for (int k = 0; k < n; k++) {
        pairs[2 * k] = a[k];
        pairs[2 * k + 1] = b[k];
    }
    hsize_t dims[2] = {(hsize_t)n, 2};
    int rc = put_dataset(c, path, H5T_STD_I32LE, H5T_NATIVE_INT, 2, dims, pairs);
    free(pairs);
    if (rc != ANET_OK)
        return rc;
    hobj_ref_t ref;
    if (H5Rcreate(&ref, c->file, "/particles/all", H5R_OBJECT, -1) < 0)
        return h5fail(c, "cannot make a reference to /particles/all");
    return put_attr(c, path, "particles_group", H5T_STD_REF_OBJ, H5T_STD_REF_OBJ, 0, NULL, &ref);
}

/* Time-dependent dataset i of d, with no rows: chunked (a frame per chunk
 * for per-node and per-link rows, shuffled and deflated), unlimited in
 * frames. */
static int put_series(const ctx *c, const anet_h5md_desc *d, int i)
{
    char path[128];
    hsize_t dims[3], max[3], chunk[3];
    int rank = td_shape(d, i, dims);
    for (int k = 0; k < rank; k++) {
        max[k] = k == 0 ? H5S_UNLIMITED : dims[k];
        chunk[k] = k == 0 ? (rank == 1 ? SCALAR_CHUNK : 1) : dims[k];
    }
    int rc = ANET_OK;
    hid_t s = H5Screate_simple(rank, dims, max), dcpl = H5Pcreate(H5P_DATASET_CREATE), ds = -1;
    if (s < 0 || dcpl < 0 || H5Pset_chunk(dcpl, rank, chunk) < 0 ||
        (rank > 1 && td_file_type(i) != H5T_STD_U8LE && H5Pset_shuffle(dcpl) < 0) ||
        (rank > 1 && H5Pset_deflate(dcpl, 4) < 0) ||
        (ds = H5Dcreate2(c->file, td_path(i, path), td_file_type(i), s, H5P_DEFAULT, dcpl,
                         H5P_DEFAULT)) < 0)
        rc = h5fail(c, "cannot create %s", td_path(i, path));
    if (ds >= 0)
        H5Dclose(ds);
    if (dcpl >= 0)
        H5Pclose(dcpl);
    if (s >= 0)
        H5Sclose(s);
    return rc;
}

/* Every group, attribute and dataset of d's layout, in c's new file, with
 * no frames. */
static int put_layout(const ctx *c, const anet_h5md_desc *d)
{
    static const char *const groups[] = {
        "/h5md",          "/h5md/author",       "/h5md/creator",           "/particles",
        "/particles/all", "/particles/all/box", "/particles/all/position", "/connectivity",
        "/observables",   "/parameters"};
    int rc = ANET_OK;
    for (size_t k = 0; k < sizeof groups / sizeof groups[0] && rc == ANET_OK; k++)
        rc = make_group(c, groups[k]);
    for (int i = 0; i < TD_COUNT && rc == ANET_OK; i++)
        if (td_present(d, i) && i != TD_POS && i != TD_TIME && i != TD_STEP)
            rc = make_group(c, td_names[i].element);
    if (rc != ANET_OK)
        return rc;

    const int version[2] = {1, 1};
    const hsize_t two = 2;
    const char *user = getenv("USER");
    const int dim = 2;
    if ((rc = put_attr(c, "/h5md", "version", H5T_STD_I32LE, H5T_NATIVE_INT, 1, &two, version)) !=
            ANET_OK ||
        (rc = put_attr_string(c, "/h5md/author", "name",
                              user != NULL && user[0] != '\0' ? user : "unknown")) != ANET_OK ||
        (rc = put_attr_string(c, "/h5md/creator", "name", "anet")) != ANET_OK ||
        (rc = put_attr_string(c, "/h5md/creator", "version",
                              d->creator_version != NULL ? d->creator_version : "unknown")) !=
            ANET_OK ||
        (rc = put_attr(c, "/particles/all/box", "dimension", H5T_STD_I32LE, H5T_NATIVE_INT, 0, NULL,
                       &dim)) != ANET_OK)
        return rc;
    const char boundary[2][5] = {"none", "none"};
    hid_t bt = H5Tcopy(H5T_C_S1);
    if (bt < 0 || H5Tset_size(bt, sizeof boundary[0]) < 0) {
        rc = h5fail(c, "cannot make the type of attribute boundary");
    } else {
        rc = put_attr(c, "/particles/all/box", "boundary", bt, bt, 1, &two, boundary);
    }
    if (bt >= 0)
        H5Tclose(bt);
    if (rc != ANET_OK)
        return rc;

    hsize_t n = (hsize_t)d->n_nodes;
    if ((rc = put_dataset(c, "/particles/all/active", H5T_STD_U8LE, H5T_NATIVE_UCHAR, 1, &n,
                          d->node_active)) != ANET_OK ||
        (rc = put_pairs(c, "/connectivity/bonds", d->n_bonds, d->bond_a, d->bond_b)) != ANET_OK ||
        (rc = put_pairs(c, "/connectivity/active_links", d->n_active, d->active_a, d->active_b)) !=
            ANET_OK ||
        (rc = put_attr(c, "/parameters", "dt", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, 0, NULL,
                       &d->dt)) != ANET_OK)
        return rc;
    const char *scene = d->scene_text != NULL ? d->scene_text : "";
    hid_t st = string_type(scene, 1);
    if (st < 0)
        return h5fail(c, "cannot make the type of /parameters/scene");
    rc = put_dataset(c, "/parameters/scene", st, st, 0, NULL, scene);
    H5Tclose(st);

    /* the series; every element's step and time are position's */
    for (int i = 0; i < TD_COUNT && rc == ANET_OK; i++)
        if (td_present(d, i))
            rc = put_series(c, d, i);
    for (int i = 0; i < TD_COUNT && rc == ANET_OK; i++) {
        if (!td_present(d, i) || strcmp(td_names[i].element, td_names[TD_POS].element) == 0)
            continue;
        char link[128], p[128];
        for (int k = 0; k < 2 && rc == ANET_OK; k++) {
            int src = k == 0 ? TD_STEP : TD_TIME;
            snprintf(link, sizeof link, "%s/%s", td_names[i].element, td_names[src].name);
            if (H5Lcreate_hard(c->file, td_path(src, p), c->file, link, H5P_DEFAULT, H5P_DEFAULT) <
                0)
                rc = h5fail(c, "cannot link %s to %s", link, td_path(src, p));
        }
    }
    return rc;
}

/* Creates the file at path with d's layout and no frames; its id, or -1
 * with err set (and nothing left at path). Not yet in SWMR mode. */
static hid_t create_file(const char *path, const anet_h5md_desc *d, anet_error *err)
{
    ctx c = {-1, path, err};
    hid_t fapl = latest_fapl();
    if (fapl < 0) {
        h5fail(&c, "cannot make a file access property list");
        return -1;
    }
    c.file = H5Fcreate(path, H5F_ACC_TRUNC, H5P_DEFAULT, fapl);
    if (c.file < 0)
        h5fail(&c, "cannot create");
    H5Pclose(fapl);
    if (c.file < 0)
        return -1;
    if (put_layout(&c, d) != ANET_OK) {
        H5Fclose(c.file);
        unlink(path);
        return -1;
    }
    return c.file;
}

/* fsync of path (a file or a folder); 0 or -1 with errno. */
static int sync_path(const char *path)
{
    int fd = open(path, O_RDONLY | O_CLOEXEC);
    if (fd < 0)
        return -1;
    int rc = fsync(fd);
    if (rc != 0 && (errno == EINVAL || errno == EROFS))
        rc = 0;
    int e = errno;
    close(fd);
    errno = e;
    return rc;
}

/* ---- handles ----------------------------------------------------------- */

static void free_handle(anet_h5md *h)
{
    for (int i = 0; i < TD_COUNT; i++)
        if (h->ds[i] >= 0)
            H5Dclose(h->ds[i]);
    if (h->file >= 0)
        H5Fclose(h->file);
    free(h->row);
    free(h->x);
    free(h->y);
    free(h->on);
    free(h);
}

/* A handle for d's trajectory at path with no file yet; NULL with err. */
static anet_h5md *new_handle(const char *path, const anet_h5md_desc *d, anet_error *err)
{
    if (strlen(path) >= sizeof((anet_h5md *)0)->path) {
        anet_error_set(err, ANET_EINPUT, "%.60s...: path too long", path);
        return NULL;
    }
    anet_h5md *h = calloc(1, sizeof *h);
    if (h == NULL || (h->row = malloc(3 * (size_t)d->n_nodes * sizeof *h->row)) == NULL) {
        free(h);
        anet_error_set(err, ANET_ENOMEM, "%s: out of memory", path);
        return NULL;
    }
    h->file = H5I_INVALID_HID;
    for (int i = 0; i < TD_COUNT; i++) {
        h->ds[i] = H5I_INVALID_HID;
        h->rank[i] = td_shape(d, i, h->dims[i]);
    }
    h->n_nodes = d->n_nodes;
    h->n_active = d->n_active;
    h->stress = d->stress;
    snprintf(h->path, sizeof h->path, "%s", path);
    return h;
}

/* Puts h's open file in SWMR write mode and opens its series. */
static int start_writing(anet_h5md *h, const anet_h5md_desc *d, anet_error *err)
{
    ctx c = {h->file, h->path, err};
    if (H5Fstart_swmr_write(h->file) < 0)
        return h5fail(&c, "cannot start SWMR writing");
    char path[128];
    for (int i = 0; i < TD_COUNT; i++)
        if (td_present(d, i) && (h->ds[i] = H5Dopen2(h->file, td_path(i, path), H5P_DEFAULT)) < 0)
            return h5fail(&c, "cannot open %s", path);
    return ANET_OK;
}

anet_h5md *anet_h5md_create(const char *path, const anet_h5md_desc *d, anet_error *err)
{
    H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
    if (check_desc(path, d, err) != ANET_OK)
        return NULL;
    anet_h5md *h = new_handle(path, d, err);
    if (h == NULL)
        return NULL;
    if ((h->file = create_file(path, d, err)) < 0 || start_writing(h, d, err) != ANET_OK) {
        int made = h->file >= 0;
        free_handle(h);
        if (made)
            unlink(path);
        return NULL;
    }
    return h;
}

/* ---- appending --------------------------------------------------------- */

/* Appends one row (data in dataset i's memory type) to series i of h and
 * flushes it. */
static int append_row(anet_h5md *h, int i, const void *data, anet_error *err)
{
    ctx c = {h->file, h->path, err};
    char path[128];
    hsize_t start[3] = {(hsize_t)h->frames, 0, 0}, count[3];
    for (int k = 0; k < h->rank[i]; k++)
        count[k] = k == 0 ? 1 : h->dims[i][k];
    h->dims[i][0] = (hsize_t)h->frames + 1;
    int rc = ANET_OK;
    hid_t fs = -1, ms = -1;
    if (H5Dset_extent(h->ds[i], h->dims[i]) < 0 || (fs = H5Dget_space(h->ds[i])) < 0 ||
        H5Sselect_hyperslab(fs, H5S_SELECT_SET, start, NULL, count, NULL) < 0 ||
        (ms = H5Screate_simple(h->rank[i], count, NULL)) < 0 ||
        H5Dwrite(h->ds[i], td_mem_type(i), ms, fs, H5P_DEFAULT, data) < 0 || H5Dflush(h->ds[i]) < 0)
        rc = h5fail(&c, "cannot append frame %lld to %s", (long long)h->frames, td_path(i, path));
    if (ms >= 0)
        H5Sclose(ms);
    if (fs >= 0)
        H5Sclose(fs);
    return rc;
}

/* Interleaves the n-element arrays a, b (and c, unless NULL) into out. */
static void interleave(double *out, int n, const double *a, const double *b, const double *c)
{
    int w = c != NULL ? 3 : 2;
    for (int k = 0; k < n; k++) {
        out[w * k] = a[k];
        out[w * k + 1] = b[k];
        if (c != NULL)
            out[w * k + 2] = c[k];
    }
}

int anet_h5md_append(anet_h5md *h, const anet_h5md_frame *f, anet_error *err)
{
    if (f->x == NULL || f->y == NULL || (h->n_active > 0 && f->on == NULL) ||
        (h->stress &&
         (f->sigma_mean == NULL || f->sxx == NULL || f->syy == NULL || f->sxy == NULL)))
        return anet_error_set(err, ANET_EINPUT, "%s: frame %lld lacks an array", h->path,
                              (long long)h->frames);
    if (h->frames > 0 && f->step <= h->last_step)
        return anet_error_set(
            err, ANET_EINPUT, "%s: frame %lld at step %lld, not after the last frame's %lld",
            h->path, (long long)h->frames, (long long)f->step, (long long)h->last_step);
    int rc = ANET_OK;
    for (int i = 0; i < TD_COUNT && rc == ANET_OK; i++) {
        if (h->ds[i] < 0)
            continue;
        const void *data;
        switch (i) {
        case TD_POS:
            interleave(h->row, h->n_nodes, f->x, f->y, NULL);
            data = h->row;
            break;
        case TD_SIGMA:
            data = f->sigma_mean;
            break;
        case TD_STRESS:
            interleave(h->row, h->n_nodes, f->sxx, f->syy, f->sxy);
            data = h->row;
            break;
        case TD_ON:
            data = f->on;
            break;
        case TD_FORCE:
            data = &f->force;
            break;
        case TD_RG:
            data = &f->rg;
            break;
        case TD_ENERGY:
            data = &f->energy;
            break;
        case TD_NON:
            data = &f->n_on;
            break;
        case TD_TIME:
            data = &f->time;
            break;
        default:
            data = &f->step;
            break;
        }
        rc = append_row(h, i, data, err);
    }
    if (rc == ANET_OK && H5Fflush(h->file, H5F_SCOPE_LOCAL) < 0) {
        ctx c = {h->file, h->path, err};
        rc = h5fail(&c, "cannot flush frame %lld", (long long)h->frames);
    }
    if (rc != ANET_OK) {
        /* back to the frames before, as far as HDF5 goes along */
        for (int i = 0; i < TD_COUNT; i++) {
            h->dims[i][0] = (hsize_t)h->frames;
            if (h->ds[i] >= 0)
                H5Dset_extent(h->ds[i], h->dims[i]);
        }
        H5Fflush(h->file, H5F_SCOPE_LOCAL);
        return rc;
    }
    h->frames++;
    h->last_step = f->step;
    return ANET_OK;
}

int anet_h5md_sync(anet_h5md *h, anet_error *err)
{
    ctx c = {h->file, h->path, err};
    if (H5Fflush(h->file, H5F_SCOPE_LOCAL) < 0)
        return h5fail(&c, "cannot flush");
    /* fsync through a descriptor of our own: it syncs the same file */
    if (sync_path(h->path) != 0)
        return anet_error_set(err, ANET_EIO, "%s: cannot sync: %s", h->path, strerror(errno));
    return ANET_OK;
}

int64_t anet_h5md_frames(const anet_h5md *h)
{
    return h->frames;
}

int anet_h5md_close(anet_h5md *h, anet_error *err)
{
    if (h == NULL)
        return ANET_OK;
    int rc = ANET_OK;
    for (int i = 0; i < TD_COUNT; i++)
        if (h->ds[i] >= 0) {
            if (H5Dclose(h->ds[i]) < 0 && rc == ANET_OK) {
                ctx c = {h->file, h->path, err};
                rc = h5fail(&c, "cannot close %s", td_names[i].element);
            }
            h->ds[i] = H5I_INVALID_HID;
        }
    if (H5Fclose(h->file) < 0 && rc == ANET_OK) {
        ctx c = {h->file, h->path, err};
        rc = h5fail(&c, "cannot close");
    }
    h->file = H5I_INVALID_HID;
    free_handle(h);
    return rc;
}

/* ---- resuming ---------------------------------------------------------- */

/* Whether every group on path (absolute) and path itself exist in file. */
static int exists(hid_t file, const char *path)
{
    char buf[128];
    snprintf(buf, sizeof buf, "%s", path);
    for (char *p = buf + 1;; p++) {
        if (*p == '/' || *p == '\0') {
            char was = *p;
            *p = '\0';
            if (H5Lexists(file, buf, H5P_DEFAULT) <= 0)
                return 0;
            if (was == '\0')
                return 1;
            *p = was;
        }
    }
}

/* The shape of dataset path of c's file into dims (rank at most 3); its
 * rank, or -1 with err set (ANET_EINPUT: no such dataset). */
static int shape_of(const ctx *c, const char *path, hsize_t dims[3])
{
    if (!exists(c->file, path)) {
        anet_error_set(c->err, ANET_EINPUT, "%s: has no %s: not an anet trajectory of this run",
                       c->path, path);
        return -1;
    }
    hid_t ds = H5Dopen2(c->file, path, H5P_DEFAULT), s = -1;
    int rank = -1;
    if (ds < 0 || (s = H5Dget_space(ds)) < 0 || (rank = H5Sget_simple_extent_ndims(s)) < 0 ||
        rank > 3 || H5Sget_simple_extent_dims(s, dims, NULL) < 0) {
        if (rank > 3)
            anet_error_set(c->err, ANET_EINPUT, "%s: %s has rank %d: not an anet trajectory",
                           c->path, path, rank);
        else
            h5fail(c, "cannot read the shape of %s", path);
        rank = -1;
    }
    if (s >= 0)
        H5Sclose(s);
    if (ds >= 0)
        H5Dclose(ds);
    return rank;
}

/* The status err holds after a helper failed (ANET_EIO without err). */
static int failed(const ctx *c)
{
    return c->err != NULL && c->err->status != ANET_OK ? c->err->status : ANET_EIO;
}

/* ANET_OK if the whole dataset path of c's file (n elements of mtype)
 * equals want; ANET_EINPUT (what it holds differs: what names it) or
 * ANET_EIO. */
static int same_data(const ctx *c, const char *path, hid_t mtype, size_t n, const void *want,
                     const char *what)
{
    size_t size = H5Tget_size(mtype);
    void *got = malloc(n * size + 1);
    if (got == NULL)
        return anet_error_set(c->err, ANET_ENOMEM, "%s: out of memory", c->path);
    int rc = ANET_OK;
    hid_t ds = H5Dopen2(c->file, path, H5P_DEFAULT);
    if (ds < 0 || (n > 0 && H5Dread(ds, mtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, got) < 0))
        rc = h5fail(c, "cannot read %s", path);
    else if (n > 0 && memcmp(got, want, n * size) != 0)
        rc = anet_error_set(c->err, ANET_EINPUT, "%s: its %s are not this run's: another network",
                            c->path, what);
    if (ds >= 0)
        H5Dclose(ds);
    free(got);
    return rc;
}

/* The node pairs of path in c's file equal (a[k], b[k]) for n pairs. */
static int same_pairs(const ctx *c, const char *path, int n, const int *a, const int *b,
                      const char *what)
{
    hsize_t dims[3];
    int rank = shape_of(c, path, dims);
    if (rank < 0)
        return failed(c);
    if (rank != 2 || dims[1] != 2 || dims[0] != (hsize_t)n)
        return anet_error_set(c->err, ANET_EINPUT,
                              "%s: holds %llu %s, this run has %d: another network", c->path,
                              rank == 2 ? (unsigned long long)dims[0] : 0ull, what, n);
    int *pairs = malloc(2 * (size_t)(n > 0 ? n : 1) * sizeof *pairs);
    if (pairs == NULL)
        return anet_error_set(c->err, ANET_ENOMEM, "%s: out of memory", c->path);
    for (int k = 0; k < n; k++) {
        pairs[2 * k] = a[k];
        pairs[2 * k + 1] = b[k];
    }
    int rc = same_data(c, path, H5T_NATIVE_INT, 2 * (size_t)n, pairs, what);
    free(pairs);
    return rc;
}

/* ANET_OK if c's file is an anet trajectory with d's layout; *stored: the
 * whole frames it holds (the fewest rows of its series). ANET_EINPUT
 * naming what differs, or ANET_EIO. */
static int check_layout(const ctx *c, const anet_h5md_desc *d, int64_t *stored)
{
    char name[16] = "";
    hid_t a = -1, t = -1;
    if (exists(c->file, "/h5md/creator") &&
        H5Aexists_by_name(c->file, "/h5md/creator", "name", H5P_DEFAULT) > 0) {
        if ((a = H5Aopen_by_name(c->file, "/h5md/creator", "name", H5P_DEFAULT, H5P_DEFAULT)) >=
                0 &&
            (t = H5Aget_type(a)) >= 0 && H5Tget_class(t) == H5T_STRING &&
            H5Tis_variable_str(t) == 0 && H5Tget_size(t) < sizeof name)
            if (H5Aread(a, t, name) < 0)
                name[0] = '\0';
        if (t >= 0)
            H5Tclose(t);
        if (a >= 0)
            H5Aclose(a);
    }
    if (strcmp(name, "anet") != 0)
        return anet_error_set(c->err, ANET_EINPUT,
                              "%s: not an H5MD trajectory anet wrote (no /h5md/creator name "
                              "\"anet\")",
                              c->path);

    hsize_t dims[3];
    char path[128];
    int rank = shape_of(c, td_path(TD_POS, path), dims);
    if (rank < 0)
        return failed(c);
    if (rank != 3 || dims[2] != 2 || dims[1] != (hsize_t)d->n_nodes)
        return anet_error_set(c->err, ANET_EINPUT,
                              "%s: a trajectory of %llu nodes, this run has %d: another network",
                              c->path, rank == 3 ? (unsigned long long)dims[1] : 0ull, d->n_nodes);
    int has_stress = exists(c->file, td_names[TD_STRESS].element);
    if (has_stress != (d->stress != 0))
        return anet_error_set(
            c->err, ANET_EINPUT, "%s: written %s per-node stress, this run %s: another layout",
            c->path, has_stress ? "with" : "without", d->stress ? "has it" : "has not");
    int rc;
    if ((rc = same_pairs(c, "/connectivity/bonds", d->n_bonds, d->bond_a, d->bond_b, "bonds")) !=
            ANET_OK ||
        (rc = same_pairs(c, "/connectivity/active_links", d->n_active, d->active_a, d->active_b,
                         "active links")) != ANET_OK)
        return rc;
    if ((rank = shape_of(c, "/particles/all/active", dims)) < 0)
        return failed(c);
    if (rank != 1 || dims[0] != (hsize_t)d->n_nodes)
        return anet_error_set(c->err, ANET_EINPUT,
                              "%s: /particles/all/active does not have %d nodes: another network",
                              c->path, d->n_nodes);
    if ((rc = same_data(c, "/particles/all/active", H5T_NATIVE_UCHAR, (size_t)d->n_nodes,
                        d->node_active, "active nodes")) != ANET_OK)
        return rc;

    /* every series, of the shape d gives it; the frames all of them hold */
    int64_t least = INT64_MAX;
    for (int i = 0; i < TD_COUNT; i++) {
        if (!td_present(d, i))
            continue;
        hsize_t want[3];
        int want_rank = td_shape(d, i, want);
        if ((rank = shape_of(c, td_path(i, path), dims)) < 0)
            return failed(c);
        int same = rank == want_rank;
        for (int k = 1; k < rank && same; k++)
            same = dims[k] == want[k];
        if (!same)
            return anet_error_set(c->err, ANET_EINPUT,
                                  "%s: %s is not of the shape this run writes: another layout",
                                  c->path, path);
        if ((int64_t)dims[0] < least)
            least = (int64_t)dims[0];
    }
    *stored = least;
    return ANET_OK;
}

/* Reads rows r .. r + n - 1 of series i (dataset ds of c's file, rows of
 * the shape dims[1..rank-1]) into buf, in the series' memory type. */
static int read_rows(const ctx *c, hid_t ds, int i, int rank, const hsize_t dims[3], hsize_t r,
                     hsize_t n, void *buf)
{
    hsize_t start[3] = {r, 0, 0}, count[3] = {n, 0, 0};
    for (int k = 1; k < rank; k++)
        count[k] = dims[k];
    char path[128];
    int rc = ANET_OK;
    hid_t ms = H5Screate_simple(rank, count, NULL), fs = -1;
    if (ms < 0 || (fs = H5Dget_space(ds)) < 0 ||
        H5Sselect_hyperslab(fs, H5S_SELECT_SET, start, NULL, count, NULL) < 0 ||
        H5Dread(ds, td_mem_type(i), ms, fs, H5P_DEFAULT, buf) < 0)
        rc = n > 1 ? h5fail(c, "cannot read frames %llu to %llu of %s", (unsigned long long)r,
                            (unsigned long long)(r + n - 1), td_path(i, path))
                   : h5fail(c, "cannot read frame %llu of %s", (unsigned long long)r,
                            td_path(i, path));
    if (fs >= 0)
        H5Sclose(fs);
    if (ms >= 0)
        H5Sclose(ms);
    return rc;
}

/* Copies the first frames rows of every series of d from c's file (open
 * for reading) to the file to (with d's layout and no frames). */
static int copy_frames(const ctx *c, hid_t to, const char *to_path, const anet_h5md_desc *d,
                       int64_t frames)
{
    ctx t = {to, to_path, c->err};
    int rc = ANET_OK;
    char path[128];
    void *buf = NULL;
    for (int i = 0; i < TD_COUNT && rc == ANET_OK; i++) {
        if (!td_present(d, i))
            continue;
        hsize_t dims[3], start[3] = {0, 0, 0}, count[3];
        int rank = td_shape(d, i, dims);
        size_t row = H5Tget_size(td_mem_type(i));
        for (int k = 1; k < rank; k++)
            row *= dims[k];
        hsize_t block = COPY_BYTES / row > 0 ? COPY_BYTES / row : 1;
        dims[0] = (hsize_t)frames;
        hsize_t rows = dims[0] < block ? dims[0] : block;
        free(buf);
        if ((buf = malloc(row * (size_t)(rows > 0 ? rows : 1))) == NULL)
            return anet_error_set(c->err, ANET_ENOMEM, "%s: out of memory", c->path);
        hid_t src = H5Dopen2(c->file, td_path(i, path), H5P_DEFAULT), dst = -1;
        if (src < 0)
            rc = h5fail(c, "cannot open %s", path);
        else if ((dst = H5Dopen2(to, path, H5P_DEFAULT)) < 0 || H5Dset_extent(dst, dims) < 0)
            rc = h5fail(&t, "cannot extend %s", path);
        for (hsize_t r = 0; r < dims[0] && rc == ANET_OK; r += block) {
            for (int k = 0; k < rank; k++)
                count[k] = k == 0 ? (dims[0] - r < block ? dims[0] - r : block) : dims[k];
            start[0] = r;
            rc = read_rows(c, src, i, rank, dims, r, count[0], buf);
            hid_t ms = H5Screate_simple(rank, count, NULL), fs = -1;
            if (rc == ANET_OK &&
                ((fs = H5Dget_space(dst)) < 0 ||
                 H5Sselect_hyperslab(fs, H5S_SELECT_SET, start, NULL, count, NULL) < 0 ||
                 H5Dwrite(dst, td_mem_type(i), ms, fs, H5P_DEFAULT, buf) < 0))
                rc = h5fail(&t, "cannot write frames %llu to %llu of %s", (unsigned long long)r,
                            (unsigned long long)(r + count[0] - 1), path);
            if (fs >= 0)
                H5Sclose(fs);
            if (ms >= 0)
                H5Sclose(ms);
        }
        if (dst >= 0)
            H5Dclose(dst);
        if (src >= 0)
            H5Dclose(src);
    }
    free(buf);
    return rc;
}

/* Rebuilds the trajectory of c (open for SWMR reading, checked against d)
 * with its first frames frames: written to "<path>.tmp-<pid>", synced and
 * renamed over path. c's file is closed (c->file set to -1). */
static int rebuild(ctx *c, const anet_h5md_desc *d, int64_t frames)
{
    char tmp[1200];
    snprintf(tmp, sizeof tmp, "%s.tmp-%ld", c->path, (long)getpid());
    hid_t to = create_file(tmp, d, c->err);
    if (to < 0) {
        H5Fclose(c->file);
        c->file = -1;
        return failed(c);
    }
    int rc = copy_frames(c, to, tmp, d, frames);
    H5Fclose(c->file);
    c->file = -1;
    if (H5Fclose(to) < 0 && rc == ANET_OK) {
        ctx t = {to, tmp, c->err};
        rc = h5fail(&t, "cannot close");
    }
    if (rc == ANET_OK && sync_path(tmp) != 0)
        rc = anet_error_set(c->err, ANET_EIO, "%s: cannot sync: %s", tmp, strerror(errno));
    if (rc == ANET_OK && rename(tmp, c->path) != 0)
        rc = anet_error_set(c->err, ANET_EIO, "%s: cannot rename onto %s: %s", tmp, c->path,
                            strerror(errno));
    if (rc != ANET_OK) {
        unlink(tmp);
        return rc;
    }
    /* the rename on the disk too, as far as the folder can be synced */
    char dir[1100];
    snprintf(dir, sizeof dir, "%s", c->path);
    char *slash = strrchr(dir, '/');
    if (slash == NULL)
        snprintf(dir, sizeof dir, ".");
    else if (slash == dir)
        dir[1] = '\0';
    else
        *slash = '\0';
    sync_path(dir);
    return ANET_OK;
}

/* Cuts every series of d in c's file (open for writing) to frames rows and
 * reads the last kept step into *last. */
static int cut_back(const ctx *c, const anet_h5md_desc *d, int64_t frames, int64_t *last)
{
    char path[128];
    int rc = ANET_OK;
    for (int i = 0; i < TD_COUNT && rc == ANET_OK; i++) {
        if (!td_present(d, i))
            continue;
        hsize_t dims[3];
        td_shape(d, i, dims);
        dims[0] = (hsize_t)frames;
        hid_t ds = H5Dopen2(c->file, td_path(i, path), H5P_DEFAULT);
        if (ds < 0 || H5Dset_extent(ds, dims) < 0)
            rc = h5fail(c, "cannot cut %s back to %lld frames", path, (long long)frames);
        if (rc == ANET_OK && i == TD_STEP && frames > 0)
            rc = read_rows(c, ds, i, 1, dims, (hsize_t)frames - 1, 1, last);
        if (ds >= 0)
            H5Dclose(ds);
    }
    if (rc == ANET_OK && H5Fflush(c->file, H5F_SCOPE_LOCAL) < 0)
        rc = h5fail(c, "cannot flush");
    return rc;
}

anet_h5md *anet_h5md_resume(const char *path, const anet_h5md_desc *d, int64_t frames,
                            anet_error *err)
{
    H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
    if (check_desc(path, d, err) != ANET_OK)
        return NULL;
    if (frames < 0) {
        anet_error_set(err, ANET_EINPUT, "%s: cannot keep %lld frames", path, (long long)frames);
        return NULL;
    }
    if (access(path, R_OK | W_OK) != 0) {
        anet_error_set(err, ANET_EIO, "%s: cannot reopen to resume: %s", path, strerror(errno));
        return NULL;
    }
    anet_h5md *h = new_handle(path, d, err);
    if (h == NULL)
        return NULL;
    ctx c = {-1, h->path, err};
    int64_t stored = 0;
    hid_t fapl = latest_fapl();
    if (fapl < 0) {
        h5fail(&c, "cannot make a file access property list");
        goto fail;
    }
    c.file = H5Fopen(path, H5F_ACC_RDWR, fapl);
    if (c.file < 0) {
        /* a killed writer's file (its status flags still say open for
         * writing) opens for SWMR reading only: rebuilt from there */
        char reason[256] = "";
        H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, first_reason, reason);
        c.file = H5Fopen(path, H5F_ACC_RDONLY | H5F_ACC_SWMR_READ, fapl);
        if (c.file < 0) {
            anet_error_set(err, ANET_EIO, "%s: cannot reopen to resume: %s", path,
                           reason[0] != '\0' ? reason : "not an HDF5 file");
            H5Pclose(fapl);
            goto fail;
        }
        if (check_layout(&c, d, &stored) != ANET_OK)
            goto refused;
        if (stored < frames)
            goto too_few;
        if (rebuild(&c, d, frames) != ANET_OK) {
            H5Pclose(fapl);
            goto fail;
        }
        c.file = H5Fopen(path, H5F_ACC_RDWR, fapl);
        if (c.file < 0) {
            h5fail(&c, "cannot reopen the rebuilt trajectory");
            H5Pclose(fapl);
            goto fail;
        }
    }
    H5Pclose(fapl);
    fapl = -1;
    if (check_layout(&c, d, &stored) != ANET_OK)
        goto fail;
    if (stored < frames)
        goto too_few;
    if (cut_back(&c, d, frames, &h->last_step) != ANET_OK)
        goto fail;
    h->file = c.file;
    c.file = -1;
    h->frames = frames;
    if (start_writing(h, d, err) != ANET_OK)
        goto fail;
    return h;
too_few:
    anet_error_set(err, ANET_EINPUT,
                   "%s: holds %lld whole frames, fewer than the %lld to keep: it is not the "
                   "trajectory of this run's checkpoint",
                   path, (long long)stored, (long long)frames);
refused:
    if (fapl >= 0)
        H5Pclose(fapl);
fail:
    if (c.file >= 0)
        H5Fclose(c.file);
    free_handle(h);
    return NULL;
}

/* ---- reading ----------------------------------------------------------- */

anet_h5md *anet_h5md_open_read(const char *path, const anet_h5md_desc *d, anet_error *err)
{
    H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
    if (check_desc(path, d, err) != ANET_OK)
        return NULL;
    if (access(path, R_OK) != 0) {
        anet_error_set(err, ANET_EIO, "%s: cannot open: %s", path, strerror(errno));
        return NULL;
    }
    anet_h5md_desc rd = *d;
    rd.stress = 0; /* the stress is not read: the reader takes either layout */
    anet_h5md *h = new_handle(path, &rd, err);
    if (h == NULL)
        return NULL;
    size_t n = (size_t)d->n_nodes, nl = d->n_active > 0 ? (size_t)d->n_active : 1;
    if ((h->x = malloc(n * sizeof *h->x)) == NULL || (h->y = malloc(n * sizeof *h->y)) == NULL ||
        (h->on = malloc(nl)) == NULL) {
        anet_error_set(err, ANET_ENOMEM, "%s: out of memory", path);
        free_handle(h);
        return NULL;
    }
    ctx c = {-1, h->path, err};
    hid_t fapl = latest_fapl();
    if (fapl < 0) {
        h5fail(&c, "cannot make a file access property list");
        free_handle(h);
        return NULL;
    }
    /* SWMR reading: a file a run is still writing, or a killed writer's,
     * reads as the whole frames it holds */
    c.file = H5Fopen(path, H5F_ACC_RDONLY | H5F_ACC_SWMR_READ, fapl);
    char reason[256] = "";
    if (c.file < 0) /* before any other call clears HDF5's error stack */
        H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, first_reason, reason);
    H5Pclose(fapl);
    if (c.file < 0) {
        anet_error_set(err, ANET_EINPUT, "%s: cannot open as an H5MD trajectory: %s", path,
                       reason[0] != '\0' ? reason : "not an HDF5 file, or one cut short");
        free_handle(h);
        return NULL;
    }
    h->file = c.file;
    rd.stress = exists(c.file, td_names[TD_STRESS].element);
    int64_t stored = 0;
    if (check_layout(&c, &rd, &stored) != ANET_OK) {
        free_handle(h);
        return NULL;
    }
    h->frames = stored;
    rd.stress = 0;
    char p[128];
    for (int i = 0; i < TD_COUNT; i++)
        if (td_present(&rd, i) && (h->ds[i] = H5Dopen2(h->file, td_path(i, p), H5P_DEFAULT)) < 0) {
            h5fail(&c, "cannot open %s", p);
            free_handle(h);
            return NULL;
        }
    return h;
}

int anet_h5md_read(anet_h5md *h, int64_t i, anet_h5md_frame *f, anet_error *err)
{
    if (h->x == NULL)
        return anet_error_set(err, ANET_EINPUT, "%s: not open for reading", h->path);
    if (i < 0 || i >= h->frames)
        return anet_error_set(err, ANET_EINPUT, "%s: no frame %lld (it holds %lld)", h->path,
                              (long long)i, (long long)h->frames);
    ctx c = {h->file, h->path, err};
    *f = (anet_h5md_frame){.x = h->x, .y = h->y, .on = h->n_active > 0 ? h->on : NULL};
    void *into[TD_COUNT] = {[TD_POS] = h->row,    [TD_ON] = h->on,          [TD_FORCE] = &f->force,
                            [TD_RG] = &f->rg,     [TD_ENERGY] = &f->energy, [TD_NON] = &f->n_on,
                            [TD_TIME] = &f->time, [TD_STEP] = &f->step};
    int rc = ANET_OK;
    for (int k = 0; k < TD_COUNT && rc == ANET_OK; k++)
        if (h->ds[k] >= 0 && into[k] != NULL)
            rc = read_rows(&c, h->ds[k], k, h->rank[k], h->dims[k], (hsize_t)i, 1, into[k]);
    for (int k = 0; rc == ANET_OK && k < h->n_nodes; k++) {
        h->x[k] = h->row[2 * k];
        h->y[k] = h->row[2 * k + 1];
    }
    return rc;
}
