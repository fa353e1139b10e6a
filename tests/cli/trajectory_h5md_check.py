"""trajectory_h5md_check.py ANET WORKDIR: outputs.trajectory in H5MD, read
with h5py (Debian's python3-h5py), the field's own reader, not ours.

- The tiny sheet (12 x 12, two stages, 35 time units) writes t.h5 every 5
  time units with the stress: the H5MD 1.1 groups and attributes (h5md
  version [1, 1], author and creator names, the box's dimension 2 and
  boundary none, position's step and time, each element's step and time
  the same objects as position's), 8 frames at t = 0, 5, ..., 35; at the
  state's times the positions equal state.csv's to its 15 digits, sigma_mean
  to its 12, the active links' states its links file's; rg equals
  observables.csv's; the bonds are the state's links file's kept bonds.
- A run stopped by SIGINT, resumed with --resume, and one killed with
  SIGKILL (its file read meanwhile by h5py in SWMR mode, every frame
  whole), resumed: the same datasets as the straight run's, value for
  value.
"""
import csv
import os
import shutil
import signal
import subprocess
import sys
import time

import h5py
import numpy as np

anet, work = sys.argv[1], sys.argv[2]
here = os.path.dirname(os.path.abspath(__file__))
scene = os.path.join(here, "tiny.scene")
TRAJ = "outputs.trajectory={ file = \"t.h5\"; every = 5.0; stress = true; }"


def fail(msg):
    print("trajectory_h5md_check.py: " + msg, file=sys.stderr)
    sys.exit(1)


def args(outdir, *sets):
    a = [anet, "run", scene, "-o", outdir, "--quiet"]
    for s in sets:
        a += ["--set", s]
    return a


def rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
d = os.path.join(work, "straight")
r = subprocess.run(args(d, TRAJ, 'outputs.state.at=(5.0, 20.0, "end")',
                        "outputs.observables.every=2.5"), capture_output=True, text=True)
if r.returncode != 0:
    fail("the run failed: " + r.stderr)
f = h5py.File(os.path.join(d, "t.h5"), "r")
if list(f["h5md"].attrs["version"]) != [1, 1]:
    fail("h5md/version is %s" % f["h5md"].attrs["version"])
if f["h5md/creator"].attrs["name"] != b"anet" or "name" not in f["h5md/author"].attrs:
    fail("h5md/creator or author")
box = f["particles/all/box"]
if box.attrs["dimension"] != 2 or [b.decode() for b in box.attrs["boundary"]] != ["none", "none"]:
    fail("the box: %s %s" % (box.attrs["dimension"], box.attrs["boundary"]))
pos = f["particles/all/position"]
if pos["value"].shape != (8, 144, 2):
    fail("position/value has shape %s" % (pos["value"].shape,))
if list(pos["time"][:]) != [5.0 * k for k in range(8)] or list(pos["step"][:]) != [500 * k for k in range(8)]:
    fail("position's time %s, step %s" % (pos["time"][:], pos["step"][:]))
for e in ("particles/all/sigma_mean", "particles/all/stress", "observables/rg", "observables/force",
          "observables/active_links_on"):
    if f[e + "/step"].id != pos["step"].id or f[e + "/time"].id != pos["time"].id:
        fail("%s's step and time are not position's" % e)

nodes = rows(os.path.join(d, "state.csv"))
links = rows(os.path.join(d, "state_links.csv"))
on = f["observables/active_links_on/value"]
pairs = [tuple(p) for p in f["connectivity/active_links"][:]]
for t, k in ((5.0, 1), (20.0, 4), (35.0, 7)):
    at = [q for q in nodes if float(q["t"]) == t]
    x = pos["value"][k]
    sm = f["particles/all/sigma_mean/value"][k]
    for q in at:
        i = int(q["node"])
        if ("%.15g" % x[i, 0], "%.15g" % x[i, 1]) != (q["x"], q["y"]):
            fail("t = %g, node %d: (%r, %r), state.csv (%s, %s)" % (t, i, x[i, 0], x[i, 1], q["x"], q["y"]))
        if "%.12g" % sm[i] != q["sigma_mean"]:
            fail("t = %g, node %d: sigma_mean %r, state.csv %s" % (t, i, sm[i], q["sigma_mean"]))
    act = [(int(q["a"]), int(q["b"]), int(q["on"])) for q in links if float(q["t"]) == t and q["active"] == "1"]
    if [(a, b) for a, b, _ in act] != pairs or [o for _, _, o in act] != list(on[k]):
        fail("t = %g: the active links' states differ from state_links.csv's" % t)
