/* H5MD trajectories (src/io/h5md): a small made-up network (h5md_net.h)
 * written, read back through HDF5's C API (shapes, values, the H5MD
 * attributes, hard links, references, chunking), resumed keeping some
 * frames, resumed from a writer killed between appends, refused when the
 * file holds fewer frames or another layout; no HDF5 id left open on any
 * path. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <dirent.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include <hdf5.h>

#include "core/error.h"
#include "core/status.h"
#include "h5md_net.h"
#include "io/h5md.h"
#include "testutil.h"

static char tmpdir[256];

/* Open HDF5 objects of each kind, over every file: files, datasets,
 * groups, committed datatypes and attributes (HDF5 counts no other ids
 * through its public API). */
static const unsigned id_kinds[] = {H5F_OBJ_FILE, H5F_OBJ_DATASET, H5F_OBJ_GROUP, H5F_OBJ_DATATYPE,
                                    H5F_OBJ_ATTR};
static const char *const id_names[] = {"files", "datasets", "groups", "datatypes", "attributes"};
#define N_KINDS (sizeof id_kinds / sizeof id_kinds[0])

/* Fails if any HDF5 object is open. */
static void assert_no_open_ids(void)
{
    for (size_t k = 0; k < N_KINDS; k++) {
        ssize_t n = H5Fget_obj_count(H5F_OBJ_ALL, id_kinds[k]);
        if (n != 0)
            fail_msg("HDF5 %s open: %lld", id_names[k], (long long)n);
    }
}

static int setup(void **state)
{
    (void)state;
    if (H5open() < 0)
        return -1;
    H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
    return scratch_make(tmpdir, "test_h5md");
}

static int teardown(void **state)
{
    (void)state;
    return scratch_remove(tmpdir);
}

static const char *tmp_path(const char *name)
{
    return scratch_path(tmpdir, name);
}

/* Writes frames 0 .. n-1 (variant 0) of the network to path and closes it. */
static void write_file(const char *path, int n, int stress)
{
    anet_h5md_desc d = net_desc(stress);
    anet_error err;
    anet_error_reset(&err);
    anet_h5md *h = anet_h5md_create(path, &d, &err);
    if (h == NULL)
        fail_msg("create: %s", err.text);
    for (int k = 0; k < n; k++) {
        net_arrays a;
        anet_h5md_frame f = net_frame(k, 0, &a);
        if (anet_h5md_append(h, &f, &err) != ANET_OK)
            fail_msg("append %d: %s", k, err.text);
        assert_int_equal(anet_h5md_frames(h), k + 1);
    }
    assert_int_equal(anet_h5md_sync(h, &err), ANET_OK);
    assert_int_equal(anet_h5md_close(h, &err), ANET_OK);
    assert_no_open_ids();
}

/* The whole dataset path of file read as mtype (free it); its shape in
 * dims, its rank in *rank. */
static void *read_all(hid_t file, const char *path, hid_t mtype, int *rank, hsize_t dims[3])
{
    hid_t ds = H5Dopen2(file, path, H5P_DEFAULT);
    if (ds < 0)
        fail_msg("no dataset %s", path);
    hid_t s = H5Dget_space(ds);
    *rank = H5Sget_simple_extent_ndims(s);
    assert_true(*rank >= 0 && *rank <= 3);
    H5Sget_simple_extent_dims(s, dims, NULL);
    hsize_t n = 1;
    for (int k = 0; k < *rank; k++)
        n *= dims[k];
    void *buf = malloc(H5Tget_size(mtype) * (size_t)(n > 0 ? n : 1));
    assert_non_null(buf);
    if (n > 0)
        assert_true(H5Dread(ds, mtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf) >= 0);
    H5Sclose(s);
    H5Dclose(ds);
    return buf;
}

/* The shape of dataset path is (d0, d1, d2)[:rank]. */
static void assert_shape(hid_t file, const char *path, int rank, hsize_t d0, hsize_t d1, hsize_t d2)
{
    hid_t ds = H5Dopen2(file, path, H5P_DEFAULT);
    if (ds < 0)
        fail_msg("no dataset %s", path);
    hid_t s = H5Dget_space(ds);
    hsize_t dims[3] = {0, 0, 0}, want[3] = {d0, d1, d2};
    int r = H5Sget_simple_extent_ndims(s);
    H5Sget_simple_extent_dims(s, dims, NULL);
    H5Sclose(s);
    H5Dclose(ds);
    if (r != rank)
        fail_msg("%s: rank %d, expected %d", path, r, rank);
    for (int k = 0; k < rank; k++)
        if (dims[k] != want[k])
            fail_msg("%s: dimension %d is %llu, expected %llu", path, k,
                     (unsigned long long)dims[k], (unsigned long long)want[k]);
}

