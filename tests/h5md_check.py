#!/usr/bin/env python3
"""h5md_check.py WRITER DIR [H5CLEAR [H5DUMP]]

Reads the H5MD trajectories of src/io/h5md with h5py, independently of the
C code: WRITER is tests/h5md_writer (the made-up network of
tests/h5md_net.h, whose frame formula is repeated here), DIR a scratch
folder, H5CLEAR and H5DUMP the HDF5 tools (hdf5-tools; "" or absent: those
checks are skipped).

1. A finished file: the H5MD metadata (h5md/version [1, 1], author and
   creator names, the box), the shapes, step and time increasing and hard
   linked, the network, and every value as written.
2. A writer appending slowly, read meanwhile in SWMR mode: the frame count
   grows and every frame seen is whole.
3. A writer killed (SIGKILL) between appends: SWMR readers see every frame
   appended before the kill; what plain readers, h5dump and `h5clear -s`
   make of the file; and a resume (anet_h5md_resume) that keeps 3 frames
   and appends 3 more, after which the file is an ordinary closed one.
Exit 0 when every check holds, 1 otherwise.
"""
import os
import shutil
import signal
import subprocess
import sys
import time

import h5py
import numpy as np

N, NA, DT = 6, 3, 0.25
BONDS = [(0, 1), (1, 2), (3, 4), (4, 5), (0, 3), (1, 4), (2, 5), (1, 3), (2, 4)]
ACTIVE = [(1, 4), (2, 4), (0, 1)]
NODE_ACTIVE = [1, 1, 1, 0, 1, 0]
POS = "particles/all/position"
# the series and the frame field each holds
SERIES = {
    POS + "/value": "position",
    "particles/all/sigma_mean/value": "sigma_mean",
    "particles/all/stress/value": "stress",
    "observables/active_links_on/value": "on",
    "observables/force/value": "force",
    "observables/rg/value": "rg",
    "observables/energy/value": "energy",
    "observables/n_on/value": "n_on",
    POS + "/time": "time",
    POS + "/step": "step",
}
ELEMENTS = ["particles/all/sigma_mean", "particles/all/stress", "observables/force",
            "observables/rg", "observables/energy", "observables/n_on",
            "observables/active_links_on"]


class Failed(Exception):
    pass


def check(cond, what):
    if not cond:
        raise Failed(what)


def text(v):
    return v.decode() if isinstance(v, bytes) else str(v)


def frame(k, v):
    """Frame k of variant v, as tests/h5md_net.h computes it."""
    i = np.arange(N, dtype=float)
    sigma = 0.125 * (i + 1) * (k + 1) + v
    on = np.array([(j + k + v) % 2 for j in range(NA)], dtype=np.uint8)
    return {
        "step": 10 * k, "time": 10 * k * DT,
        "force": 1.5 + k + v, "rg": 2.0 + 0.5 * k + v, "energy": -0.25 * k - v,
        "n_on": int(on.sum()), "on": on,
        "position": np.stack([i + 0.25 * k + 1000.0 * v, -i + 0.5 * k - 1000.0 * v], axis=1),
        "sigma_mean": sigma,
        "stress": np.stack([sigma + 1, sigma - 1, 0.5 * i - k + v], axis=1),
    }


def fixed_string_attr(obj, name):
    """The value of a fixed-length string attribute (refusing any other)."""
    tid = obj.attrs.get_id(name).get_type()
    check(isinstance(tid, h5py.h5t.TypeStringID) and not tid.is_variable_str(),
          "%s@%s: not a fixed-length string" % (obj.name, name))
    return obj.attrs[name]


