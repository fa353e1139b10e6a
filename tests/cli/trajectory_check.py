"""trajectory_check.py ANET WORKDIR: outputs.trajectory in extended XYZ,
read with ASE (Debian's python3-ase), the field's own reader, not ours.

The tiny sheet (12 x 12, two stages, 35 time units) writes a trajectory
every 5 time units with the stress, and state.csv at some of those times:
- ase.io.read(..., index=":") gives 8 frames, at t = 0, 5, ..., 35, each
  with its step, force, rg and n_on, and every node's species X, z = 0;
- at the state's times, the positions equal state.csv's to the 15 digits
  it prints (the trajectory prints 17, every double exactly), sigma_mean
  too (12 digits in both: read as the same double), the active flags too; links_on equals the ON column of the
  state's links file for the active links, in the bonds file's order;
- rg equals observables.csv's at the same times;
- the bonds file lists the state's links file's bonds, with the same
  active flags;
- a run stopped by SIGINT midway leaves a trajectory ASE reads, every
  frame whole.
"""
import csv
import os
import shutil
import signal
import subprocess
import sys
import time

import ase.io

anet, work = sys.argv[1], sys.argv[2]
here = os.path.dirname(os.path.abspath(__file__))
scene = os.path.join(here, "tiny.scene")


def fail(msg):
    print("trajectory_check.py: " + msg, file=sys.stderr)
    sys.exit(1)


def run(outdir, *sets, wait=True):
    args = [anet, "run", scene, "-o", outdir, "--quiet"]
    for s in sets:
        args += ["--set", s]
    if wait:
        r = subprocess.run(args, capture_output=True, text=True)
        if r.returncode != 0:
            fail("anet run failed: " + r.stderr)
        return None
    return subprocess.Popen(args, stderr=subprocess.DEVNULL)


def rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


d = os.path.join(work, "traj")
run(d, "outputs.trajectory={ every = 5.0; stress = true; }",
    'outputs.state.at=(5.0, 20.0, "end")', "outputs.observables.every=2.5")
frames = ase.io.read(os.path.join(d, "trajectory.extxyz"), index=":")
if len(frames) != 8:
    fail("%d frames, expected 8 (t = 0, 5, ..., 35)" % len(frames))
for k, a in enumerate(frames):
    if abs(a.info["Time"] - 5.0 * k) > 1e-9 or a.info["step"] != 500 * k:
        fail("frame %d: Time %s, step %s" % (k, a.info["Time"], a.info["step"]))
    if len(a) != 144 or set(a.get_chemical_symbols()) != {"X"} or any(a.positions[:, 2] != 0):
        fail("frame %d: %d nodes, species %s" % (k, len(a), set(a.get_chemical_symbols())))
    for key in ("force", "rg", "energy", "n_on", "links_on"):
        if key not in a.info:
            fail("frame %d: no %s" % (k, key))

# the state at t = 5, 20, 35 against frames 1, 4, 7
nodes = rows(os.path.join(d, "state.csv"))
links = rows(os.path.join(d, "state_links.csv"))
bonds = rows(os.path.join(d, "trajectory_bonds.csv"))
active = [b for b in bonds if b["active"] == "1"]
for t, k in ((5.0, 1), (20.0, 4), (35.0, 7)):
    a = frames[k]
    at = [r for r in nodes if float(r["t"]) == t]
    if len(at) != 144:
        fail("state.csv: %d nodes at t = %g" % (len(at), t))
    for r in at:
        i = int(r["node"])
        # state.csv prints 15 digits, the trajectory 17 (exact): the same at 15
        if ("%.15g" % a.positions[i, 0], "%.15g" % a.positions[i, 1]) != (r["x"], r["y"]):
            fail("t = %g, node %d: (%r, %r) in the trajectory, (%s, %s) in state.csv"
                 % (t, i, a.positions[i, 0], a.positions[i, 1], r["x"], r["y"]))
        if a.arrays["sigma_mean"][i] != float(r["sigma_mean"]):
            fail("t = %g, node %d: sigma_mean %r, state.csv %s"
                 % (t, i, a.arrays["sigma_mean"][i], r["sigma_mean"]))
        if a.arrays["active"][i] != int(r["active"]):
            fail("t = %g, node %d: active %d, state.csv %s" % (t, i, a.arrays["active"][i], r["active"]))
    on = {int(r["bond"]): r["on"] for r in links if float(r["t"]) == t and r["active"] == "1"}
    got = a.info["links_on"]
    if len(got) != len(active):
        fail("t = %g: links_on has %d links, the bonds file %d active" % (t, len(got), len(active)))
    for b in active:
        want = "+" if on[int(b["bond"])] == "1" else "-"
        if got[int(b["link"])] != want:
            fail("t = %g: link %s (bond %s) is %s, state_links.csv says on = %s"
                 % (t, b["link"], b["bond"], got[int(b["link"])], on[int(b["bond"])]))
print("positions, sigma_mean, active flags and link states equal state.csv's at t = 5, 20, 35")

# rg against observables.csv (every 2.5: each frame's time is a row)
obs = {float(r["t"]): float(r["rg"]) for r in rows(os.path.join(d, "observables.csv"))}
for a in frames:
    if a.info["rg"] != obs[a.info["Time"]]:
        fail("t = %g: rg %r, observables.csv %r" % (a.info["Time"], a.info["rg"], obs[a.info["Time"]]))

# the bonds file against the state's links file
first = [r for r in links if float(r["t"]) == 5.0]
if [(r["bond"], r["a"], r["b"], r["active"]) for r in first] != \
        [(b["bond"], b["a"], b["b"], b["active"]) for b in bonds]:
    fail("the bonds file differs from state_links.csv's bonds")
print("%d frames; rg as observables.csv; the bonds file as state_links.csv" % len(frames))

# stopped midway by SIGINT: every frame whole
d = os.path.join(work, "stopped")
shutil.rmtree(d, ignore_errors=True)  # a file of an earlier try would be seen at once
p = run(d, "protocol=({ time = 100000.0; })", "outputs.trajectory={ every = 1.0; }",
        'outputs.state.at=("end")', wait=False)
path = os.path.join(d, "trajectory.extxyz")
for _ in range(400):
    if os.path.exists(path) and os.path.getsize(path) > 200000:
        break
    time.sleep(0.05)
p.send_signal(signal.SIGINT)
if p.wait() != 130:
    fail("the run stopped by SIGINT exited %d" % p.returncode)
frames = ase.io.read(path, index=":")
if len(frames) < 2 or any(len(a) != 144 for a in frames):
    fail("the stopped run's trajectory: %d frames" % len(frames))
for k, a in enumerate(frames):
    if abs(a.info["Time"] - k) > 1e-9:
        fail("the stopped run's frame %d is at t = %g" % (k, a.info["Time"]))
print("stopped by SIGINT: %d whole frames" % len(frames))
print("trajectory_check.py: all checks passed")