/* A fixed-length string attribute name of obj. */
static void assert_attr_string(hid_t file, const char *obj, const char *name, const char *want)
{
    hid_t a = H5Aopen_by_name(file, obj, name, H5P_DEFAULT, H5P_DEFAULT);
    if (a < 0)
        fail_msg("no attribute %s of %s", name, obj);
    hid_t t = H5Aget_type(a), s = H5Aget_space(a);
    assert_int_equal(H5Tget_class(t), H5T_STRING);
    assert_int_equal(H5Tis_variable_str(t), 0);
    assert_int_equal(H5Sget_simple_extent_type(s), H5S_SCALAR);
    char buf[256] = "";
    assert_true(H5Tget_size(t) < sizeof buf);
    assert_true(H5Aread(a, t, buf) >= 0);
    H5Sclose(s);
    H5Tclose(t);
    H5Aclose(a);
    assert_string_equal(buf, want);
}

/* The address of the object at path (hard links share it) and its link count. */
static haddr_t object_addr(hid_t file, const char *path, unsigned *rc)
{
    H5O_info_t info;
    if (H5Oget_info_by_name2(file, path, &info, H5O_INFO_BASIC, H5P_DEFAULT) < 0)
        fail_msg("no object %s", path);
    if (rc != NULL)
        *rc = info.rc;
    return info.addr;
}

/* The series of the file at path hold n frames, frame k of variant v[k]. */
static void assert_frames(const char *path, int n, const int *v, int stress)
{
    hid_t file = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
    if (file < 0)
        fail_msg("%s: H5Fopen for reading failed", path);
    int rank;
    hsize_t dims[3];
    int64_t *step = read_all(file, "/particles/all/position/step", H5T_NATIVE_INT64, &rank, dims);
    double *time = read_all(file, "/particles/all/position/time", H5T_NATIVE_DOUBLE, &rank, dims);
    double *pos = read_all(file, "/particles/all/position/value", H5T_NATIVE_DOUBLE, &rank, dims);
    assert_shape(file, "/particles/all/position/value", 3, (hsize_t)n, NET_NODES, 2);
    assert_shape(file, "/particles/all/position/step", 1, (hsize_t)n, 0, 0);
    assert_shape(file, "/particles/all/position/time", 1, (hsize_t)n, 0, 0);
    double *obs[3];
    const char *obs_names[3] = {"/observables/force/value", "/observables/rg/value",
                                "/observables/energy/value"};
    for (int q = 0; q < 3; q++) {
        obs[q] = read_all(file, obs_names[q], H5T_NATIVE_DOUBLE, &rank, dims);
        assert_shape(file, obs_names[q], 1, (hsize_t)n, 0, 0);
    }
    int *n_on = read_all(file, "/observables/n_on/value", H5T_NATIVE_INT, &rank, dims);
    unsigned char *on =
        read_all(file, "/observables/active_links_on/value", H5T_NATIVE_UCHAR, &rank, dims);
    assert_shape(file, "/observables/active_links_on/value", 2, (hsize_t)n, NET_ACTIVE, 0);
    double *sigma = NULL, *stress3 = NULL;
    if (stress) {
        sigma = read_all(file, "/particles/all/sigma_mean/value", H5T_NATIVE_DOUBLE, &rank, dims);
        assert_shape(file, "/particles/all/sigma_mean/value", 2, (hsize_t)n, NET_NODES, 0);
        stress3 = read_all(file, "/particles/all/stress/value", H5T_NATIVE_DOUBLE, &rank, dims);
        assert_shape(file, "/particles/all/stress/value", 3, (hsize_t)n, NET_NODES, 3);
    } else {
        assert_int_equal(H5Lexists(file, "/particles/all/sigma_mean", H5P_DEFAULT), 0);
        assert_int_equal(H5Lexists(file, "/particles/all/stress", H5P_DEFAULT), 0);
    }
    for (int k = 0; k < n; k++) {
        net_arrays a;
        anet_h5md_frame f = net_frame(k, v[k], &a);
        assert_int_equal(step[k], f.step);
        assert_true(time[k] == f.time);
        assert_true(obs[0][k] == f.force);
        assert_true(obs[1][k] == f.rg);
        assert_true(obs[2][k] == f.energy);
        assert_int_equal(n_on[k], f.n_on);
        for (int j = 0; j < NET_ACTIVE; j++)
            assert_int_equal(on[k * NET_ACTIVE + j], a.on[j]);
        for (int i = 0; i < NET_NODES; i++) {
            assert_true(pos[(k * NET_NODES + i) * 2] == a.x[i]);
            assert_true(pos[(k * NET_NODES + i) * 2 + 1] == a.y[i]);
            if (stress) {
                assert_true(sigma[k * NET_NODES + i] == a.sigma[i]);
                assert_true(stress3[(k * NET_NODES + i) * 3] == a.sxx[i]);
                assert_true(stress3[(k * NET_NODES + i) * 3 + 1] == a.syy[i]);
                assert_true(stress3[(k * NET_NODES + i) * 3 + 2] == a.sxy[i]);
            }
        }
    }
    free(step);
    free(time);
    free(pos);
    for (int q = 0; q < 3; q++)
        free(obs[q]);
    free(n_on);
    free(on);
    free(sigma);
    free(stress3);
    assert_true(H5Fclose(file) >= 0);
    assert_no_open_ids();
}