def check_structure(f, n):
    """The H5MD metadata, the network and the shapes of a file of n frames."""
    version = f["h5md"].attrs["version"]
    check(version.shape == (2,) and version.dtype.kind in "iu" and list(version) == [1, 1],
          "h5md/version is %r, not [1, 1]" % (version,))
    author = text(fixed_string_attr(f["h5md/author"], "name"))
    check(author == (os.environ.get("USER") or "unknown"), "author name %r" % author)
    check(text(fixed_string_attr(f["h5md/creator"], "name")) == "anet", "creator name")
    check(text(fixed_string_attr(f["h5md/creator"], "version")) == "9.8.7-test",
          "creator version")
    box = f["particles/all/box"]
    check(int(box.attrs["dimension"]) == 2, "box dimension")
    boundary = box.attrs["boundary"]
    tid = box.attrs.get_id("boundary").get_type()
    check(isinstance(tid, h5py.h5t.TypeStringID) and not tid.is_variable_str(),
          "box boundary: not fixed-length strings")
    check([text(b) for b in boundary] == ["none", "none"], "box boundary %r" % (boundary,))

    shapes = {POS + "/value": (n, N, 2), POS + "/step": (n,), POS + "/time": (n,),
              "particles/all/sigma_mean/value": (n, N),
              "particles/all/stress/value": (n, N, 3),
              "observables/active_links_on/value": (n, NA)}
    for path in SERIES:
        want = shapes.get(path, (n,))
        check(f[path].shape == want, "%s has shape %r, not %r" % (path, f[path].shape, want))
        check(f[path].maxshape[0] is None, "%s is not unlimited in frames" % path)
    check(f[POS + "/step"].dtype.kind == "i", "step is not an integer")
    check(f[POS + "/time"].dtype.kind == "f", "time is not a float")
    check(f["observables/active_links_on/value"].dtype == np.uint8, "on is not 8-bit")
    check(f[POS + "/value"].chunks == (1, N, 2), "position chunks %r" % (f[POS + "/value"].chunks,))
    check(f[POS + "/value"].compression == "gzip" and f[POS + "/value"].shuffle,
          "position is not shuffled and deflated")
    step, t = f[POS + "/step"][:], f[POS + "/time"][:]
    check(np.all(np.diff(step) > 0), "step does not increase: %r" % step)
    check(np.all(np.diff(t) >= 0), "time does not increase: %r" % t)
    pos_step, pos_time = f[POS + "/step"], f[POS + "/time"]
    for e in ELEMENTS:
        for name, target in (("step", pos_step), ("time", pos_time)):
            other = f[e + "/" + name]
            check(h5py.h5o.get_info(other.id).addr == h5py.h5o.get_info(target.id).addr,
                  "%s/%s is not a hard link to position's" % (e, name))

    check(f["connectivity/bonds"][:].tolist() == [list(b) for b in BONDS], "bonds")
    check(f["connectivity/active_links"][:].tolist() == [list(b) for b in ACTIVE], "active links")
    for name in ("connectivity/bonds", "connectivity/active_links"):
        ref = f[name].attrs["particles_group"]
        check(isinstance(ref, h5py.Reference) and f[ref].name == "/particles/all",
              "%s@particles_group does not refer to /particles/all" % name)
    check(f["particles/all/active"][:].tolist() == NODE_ACTIVE, "active nodes")
    check(float(f["parameters"].attrs["dt"]) == DT, "parameters dt")
    check(text(f["parameters/scene"][()]) == "network = { rows = 2; cols = 3; };\n", "scene text")


def check_values(f, n, variants):
    """Rows 0 .. n-1 of every series are frames k of variants[k]."""
    for path, field in SERIES.items():
        rows = f[path][:n]
        for k in range(n):
            want = frame(k, variants[k])[field]
            check(np.array_equal(rows[k], want),
                  "%s frame %d is %r, not %r" % (path, k, rows[k], want))


def writer(*args):
    return subprocess.Popen([WRITER] + [str(a) for a in args], stdout=subprocess.PIPE, text=True)


def finished_file(d):
    path = os.path.join(d, "finished.h5")
    subprocess.run([WRITER, "create", path, "5", "0"], check=True, stdout=subprocess.DEVNULL)
    with h5py.File(path, "r") as f:
        check_structure(f, 5)
        check_values(f, 5, [0] * 5)
    print("ok: a finished file: H5MD metadata, shapes, hard links, values")


