"""figure_check.py GROUP OUT: checks the quick figures of GROUP in OUT
(figure_check.sh runs them) against computations of its own: the lattice
built from its definition, least squares, relaxation times, mean shapes and
the per-node stress recomputed from the runs' states. Standard library only.
"""
import csv
import filecmp
import math
import os
import sys

ROWS = COLS = 12  # the quick versions' sheet
P_ON = 0.5


def fail(msg):
    print("figure_check.py: " + msg, file=sys.stderr)
    sys.exit(1)


def blocks(path):
    """A figure CSV: its header, then blocks of rows split by blank lines."""
    with open(path) as f:
        text = f.read()
    lines = text.split("\n")
    header = lines[0].split(",")
    out, cur = [], []
    for line in lines[1:]:
        if line == "":
            if cur:
                out.append(cur)
            cur = []
            continue
        cur.append(dict(zip(header, line.split(","))))
    if cur:
        out.append(cur)
    return out


def table(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def lattice():
    """Node positions and bonds of the flat sheet, from docs/model.md."""
    pos = [(i + (j % 2) / 2, j * math.sqrt(3) / 2) for j in range(ROWS) for i in range(COLS)]
    bonds = []
    for a in range(len(pos)):
        for b in range(a + 1, len(pos)):
            d = math.dist(pos[a], pos[b])
            if abs(d - 1) < 1e-9:
                bonds.append((a, b))
    return pos, bonds


def rg(pos):
    cx = sum(p[0] for p in pos) / len(pos)
    cy = sum(p[1] for p in pos) / len(pos)
    return math.sqrt(sum((x - cx) ** 2 + (y - cy) ** 2 for x, y in pos) / len(pos))


def close(a, b, tol, what):
    if not abs(a - b) <= tol:
        fail("%s: %r, expected %r (to %g)" % (what, a, b, tol))


def last_state(run):
    """The last state a run wrote: nodes by index, links."""
    nodes = table(os.path.join(run, "state.csv"))
    t = nodes[-1]["t"]
    nodes = [n for n in nodes if n["t"] == t]
    links = [l for l in table(os.path.join(run, "state_links.csv")) if l["t"] == t]
    return nodes, links


def check_steady(out):
    pos, bonds = lattice()
    # the CSV has 6 significant digits: compared to 1e-3 b
    key = lambda p, q: tuple(sorted([(round(p[0], 3), round(p[1], 3)), (round(q[0], 3), round(q[1], 3))]))
    want = sorted(key(pos[a], pos[b]) for a, b in bonds)
    fig1 = blocks(os.path.join(out, "1.csv"))
    if len(fig1) != 4:
        fail("1.csv: %d patterns, not 4" % len(fig1))
    phi = {}
    for blk in fig1:
        name = blk[0]["pattern"]
        got = sorted(key((float(r["x1"]), float(r["y1"])), (float(r["x2"]), float(r["y2"]))) for r in blk)
        if got != want:
            fail("1.csv %s: its links are not the flat lattice's %d bonds" % (name, len(bonds)))
        phi[name] = sum(r["kind"] == "1" for r in blk) / len(blk)
        if any(r["kind"] == "2" for r in blk):
            fail("1.csv %s: an active link OFF at p_on = 1" % name)
    for c in table(os.path.join(out, "1_claims.csv")):
        name = c["statement"].split()[1]
        close(float(c["measured"]), phi[name], 1e-5, "1_claims.csv " + name + " phi")
    # Fig. 3a: 4 patterns x the quick forces
    fig3a = blocks(os.path.join(out, "3a.csv"))
    names = [b[0]["pattern"] for b in fig3a]
    if names != ["uniform", "core", "periphery", "patches"]:
        fail("3a.csv: patterns %s" % names)
    rg0 = rg(pos)
    for blk in fig3a:
        fs = [float(r["f"]) for r in blk]
        if fs != [0.1, 1.0, 3.0, 6.0]:
            fail("3a.csv %s: forces %s" % (blk[0]["pattern"], fs))
        for r in blk:
            if r["samples"] != "2" or not 0 < float(r["rg"]) < rg0:
                fail("3a.csv %s f = %s: samples %s, Rg %s (Rg0 %.4f)" % (r["pattern"], r["f"], r["samples"], r["rg"], rg0))
    # uniform contraction at small force: the affine strain phi P f / K
    u = fig3a[0][0]
    predicted = rg0 * (1 - phi["uniform"] * P_ON * float(u["f"]))
    close(float(u["rg"]), predicted, 0.003 * rg0, "3a.csv uniform f = 0.1: Rg against the affine contraction")
    # Rg falls with the force for the uniform sheet and the core
    for blk in fig3a[:2]:
        v = [float(r["rg"]) for r in blk]
        if any(b > a for a, b in zip(v, v[1:])):
            fail("3a.csv %s: Rg does not fall with f: %s" % (blk[0]["pattern"], v))
    # 3d and 5a: Rg_a, Rg_p over their values at f = 0.1, from 3a's
    for fig, pattern in (("3d", "core"), ("5a", "periphery")):
        rel = blocks(os.path.join(out, fig + ".csv"))[0]
        src = [b for b in fig3a if b[0]["pattern"] == pattern][0]
        for r, s in zip(rel, src):
            for col in ("rg_a", "rg_p"):
                close(float(r[col + "_rel"]), float(s[col]) / float(src[0][col]), 2e-5, fig + " " + col)


def fit_slope(xs, ys):
    n = len(xs)
    mx, my = sum(xs) / n, sum(ys) / n
    return sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sum((x - mx) ** 2 for x in xs)


def check_phi(out):
    for fig, forces in (("3b", [2.0, 6.0]), ("5b", [3.0, 6.0])):
        blk = blocks(os.path.join(out, fig + ".csv"))
        if [float(b[0]["f"]) for b in blk] != forces:
            fail("%s.csv: forces %s" % (fig, [b[0]["f"] for b in blk]))
        for b in blk:
            if [float(r["phi_target"]) for r in b] != [0.1, 0.3, 0.5]:
                fail("%s.csv: phi targets %s" % (fig, [r["phi_target"] for r in b]))
            # the realised phi grows with the target (a 12 x 12 sheet's
            # narrowest band is phi = 0.32: phi = 0.1 gets none)
            phis = [float(r["phi"]) for r in b]
            if any(b2 < a2 for a2, b2 in zip(phis, phis[1:])) or not (0 <= phis[0] and phis[-1] < 1):
                fail("%s.csv: realised phi %s" % (fig, phis))
            nu = fit_slope([math.log(1 - float(r["phi"])) for r in b], [math.log(float(r["rg"])) for r in b])
            close(float(b[0]["nu"]), nu, 1e-4 * max(1, abs(nu)), fig + " nu at f = " + b[0]["f"])
            for r in b:  # the fitted line through the points' own law
                amp = float(r["rg_fit"]) / (1 - float(r["phi"])) ** nu
                close(amp, float(b[0]["rg_fit"]) / (1 - float(b[0]["phi"])) ** nu, 1e-4 * amp, fig + " the law's amplitude")
    blk = blocks(os.path.join(out, "4a.csv"))
    if [(b[0]["pattern"], float(b[0]["f"]), len(b)) for b in blk] != [("core", 1.0, 3), ("periphery", 1.0, 3), ("uniform", 0.65, 3)]:
        fail("4a.csv: blocks %s" % [(b[0]["pattern"], b[0]["f"], len(b)) for b in blk])


def relaxation_time(rows):
    t = [float(r["t"]) for r in rows]
    y = [float(r["rg"]) for r in rows]
    tail = [v for tv, v in zip(t, y) if tv >= 0.9 * t[-1]]
    end = sum(tail) / len(tail)
    target = end + (y[0] - end) / math.e
    for k in range(1, len(t)):
        if t[k] >= 0.9 * t[-1]:
            return math.nan
        if (y[0] - end) * (y[k] - target) <= 0:
            return t[k - 1] + (t[k] - t[k - 1]) * (y[k - 1] - target) / (y[k - 1] - y[k])
    return math.nan


def check_loops(out):
    pos, _ = lattice()
    rg0 = rg(pos)
    fig6 = blocks(os.path.join(out, "6.csv"))
    fmax = [1.2, 0.5, 1.2, 0.5, 1.2, 0.5, 0.8, 0.85, 0.9]
    lengths = [61, 26, 61, 26, 61, 26, 41, 46, 46]
    if [len(b) for b in fig6] != lengths:
        fail("6.csv: loops of %s values, expected %s" % ([len(b) for b in fig6], lengths))
    for b, fm in zip(fig6, fmax):
        f = [float(r["f"]) for r in b]
        if f[0] != 0 or abs(max(f) - fm) > 1e-9 or abs(min(f) + fm) > 1e-9 or abs(f[-1] - fm) > 1e-9:
            fail("6.csv %s f_max %g: the loop runs %s" % (b[0]["pattern"], fm, f))
        if float(b[0]["one_minus_rg_rg0"]) != 0:
            fail("6.csv: the loop does not start at Rg0")
    for part in os.listdir(os.path.join(out, "parts")):
        if part.startswith("hysteresis_"):
            s = table(os.path.join(out, "parts", part, "runs", "p0000-s000", "summary.csv"))[0]
            close(float(s["rg_mean"]), rg0, 1e-9, part + ": Rg at f = 0 against the flat lattice's Rg0")
    fig3c = blocks(os.path.join(out, "3c.csv"))
    for b, part in zip(fig3c, ("relaxation_core_f1", "relaxation_uniform_f1")):
        for s in sorted(set(r["sample"] for r in b)):
            obs = table(os.path.join(out, "parts", part, "runs", "p0000-s%03d" % int(s), "observables.csv"))
            tau = relaxation_time(obs)
            got = float([r for r in b if r["sample"] == s][0]["tau"])
            if math.isnan(tau) != math.isnan(got) or (not math.isnan(tau) and abs(tau - got) > 1e-4 * tau):
                fail("3c.csv %s sample %s: tau %r, recomputed %r" % (part, s, got, tau))


def stress(nodes, links, force, cutoff):
    """sigma_mean per node from positions and link states (docs/model.md):
    -(1/2) sum over neighbours of f_ij . r_ij, springs K = b = 1 and the
    active force f on ON links longer than the cutoff."""
    x = [float(n["x"]) for n in nodes]
    y = [float(n["y"]) for n in nodes]
    s = [0.0] * len(nodes)
    short = set()
    for l in links:
        a, b = int(l["a"]), int(l["b"])
        dx, dy = x[a] - x[b], y[a] - y[b]
        L = math.hypot(dx, dy)
        if L < 5 * cutoff:
            short.update((a, b))
        f_on = force if l["on"] == "1" else 0.0
        # f on a due to b, dotted with r_ab: -(L - 1) L - f_on L
        w = 0.5 * ((L - 1) * L + f_on * L)
        s[a] += w
        s[b] += w
    return s, short


def check_pictures(out):
    _, bonds = lattice()
    for fig in ("4b", "5c"):
        blk = blocks(os.path.join(out, fig + ".csv"))
        if len(blk) != 1 or len(blk[0]) != len(bonds):
            fail("%s.csv: %d links, the lattice has %d" % (fig, len(blk[0]), len(bonds)))
    for fig, point, force in (("4c", 0, 3.0), ("4d", 2, 0.8), ("5d", 1, 3.0)):
        rows = blocks(os.path.join(out, fig + ".csv"))[0]
        if len(rows) != ROWS * COLS:
            fail("%s.csv: %d nodes" % (fig, len(rows)))
        nodes, links = last_state(os.path.join(out, "parts", "steady_pictures", "runs", "p%04d-s000" % point))
        want, short = stress(nodes, links, force, 0.01)
        for k, r in enumerate(rows):
            if (int(r["i"]), int(r["j"])) != (int(nodes[k]["i"]), int(nodes[k]["j"])):
                fail("%s.csv row %d: node (%s, %s)" % (fig, k, r["i"], r["j"]))
            if k not in short:
                close(float(r["sigma_mean"]), want[k], 1e-4 * max(1, abs(want[k])), "%s sigma_mean at node %d" % (fig, k))


def check_samples(out):
    fig7 = blocks(os.path.join(out, "7.csv"))
    for b, part in zip(fig7, ("stochasticity_f1", "stochasticity_f0.3")):
        runs = sorted(os.listdir(os.path.join(out, "parts", part, "runs")))
        shapes = [last_state(os.path.join(out, "parts", part, "runs", r))[0] for r in runs]
        n = len(shapes[0])
        mx = [sum(float(s[k]["x"]) for s in shapes) / len(shapes) for k in range(n)]
        my = [sum(float(s[k]["y"]) for s in shapes) / len(shapes) for k in range(n)]
        if len(b) != len(runs):
            fail("7.csv %s: %d samples, %d runs" % (part, len(b), len(runs)))
        for r, s in zip(b, shapes):
            o = math.sqrt(sum((float(s[k]["x"]) - mx[k]) ** 2 + (float(s[k]["y"]) - my[k]) ** 2 for k in range(n)) / n)
            close(float(r["o"]), o, 1e-6 + 1e-5 * o, "7.csv %s sample %s: O" % (part, r["sample"]))
    rows = blocks(os.path.join(out, "8.csv"))[0]
    if [float(r["keep"]) for r in rows] != [1.0, 0.99, 0.98, 0.97]:
        fail("8.csv: keep %s" % [r["keep"] for r in rows])
    _, bonds = lattice()
    shp = blocks(os.path.join(out, "8_shapes.csv"))
    if len(shp[0]) != len(bonds) or any(len(b) > len(bonds) for b in shp):
        fail("8_shapes.csv: %s links, the intact lattice %d" % ([len(b) for b in shp], len(bonds)))


def check_movies(out):
    for fig, movie in (("mov1", "Mov1.mp4"), ("mov2", "Mov2.mp4")):
        src = os.path.join(out, "parts", fig, "runs", "p0000-s000")
        if not filecmp.cmp(os.path.join(out, movie), os.path.join(src, movie), shallow=False):
            fail("%s differs from its run's" % movie)
        obs = table(os.path.join(src, "observables.csv"))
        if len(blocks(os.path.join(out, fig + ".csv"))[0]) != len(obs):
            fail("%s.csv: not a row per row of observables.csv" % fig)


def check_switching(out):
    """Fig. 9 against the exact laws of the discrete telegraph process
    (docs/model.md): a link leaves ON with probability q_on = (1 - P)(1 -
    exp(-dt/tau)) a step and OFF with q_off = P(1 - exp(-dt/tau)); with
    P = 1/2 both dwells have mean dt/q and switches come at the rate
    2 q_on q_off / ((q_on + q_off) dt). Bounds at 4 standard errors."""
    run = os.path.join(out, "parts", "switching_tau3", "runs", "p0000-s000")
    rows = table(os.path.join(run, "switches.csv"))
    links = 1 + max(int(r["link"]) for r in rows)
    first = rows[:links]
    if [int(r["link"]) for r in first] != list(range(links)) or any(float(r["t"]) != 0 for r in first):
        fail("switches.csv: its first rows are not each link's state at t = 0")
    state = {int(r["link"]): r["on"] for r in first}
    last, waits = {}, []
    t_end, window, dt, tau, p = 400.0, 10.0, 0.01, 3.0, 0.5
    counts = [[0] * int(t_end // window) for _ in range(links)]
    for r in rows[links:]:
        l, t = int(r["link"]), float(r["t"])
        if r["on"] == state[l]:
            fail("switches.csv: link %d 'switches' to the state it had at t = %g" % (l, t))
        state[l] = r["on"]
        if abs(t / dt - round(t / dt)) > 1e-6:
            fail("switches.csv: a switch at t = %r, not a step boundary" % t)
        if l in last:
            waits.append(t - last[l])
        last[l] = t
        w = int(t // window)
        if w < len(counts[l]):
            counts[l][w] += 1
    claims = table(os.path.join(out, "9_claims.csv"))
    mean = sum(waits) / len(waits)
    close(float(claims[0]["measured"]), mean, 1e-5 * mean, "9: the mean wait")
    e = 1 - math.exp(-dt / tau)
    q = p * e
    exact = dt / q
    se = exact / math.sqrt(len(waits))
    close(mean, exact, 4 * se, "9: the mean wait against dt / q")
    c = [k for row in counts for k in row]
    lam = sum(c) / len(c)
    close(float(claims[1]["measured"]), lam, 1e-5 * lam, "9: the mean count")
    rate = 2 * (1 - p) * e * p * e / (e * dt)
    close(lam, rate * window, 4 * math.sqrt(rate * window / len(c)), "9: the mean count against the rate")
    fano = sum((k - lam) ** 2 for k in c) / (len(c) - 1) / lam
    close(float(claims[2]["measured"]), fano, 1e-5, "9: the index of dispersion")
    close(fano, 1.0, 4 * math.sqrt(2 / (len(c) - 1)), "9: the index of dispersion against Poisson's 1")


checks = {"steady": check_steady, "phi": check_phi, "loops": check_loops,
          "pictures": check_pictures, "samples": check_samples, "movies": check_movies,
          "switching": check_switching}
checks[sys.argv[1]](sys.argv[2])
print("figure_check.py: %s passed" % sys.argv[1])