/* Three frames written and read back: the H5MD metadata, the network, the
 * series, their chunking and hard links. */
static void test_create_and_read(void **state)
{
    (void)state;
    const char *path = tmp_path("three.h5");
    write_file(path, 3, 1);
    const int v[3] = {0, 0, 0};
    assert_frames(path, 3, v, 1);

    hid_t file = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
    assert_true(file >= 0);
    /* /h5md */
    int version[2] = {0, 0};
    hid_t a = H5Aopen_by_name(file, "/h5md", "version", H5P_DEFAULT, H5P_DEFAULT);
    assert_true(a >= 0);
    hid_t s = H5Aget_space(a);
    hsize_t n2 = 0;
    assert_int_equal(H5Sget_simple_extent_ndims(s), 1);
    H5Sget_simple_extent_dims(s, &n2, NULL);
    assert_int_equal(n2, 2);
    hid_t t = H5Aget_type(a);
    assert_int_equal(H5Tget_class(t), H5T_INTEGER);
    assert_true(H5Aread(a, H5T_NATIVE_INT, version) >= 0);
    H5Tclose(t);
    H5Sclose(s);
    H5Aclose(a);
    assert_int_equal(version[0], 1);
    assert_int_equal(version[1], 1);
    const char *user = getenv("USER");
    assert_attr_string(file, "/h5md/author", "name",
                       user != NULL && user[0] != '\0' ? user : "unknown");
    assert_attr_string(file, "/h5md/creator", "name", "anet");
    assert_attr_string(file, "/h5md/creator", "version", "9.8.7-test");

    /* the box */
    int dim = 0;
    a = H5Aopen_by_name(file, "/particles/all/box", "dimension", H5P_DEFAULT, H5P_DEFAULT);
    assert_true(a >= 0 && H5Aread(a, H5T_NATIVE_INT, &dim) >= 0);
    H5Aclose(a);
    assert_int_equal(dim, 2);
    a = H5Aopen_by_name(file, "/particles/all/box", "boundary", H5P_DEFAULT, H5P_DEFAULT);
    assert_true(a >= 0);
    t = H5Aget_type(a);
    assert_int_equal(H5Tget_class(t), H5T_STRING);
    assert_int_equal(H5Tis_variable_str(t), 0);
    size_t len = H5Tget_size(t);
    char boundary[2][16];
    assert_true(len < sizeof boundary[0]);
    char raw[32] = "";
    assert_true(H5Aread(a, t, raw) >= 0);
    for (int k = 0; k < 2; k++) {
        memcpy(boundary[k], raw + k * len, len);
        boundary[k][len] = '\0';
        assert_string_equal(boundary[k], "none");
    }
    H5Tclose(t);
    H5Aclose(a);

    /* the network */
    int rank;
    hsize_t dims[3];
    int *bonds = read_all(file, "/connectivity/bonds", H5T_NATIVE_INT, &rank, dims);
    assert_shape(file, "/connectivity/bonds", 2, NET_BONDS, 2, 0);
    for (int k = 0; k < NET_BONDS; k++) {
        assert_int_equal(bonds[2 * k], net_bond_a[k]);
        assert_int_equal(bonds[2 * k + 1], net_bond_b[k]);
    }
    free(bonds);
    int *links = read_all(file, "/connectivity/active_links", H5T_NATIVE_INT, &rank, dims);
    assert_shape(file, "/connectivity/active_links", 2, NET_ACTIVE, 2, 0);
    for (int k = 0; k < NET_ACTIVE; k++) {
        assert_int_equal(links[2 * k], net_active_a[k]);
        assert_int_equal(links[2 * k + 1], net_active_b[k]);
    }
    free(links);
    unsigned char *active = read_all(file, "/particles/all/active", H5T_NATIVE_UCHAR, &rank, dims);
    assert_shape(file, "/particles/all/active", 1, NET_NODES, 0, 0);
    assert_memory_equal(active, net_node_active, NET_NODES);
    free(active);
    const char *tuples[2] = {"/connectivity/bonds", "/connectivity/active_links"};
    for (int k = 0; k < 2; k++) {
        hobj_ref_t ref;
        a = H5Aopen_by_name(file, tuples[k], "particles_group", H5P_DEFAULT, H5P_DEFAULT);
        assert_true(a >= 0 && H5Aread(a, H5T_STD_REF_OBJ, &ref) >= 0);
        H5Aclose(a);
        hid_t g = H5Rdereference2(file, H5P_DEFAULT, H5R_OBJECT, &ref);
        assert_true(g >= 0);
        char name[64] = "";
        H5Iget_name(g, name, sizeof name);
        H5Oclose(g);
        assert_string_equal(name, "/particles/all");
    }

    /* /parameters */
    double dt = 0;
    a = H5Aopen_by_name(file, "/parameters", "dt", H5P_DEFAULT, H5P_DEFAULT);
    assert_true(a >= 0 && H5Aread(a, H5T_NATIVE_DOUBLE, &dt) >= 0);
    H5Aclose(a);
    assert_true(dt == NET_DT);
    hid_t ds = H5Dopen2(file, "/parameters/scene", H5P_DEFAULT);
    assert_true(ds >= 0);
    t = H5Dget_type(ds);
    char scene[256] = "";
    assert_true(H5Tget_size(t) < sizeof scene);
    assert_true(H5Dread(ds, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, scene) >= 0);
    H5Tclose(t);
    H5Dclose(ds);
    assert_string_equal(scene, net_desc(1).scene_text);

    /* one frame per chunk, shuffled and deflated */
    ds = H5Dopen2(file, "/particles/all/position/value", H5P_DEFAULT);
    hid_t dcpl = H5Dget_create_plist(ds);
    hsize_t chunk[3];
    assert_int_equal(H5Pget_layout(dcpl), H5D_CHUNKED);
    assert_int_equal(H5Pget_chunk(dcpl, 3, chunk), 3);
    assert_int_equal(chunk[0], 1);
    assert_int_equal(chunk[1], NET_NODES);
    assert_int_equal(chunk[2], 2);
    assert_int_equal(H5Pget_nfilters(dcpl), 2);
    unsigned flags, cd[4];
    size_t ncd = 4;
    assert_int_equal(H5Pget_filter2(dcpl, 0, &flags, &ncd, cd, 0, NULL, NULL), H5Z_FILTER_SHUFFLE);
    ncd = 4;
    assert_int_equal(H5Pget_filter2(dcpl, 1, &flags, &ncd, cd, 0, NULL, NULL), H5Z_FILTER_DEFLATE);
    H5Pclose(dcpl);
    hid_t space = H5Dget_space(ds);
    hsize_t max[3];
    H5Sget_simple_extent_dims(space, dims, max);
    assert_true(max[0] == H5S_UNLIMITED);
    H5Sclose(space);
    H5Dclose(ds);

    /* every element's step and time are position's */
    const char *elements[] = {"/particles/all/sigma_mean",   "/particles/all/stress",
                              "/observables/force",          "/observables/rg",
                              "/observables/energy",         "/observables/n_on",
                              "/observables/active_links_on"};
    unsigned rc_step, rc_time;
    haddr_t step_addr = object_addr(file, "/particles/all/position/step", &rc_step);
    haddr_t time_addr = object_addr(file, "/particles/all/position/time", &rc_time);
    assert_int_equal(rc_step, 8);
    assert_int_equal(rc_time, 8);
    for (size_t k = 0; k < sizeof elements / sizeof elements[0]; k++) {
        char p[128];
        snprintf(p, sizeof p, "%s/step", elements[k]);
        assert_true(object_addr(file, p, NULL) == step_addr);
        snprintf(p, sizeof p, "%s/time", elements[k]);
        assert_true(object_addr(file, p, NULL) == time_addr);
    }
    assert_true(H5Fclose(file) >= 0);
    assert_no_open_ids();
}