def swmr_while_writing(d):
    path = os.path.join(d, "live.h5")
    frames = 12
    w = writer("create", path, frames, 100)
    check(w.stdout.readline().startswith("appended"), "writer did not start")
    seen = []
    with h5py.File(path, "r", libver="latest", swmr=True) as f:
        step = f[POS + "/step"]
        others = [f[p] for p in SERIES if not p.endswith("/step")]
        while True:
            done = w.poll() is not None
            step.refresh()
            n = step.shape[0]  # position/step is appended last
            for ds in others:
                ds.refresh()
                check(ds.shape[0] >= n, "%s has %d rows, step %d" % (ds.name, ds.shape[0], n))
            check_values(f, n, [0] * n)  # every frame seen is whole
            if not seen or seen[-1] != n:
                seen.append(n)
            if done:
                break
            time.sleep(0.04)
        check_structure(f, frames)
    w.stdout.read()
    check(w.wait() == 0, "writer failed")
    check(seen == sorted(seen) and len(seen) >= 4 and seen[-1] == frames,
          "frame counts seen while writing: %r" % seen)
    print("ok: SWMR reader while writing saw frame counts %s, every frame whole" % seen)


def killed_writer(d):
    path = os.path.join(d, "killed.h5")
    w = writer("create", path, 50, 150)
    appended = 0
    while appended < 4:
        line = w.stdout.readline()
        check(line.startswith("appended"), "writer stopped: %r" % line)
        appended = int(line.split()[1])
    os.kill(w.pid, signal.SIGKILL)  # the writer sleeps between appends
    check(w.wait() == -signal.SIGKILL, "writer was not killed")
    for line in w.stdout.read().splitlines():
        if line.startswith("appended"):
            appended = int(line.split()[1])

    # plain readers: refused while the status flags say a writer has it
    try:
        with h5py.File(path, "r") as f:
            plain = "opens it: %d frames" % f[POS + "/step"].shape[0]
            check_values(f, appended, [0] * appended)
    except OSError as e:
        check("open for write" in str(e), "plain open failed otherwise: %s" % e)
        plain = "refuses it (%s)" % str(e).strip()
    print("ok: killed after %d appends; plain h5py %s" % (appended, plain))
    if H5DUMP:
        r = subprocess.run([H5DUMP, "-H", path], capture_output=True, text=True)
        print("ok: h5dump -H exits %d: %s" % (r.returncode, (r.stderr or r.stdout).strip()[:120]))

    with h5py.File(path, "r", swmr=True) as f:
        check_structure(f, appended)
        check_values(f, appended, [0] * appended)
    print("ok: SWMR read of the killed file: all %d frames, whole" % appended)

    if H5CLEAR:
        copy = os.path.join(d, "killed_cleared.h5")
        shutil.copyfile(path, copy)
        subprocess.run([H5CLEAR, "-s", copy], check=True)
        with h5py.File(copy, "r") as f:
            check_structure(f, appended)
            check_values(f, appended, [0] * appended)
        if H5DUMP:
            subprocess.run([H5DUMP, "-H", copy], check=True, stdout=subprocess.DEVNULL)
        print("ok: after h5clear -s a plain reader (h5py%s) reads all %d frames"
              % (", h5dump" if H5DUMP else "", appended))

    # resumed: 3 frames kept, 3 new ones (variant 1)
    r = subprocess.run([WRITER, "resume", path, "3", "6"], capture_output=True, text=True)
    check(r.returncode == 0, "resume failed: %s" % r.stderr)
    with h5py.File(path, "r") as f:
        check_structure(f, 6)
        check_values(f, 6, [0, 0, 0, 1, 1, 1])
    left = [e for e in os.listdir(d) if ".tmp-" in e]
    check(not left, "temporaries left: %r" % left)
    print("ok: resumed keeping 3 frames, 3 appended: a closed file of 6 frames")


def main():
    global WRITER, H5CLEAR, H5DUMP
    if len(sys.argv) < 3:
        print(__doc__, file=sys.stderr)
        return 2
    WRITER, d = sys.argv[1], sys.argv[2]
    H5CLEAR = sys.argv[3] if len(sys.argv) > 3 else ""
    H5DUMP = sys.argv[4] if len(sys.argv) > 4 else ""
    shutil.rmtree(d, ignore_errors=True)
    os.makedirs(d)
    try:
        finished_file(d)
        swmr_while_writing(d)
        killed_writer(d)
    except Failed as e:
        print("h5md_check: FAILED: %s" % e, file=sys.stderr)
        return 1
    shutil.rmtree(d, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