obs = {float(q["t"]): q["rg"] for q in rows(os.path.join(d, "observables.csv"))}
for k, t in enumerate(pos["time"][:]):  # observables.csv prints 12 digits
    if "%.12g" % f["observables/rg/value"][k] != obs[t]:
        fail("t = %g: rg %r, observables.csv %r" % (t, f["observables/rg/value"][k], obs[t]))
kept = [(int(q["a"]), int(q["b"])) for q in links if float(q["t"]) == 5.0]
if [tuple(p) for p in f["connectivity/bonds"][:]] != kept:
    fail("connectivity/bonds differ from state_links.csv's bonds")
print("H5MD layout, 8 frames; positions, sigma_mean, link states as state.csv's; rg as observables.csv's")


def datasets(path):
    out = {}
    with h5py.File(path, "r") as g:
        g.visititems(lambda name, o: out.__setitem__(name, o[()]) if isinstance(o, h5py.Dataset) else None)
    return out


want = datasets(os.path.join(d, "t.h5"))
LONG = "protocol=({ time = 3000.0; average_from = 10.0; })"
ref = os.path.join(work, "long")
r = subprocess.run(args(ref, LONG, TRAJ, "outputs.checkpoint.every=50.0", 'outputs.state.at=("end")'),
                   capture_output=True, text=True)
if r.returncode != 0:
    fail("the long run failed: " + r.stderr)
want = datasets(os.path.join(ref, "t.h5"))


def stop(outdir, sig):
    p = subprocess.Popen(args(outdir, LONG, TRAJ, "outputs.checkpoint.every=50.0",
                              'outputs.state.at=("end")'), stderr=subprocess.DEVNULL)
    ck = os.path.join(outdir, "checkpoint", "state.anet")
    for _ in range(600):
        if os.path.exists(ck):
            break
        time.sleep(0.02)
    time.sleep(0.2)
    p.send_signal(sig)
    return p.wait()


def same(outdir, how):
    got = datasets(os.path.join(outdir, "t.h5"))
    for name, v in want.items():
        if name not in got or not np.array_equal(np.asarray(got[name]), np.asarray(v)):
            fail("%s: %s differs from the straight run's" % (how, name))
    print("%s, resumed: every dataset as the straight run's (%d frames)"
          % (how, len(want["particles/all/position/value"])))


for sig, want_rc, how in ((signal.SIGINT, 130, "stopped by SIGINT"), (signal.SIGKILL, -9, "killed")):
    out = os.path.join(work, "sig%d" % sig)
    rc = stop(out, sig)
    if rc == 0:
        print("(%s came after the run ended: nothing to check)" % how)
        continue
    if rc != want_rc:
        fail("%s: exit %d" % (how, rc))
    with h5py.File(os.path.join(out, "t.h5"), "r", swmr=True) as g:
        n = g["particles/all/position/step"].shape[0]
        if g["particles/all/position/value"].shape[0] < n or n < 1:
            fail("%s: %d frames and %d positions" % (how, n, g["particles/all/position/value"].shape[0]))
        for k in range(n):
            if not np.array_equal(g["particles/all/position/value"][k], want["particles/all/position/value"][k]):
                fail("%s: frame %d read in SWMR mode is not the straight run's" % (how, k))
    r = subprocess.run([anet, "run", "--resume", out, "--quiet"], capture_output=True, text=True)
    if r.returncode != 0:
        fail("%s: --resume: %s" % (how, r.stderr))
    same(out, how)
print("trajectory_h5md_check.py: all checks passed")