/* Resumed keeping 2 of 3 frames, a new third appended; resumed keeping all
 * and one more appended. */
static void test_resume_keeps_frames(void **state)
{
    (void)state;
    const char *path = tmp_path("resume.h5");
    write_file(path, 3, 1);
    anet_h5md_desc d = net_desc(1);
    anet_error err;
    anet_error_reset(&err);
    anet_h5md *h = anet_h5md_resume(path, &d, 2, &err);
    if (h == NULL)
        fail_msg("resume: %s", err.text);
    assert_int_equal(anet_h5md_frames(h), 2);
    net_arrays a;
    anet_h5md_frame f = net_frame(2, 1, &a);
    assert_int_equal(anet_h5md_append(h, &f, &err), ANET_OK);
    assert_int_equal(anet_h5md_frames(h), 3);
    assert_int_equal(anet_h5md_close(h, &err), ANET_OK);
    assert_no_open_ids();
    const int v[4] = {0, 0, 1, 1};
    assert_frames(path, 3, v, 1);

    h = anet_h5md_resume(path, &d, 3, &err);
    if (h == NULL)
        fail_msg("resume: %s", err.text);
    /* a step not after the last kept one is refused */
    f = net_frame(2, 1, &a);
    assert_int_equal(anet_h5md_append(h, &f, &err), ANET_EINPUT);
    assert_non_null(strstr(err.text, "not after the last frame's 20"));
    anet_error_reset(&err);
    f = net_frame(3, 1, &a);
    assert_int_equal(anet_h5md_append(h, &f, &err), ANET_OK);
    assert_int_equal(anet_h5md_close(h, &err), ANET_OK);
    assert_frames(path, 4, v, 1);
    scratch_assert_no_temporaries(tmpdir);
}

/* Keeping more frames than the file holds is refused, the file untouched. */
static void test_resume_refuses_more_frames(void **state)
{
    (void)state;
    const char *path = tmp_path("short.h5");
    write_file(path, 3, 1);
    anet_h5md_desc d = net_desc(1);
    anet_error err;
    anet_error_reset(&err);
    assert_null(anet_h5md_resume(path, &d, 4, &err));
    assert_int_equal(err.status, ANET_EINPUT);
    assert_non_null(strstr(err.text, "short.h5: holds 3 whole frames, fewer than the 4 to keep"));
    assert_no_open_ids();
    const int v[3] = {0, 0, 0};
    assert_frames(path, 3, v, 1);
}

/* A file of another layout (nodes, stress, bonds, active nodes), not
 * anet's, not HDF5, or missing is refused with a message that says so. */
static void test_resume_refuses_other_layout(void **state)
{
    (void)state;
    const char *path = tmp_path("layout.h5");
    write_file(path, 2, 1);
    static const struct {
        const char *change;
        const char *message;
    } cases[] = {
        {"nodes", "layout.h5: a trajectory of 6 nodes, this run has 7: another network"},
        {"stress", "layout.h5: written with per-node stress, this run has not"},
        {"bonds", "layout.h5: holds 9 bonds, this run has 8: another network"},
        {"bond", "layout.h5: its bonds are not this run's: another network"},
        {"active", "layout.h5: its active nodes are not this run's"},
    };
    int bond_b[NET_BONDS];
    unsigned char node_active[NET_NODES + 1];
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        anet_h5md_desc d = net_desc(1);
        memcpy(bond_b, net_bond_b, sizeof bond_b);
        memcpy(node_active, net_node_active, NET_NODES);
        node_active[NET_NODES] = 0;
        d.bond_b = bond_b;
        d.node_active = node_active;
        if (strcmp(cases[k].change, "nodes") == 0)
            d.n_nodes = NET_NODES + 1;
        else if (strcmp(cases[k].change, "stress") == 0)
            d.stress = 0;
        else if (strcmp(cases[k].change, "bonds") == 0)
            d.n_bonds = NET_BONDS - 1;
        else if (strcmp(cases[k].change, "bond") == 0)
            bond_b[4] = 5;
        else
            node_active[3] = 1;
        anet_error err;
        anet_error_reset(&err);
        assert_null(anet_h5md_resume(path, &d, 1, &err));
        assert_int_equal(err.status, ANET_EINPUT);
        if (strstr(err.text, cases[k].message) == NULL)
            fail_msg("%s: got '%s', expected '%s'", cases[k].change, err.text, cases[k].message);
        assert_no_open_ids();
    }
    const int v[2] = {0, 0};
    assert_frames(path, 2, v, 1);

    /* an HDF5 file of something else */
    const char *other = tmp_path("other.h5");
    hid_t file = H5Fcreate(other, H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    assert_true(file >= 0);
    hid_t g = H5Gcreate2(file, "/h5md", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    H5Gclose(g);
    H5Fclose(file);
    anet_h5md_desc d = net_desc(1);
    anet_error err;
    anet_error_reset(&err);
    assert_null(anet_h5md_resume(other, &d, 0, &err));
    assert_int_equal(err.status, ANET_EINPUT);
    assert_non_null(strstr(err.text, "other.h5: not an H5MD trajectory anet wrote"));
    /* not HDF5 at all; missing */
    const char *text = tmp_path("text.h5");
    FILE *fp = fopen(text, "w");
    assert_non_null(fp);
    fputs("not hdf5\n", fp);
    fclose(fp);
    anet_error_reset(&err);
    assert_null(anet_h5md_resume(text, &d, 0, &err));
    assert_int_equal(err.status, ANET_EIO);
    assert_non_null(strstr(err.text, "text.h5: cannot reopen to resume: "));
    anet_error_reset(&err);
    assert_null(anet_h5md_resume(tmp_path("missing.h5"), &d, 0, &err));
    assert_int_equal(err.status, ANET_EIO);
    assert_non_null(strstr(err.text, "missing.h5: cannot reopen to resume: No such file"));
    assert_no_open_ids();
    scratch_assert_no_temporaries(tmpdir);
}

/* A child writes n frames and kills itself (SIGKILL) before closing. */
static void write_killed(const char *path, int n)
{
    fflush(NULL);
    pid_t pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        anet_h5md_desc d = net_desc(1);
        anet_h5md *h = anet_h5md_create(path, &d, NULL);
        for (int k = 0; h != NULL && k < n; k++) {
            net_arrays a;
            anet_h5md_frame f = net_frame(k, 0, &a);
            if (anet_h5md_append(h, &f, NULL) != ANET_OK)
                _exit(3);
        }
        if (h != NULL)
            raise(SIGKILL);
        _exit(2);
    }
    int status;
    assert_int_equal(waitpid(pid, &status, 0), pid);
    assert_true(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL);
}

/* A writer killed between appends: HDF5 refuses a plain open (its status
 * flags), SWMR readers see every frame, and resume rebuilds it keeping the
 * frames asked for. */
static void test_resume_killed_writer(void **state)
{
    (void)state;
    const char *path = tmp_path("killed.h5");
    write_killed(path, 3);
    assert_true(H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT) < 0);
    hid_t file = H5Fopen(path, H5F_ACC_RDONLY | H5F_ACC_SWMR_READ, H5P_DEFAULT);
    assert_true(file >= 0);
    assert_shape(file, "/particles/all/position/value", 3, 3, NET_NODES, 2);
    assert_shape(file, "/observables/active_links_on/value", 2, 3, NET_ACTIVE, 0);
    H5Fclose(file);

    anet_h5md_desc d = net_desc(1);
    anet_error err;
    anet_error_reset(&err);
    assert_null(anet_h5md_resume(path, &d, 4, &err));
    assert_int_equal(err.status, ANET_EINPUT);
    assert_non_null(strstr(err.text, "holds 3 whole frames, fewer than the 4 to keep"));
    d.n_nodes = 5;
    anet_error_reset(&err);
    assert_null(anet_h5md_resume(path, &d, 1, &err));
    assert_int_equal(err.status, ANET_EINPUT);
    d = net_desc(1);
    assert_no_open_ids();
    scratch_assert_no_temporaries(tmpdir);

    anet_error_reset(&err);
    anet_h5md *h = anet_h5md_resume(path, &d, 2, &err);
    if (h == NULL)
        fail_msg("resume: %s", err.text);
    assert_int_equal(anet_h5md_frames(h), 2);
    net_arrays a;
    anet_h5md_frame f = net_frame(2, 1, &a);
    assert_int_equal(anet_h5md_append(h, &f, &err), ANET_OK);
    assert_int_equal(anet_h5md_close(h, &err), ANET_OK);
    const int v[3] = {0, 0, 1};
    assert_frames(path, 3, v, 1);
    scratch_assert_no_temporaries(tmpdir);

    /* killed again after resuming it: keeping every frame */
    write_killed(path, 2);
    h = anet_h5md_resume(path, &d, 2, &err);
    if (h == NULL)
        fail_msg("resume: %s", err.text);
    f = net_frame(2, 1, &a);
    assert_int_equal(anet_h5md_append(h, &f, &err), ANET_OK);
    assert_int_equal(anet_h5md_close(h, &err), ANET_OK);
    assert_frames(path, 3, v, 1);
    scratch_assert_no_temporaries(tmpdir);
}

/* Without stress and without active links: no such series; resumable. */
static void test_no_stress_no_links(void **state)
{
    (void)state;
    const char *path = tmp_path("plain.h5");
    anet_h5md_desc d = net_desc(0);
    d.n_active = 0;
    anet_error err;
    anet_error_reset(&err);
    anet_h5md *h = anet_h5md_create(path, &d, &err);
    if (h == NULL)
        fail_msg("create: %s", err.text);
    net_arrays a;
    anet_h5md_frame f = net_frame(0, 0, &a);
    f.on = NULL;
    f.sigma_mean = f.sxx = f.syy = f.sxy = NULL;
    assert_int_equal(anet_h5md_append(h, &f, &err), ANET_OK);
    assert_int_equal(anet_h5md_close(h, &err), ANET_OK);
    h = anet_h5md_resume(path, &d, 1, &err);
    if (h == NULL)
        fail_msg("resume: %s", err.text);
    f = net_frame(1, 0, &a);
    assert_int_equal(anet_h5md_append(h, &f, &err), ANET_OK);
    assert_int_equal(anet_h5md_close(h, &err), ANET_OK);

    hid_t file = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
    assert_true(file >= 0);
    assert_shape(file, "/particles/all/position/value", 3, 2, NET_NODES, 2);
    assert_shape(file, "/connectivity/active_links", 2, 0, 2, 0);
    assert_int_equal(H5Lexists(file, "/particles/all/stress", H5P_DEFAULT), 0);
    assert_int_equal(H5Lexists(file, "/particles/all/sigma_mean", H5P_DEFAULT), 0);
    assert_int_equal(H5Lexists(file, "/observables/active_links_on", H5P_DEFAULT), 0);
    H5Fclose(file);
    assert_no_open_ids();

    /* the stress file's description does not fit */
    d = net_desc(1);
    anet_error_reset(&err);
    assert_null(anet_h5md_resume(path, &d, 1, &err));
    assert_int_equal(err.status, ANET_EINPUT);
    assert_no_open_ids();
}

/* Failures: a folder that does not exist, a description that does not
 * hold together, a frame without its arrays, close(NULL). */
/* anet_h5md_read gives back every frame as written (with or without
 * stress in the file), of a killed writer's file too, and the reader
 * refuses another network, a frame beyond the last and appends. */
static void test_reader(void **state)
{
    (void)state;
    anet_error err;
    for (int stress = 0; stress <= 1; stress++) {
        const char *path = tmp_path(stress ? "read_stress.h5" : "read.h5");
        write_file(path, 4, stress);
        anet_h5md_desc d = net_desc(!stress); /* the stress flag is not looked at */
        anet_error_reset(&err);
        anet_h5md *h = anet_h5md_open_read(path, &d, &err);
        if (h == NULL)
            fail_msg("open_read: %s", err.text);
        assert_int_equal(anet_h5md_frames(h), 4);
        for (int k = 3; k >= 0; k--) { /* in any order */
            net_arrays a;
            anet_h5md_frame want = net_frame(k, 0, &a), got;
            assert_int_equal(anet_h5md_read(h, k, &got, &err), ANET_OK);
            assert_int_equal(got.step, want.step);
            assert_true(got.time == want.time && got.force == want.force);
            assert_true(got.rg == want.rg && got.energy == want.energy);
            assert_int_equal(got.n_on, want.n_on);
            assert_null(got.sigma_mean);
            for (int i = 0; i < NET_NODES; i++)
                assert_true(got.x[i] == a.x[i] && got.y[i] == a.y[i]);
            assert_memory_equal(got.on, a.on, NET_ACTIVE);
        }
        anet_h5md_frame f;
        anet_error_reset(&err);
        assert_int_equal(anet_h5md_read(h, 4, &f, &err), ANET_EINPUT);
        assert_non_null(strstr(err.text, "no frame 4 (it holds 4)"));
        net_arrays a;
        anet_h5md_frame w = net_frame(9, 0, &a);
        anet_error_reset(&err);
        assert_int_equal(anet_h5md_append(h, &w, &err), ANET_EIO);
        assert_int_equal(anet_h5md_close(h, &err), ANET_OK);
        assert_no_open_ids();

        /* another network: an active link moved */
        d = net_desc(stress);
        int moved[NET_ACTIVE];
        memcpy(moved, d.active_b, sizeof moved);
        moved[0] = moved[0] == d.active_a[0] + 1 ? d.active_a[0] + 2 : d.active_a[0] + 1;
        d.active_b = moved;
        anet_error_reset(&err);
        assert_null(anet_h5md_open_read(path, &d, &err));
        assert_int_equal(err.status, ANET_EINPUT);
        assert_non_null(strstr(err.text, "another network"));
        assert_no_open_ids();
    }
    /* a killed writer's file: its whole frames */
    const char *killed = tmp_path("read_killed.h5");
    write_killed(killed, 3);
    anet_h5md_desc d = net_desc(1);
    anet_error_reset(&err);
    anet_h5md *h = anet_h5md_open_read(killed, &d, &err);
    if (h == NULL)
        fail_msg("open_read of a killed writer's file: %s", err.text);
    assert_int_equal(anet_h5md_frames(h), 3);
    net_arrays a;
    anet_h5md_frame want = net_frame(2, 0, &a), got;
    assert_int_equal(anet_h5md_read(h, 2, &got, &err), ANET_OK);
    assert_int_equal(got.step, want.step);
    assert_true(got.x[NET_NODES - 1] == a.x[NET_NODES - 1]);
    assert_int_equal(anet_h5md_close(h, &err), ANET_OK);
    /* not HDF5; missing */
    const char *text = tmp_path("not.h5");
    FILE *f = fopen(text, "w");
    assert_non_null(f);
    fputs("hello\n", f);
    fclose(f);
    anet_error_reset(&err);
    assert_null(anet_h5md_open_read(text, &d, &err));
    assert_int_equal(err.status, ANET_EINPUT);
    assert_non_null(strstr(err.text, "cannot open as an H5MD trajectory"));
    anet_error_reset(&err);
    assert_null(anet_h5md_open_read(tmp_path("none.h5"), &d, &err));
    assert_int_equal(err.status, ANET_EIO);
    assert_non_null(strstr(err.text, "No such file"));
    assert_no_open_ids();
}

static void test_failures(void **state)
{
    (void)state;
    anet_h5md_desc d = net_desc(1);
    anet_error err;
    anet_error_reset(&err);
    const char *nowhere = tmp_path("no/such/folder/x.h5");
    assert_null(anet_h5md_create(nowhere, &d, &err));
    assert_int_equal(err.status, ANET_EIO);
    assert_non_null(strstr(err.text, "/no/such/folder/x.h5: cannot create: "));
    assert_no_open_ids();

    int bad_b[NET_BONDS];
    memcpy(bad_b, net_bond_b, sizeof bad_b);
    bad_b[2] = NET_NODES;
    d.bond_b = bad_b;
    anet_error_reset(&err);
    const char *path = tmp_path("bad.h5");
    assert_null(anet_h5md_create(path, &d, &err));
    assert_int_equal(err.status, ANET_EINPUT);
    assert_non_null(strstr(err.text, "bad.h5: bond 2 joins nodes 3 and 6, of 6"));
    assert_false(file_exists(path));

    d = net_desc(1);
    anet_error_reset(&err);
    anet_h5md *h = anet_h5md_create(path, &d, &err);
    assert_non_null(h);
    net_arrays a;
    anet_h5md_frame f = net_frame(0, 0, &a);
    f.sxy = NULL;
    assert_int_equal(anet_h5md_append(h, &f, &err), ANET_EINPUT);
    assert_non_null(strstr(err.text, "bad.h5: frame 0 lacks an array"));
    assert_int_equal(anet_h5md_frames(h), 0);
    anet_error_reset(&err);
    f = net_frame(0, 0, &a);
    assert_int_equal(anet_h5md_append(h, &f, &err), ANET_OK);
    assert_int_equal(anet_h5md_close(h, &err), ANET_OK);
    assert_int_equal(anet_h5md_close(NULL, &err), ANET_OK);
    const int v[1] = {0};
    assert_frames(path, 1, v, 1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_create_and_read),
        cmocka_unit_test(test_resume_keeps_frames),
        cmocka_unit_test(test_resume_refuses_more_frames),
        cmocka_unit_test(test_resume_refuses_other_layout),
        cmocka_unit_test(test_resume_killed_writer),
        cmocka_unit_test(test_no_stress_no_links),
        cmocka_unit_test(test_reader),
        cmocka_unit_test(test_failures),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
