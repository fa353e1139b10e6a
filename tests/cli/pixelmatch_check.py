"""pixelmatch_check.py ANET WORKDIR: `anet compare --pixelmatch` counts
exactly the pixels pixelmatch 7 counts, checked against an independent
implementation of pixelmatch's published algorithm (pixelmatch_ref.py) on
fixtures built here:

- anti-aliased lines (2 px wide, several slopes and colours) moved by a
  pixel across and along themselves, by 0.4 px and by 3 px, on odd-sized
  images too, opaque and drawn in alpha on a transparent background;
- solid patches whose colour changes by a YIQ distance just below and just
  above 35215 t^2 (t = 0.1: 352.15; t = 0.05: 88.04), where the count
  must also be the patch area times the patches above, a number known by
  construction;
- semi-transparent pixels, blended over white and over the checkerboard,
  including pixelmatch's own published case (its test suite: 50 %
  transparent black against opaque grey 127 is 0 differing pixels over
  white, 1 over the checkerboard);
- images of 1 x 1, 1 x 9, 9 x 1, 2 x 2, 3 x 5 and 5 x 3 pixels, and
  random images of few colours, where tied neighbours and the border rules
  decide.

For every pair and every setting (--threshold, --no-aa as pixelmatch's
includeAA, --blend) anet's differing and anti-aliasing pixels must equal
the reference's, pixel for pixel (from the diff image), and the count
through --json. The default rule must count no more than pixelmatch's
(its anti-aliasing only adds the displacement rule), and fewer on a line
moved one pixel across itself.
"""
import json
import os
import shutil
import subprocess
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import pixelmatch_ref as ref  # noqa: E402

anet, work = sys.argv[1], sys.argv[2]
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
failures = []
checks = 0


def fail(msg):
    failures.append(msg)
    print("FAIL:", msg)


# ---- fixtures ----

WHITE = (255, 255, 255)


def segment_coverage(w, h, segments, ss=8):
    """(h, w) coverage in [0, 1] of the union of thick segments
    (x0, y0, x1, y1, width), by ss x ss samples per pixel."""
    cov = np.zeros((h, w))
    off = (np.arange(ss) + 0.5) / ss
    for sy in off:
        for sx in off:
            py, px = np.mgrid[0:h, 0:w].astype(float)
            px += sx
            py += sy
            hit = np.zeros((h, w), bool)
            for x0, y0, x1, y1, width in segments:
                dx, dy = x1 - x0, y1 - y0
                t = np.clip(((px - x0) * dx + (py - y0) * dy) / (dx * dx + dy * dy), 0, 1)
                dist = np.hypot(px - (x0 + t * dx), py - (y0 + t * dy))
                hit |= dist <= width / 2
            cov += hit
    return cov / (ss * ss)


def painted(cov, rgb, alpha_mode=False):
    """RGBA image: rgb over white by coverage, or rgb with alpha = coverage
    on a transparent background."""
    h, w = cov.shape
    img = np.zeros((h, w, 4), np.uint8)
    if alpha_mode:
        img[..., :3] = rgb
        img[..., 3] = np.rint(255 * cov)
        img[cov == 0] = (0, 0, 0, 0)
    else:
        for c in range(3):
            img[..., c] = np.rint(255 * (1 - cov) + rgb[c] * cov)
        img[..., 3] = 255
    return img


def shifted_segments(segs, dx, dy):
    return [(x0 + dx, y0 + dy, x1 + dx, y1 + dy, wd) for x0, y0, x1, y1, wd in segs]


def line_fixtures():
    blue, red, green = (31, 89, 217), (214, 39, 40), (44, 160, 44)
    shapes = {
        "shallow": (96, 64, [(-2, 20.3, 98, 43.3, 2.0)], blue),
        "diagonal": (97, 61, [(8, 12.3, 56, 60.3, 2.0)], red),
        "horizontal": (96, 64, [(0, 10.3, 96, 10.3, 2.0)], blue),
        "steep": (61, 97, [(20.4, -1, 38.9, 98, 2.0)], green),
        # a little network: links of three colours crossing
        "network": (101, 83, [(10, 10, 90, 14, 2.0), (12, 70, 88, 20, 2.0),
                              (50, 5, 55, 80, 2.0)], blue),
    }
    moves = {"1px-down": (0, 1), "1px-right": (1, 0), "1px-diag": (1, 1),
             "0.4px": (0.4, 0.0), "3px-down": (0, 3)}
    out = []
    for name, (w, h, segs, rgb) in shapes.items():
        a_cov = segment_coverage(w, h, segs)
        for mname, (dx, dy) in moves.items():
            b_cov = segment_coverage(w, h, shifted_segments(segs, dx, dy))
            out.append((f"line-{name}-{mname}", painted(a_cov, rgb), painted(b_cov, rgb)))
        if name in ("shallow", "network"):
            b_cov = segment_coverage(w, h, shifted_segments(segs, 0, 1))
            out.append((f"line-{name}-alpha-1px-down", painted(a_cov, rgb, True),
                        painted(b_cov, rgb, True)))
    # the network with one link recoloured
    w, h, segs, _ = shapes["network"]
    cov = [segment_coverage(w, h, [s]) for s in segs]
    a = painted(cov[0], blue)
    b = painted(cov[0], red)
    for c in cov[1:]:
        for img in (a, b):
            mask = c > 0
            img[mask] = painted(c, green)[mask]
    out.append(("line-network-recoloured", a, b))
    return out


def near_threshold_pairs(rng, bound, n_each, margin):
    """(below, above): n_each pairs of opaque colours whose distance is
    within margin under, and over, bound, each with its distance."""
    c1 = rng.integers(0, 256, (200000, 3))
    c2 = np.clip(c1 + rng.integers(-60, 61, (200000, 3)), 0, 255)
    p = np.concatenate([c1, np.full((len(c1), 1), 255)], 1).astype(np.uint8)[None]
    q = np.concatenate([c2, np.full((len(c2), 1), 255)], 1).astype(np.uint8)[None]
    d = ref.distance(p, q, ref.backgrounds(1, len(c1), False))[0]
    below = np.flatnonzero((d > bound - margin) & (d < bound))[:n_each]
    above = np.flatnonzero((d > bound) & (d < bound + margin))[:n_each]
    assert len(below) == n_each and len(above) == n_each
    return ([(c1[k], c2[k], d[k]) for k in below], [(c1[k], c2[k], d[k]) for k in above])


def threshold_fixture(rng, threshold):
    """Patches 3 x 3, 2 px apart, of colour pairs just under and just over
    the threshold's distance; returns (a, b, expected count)."""
    bound = 35215 * threshold * threshold
    below, above = near_threshold_pairs(rng, bound, 10, 0.002 * bound)
    # grey steps: a step s of all three channels has distance
    # 0.5053 (s (0.29889531 + 0.58662247 + 0.11448223))^2
    step = int(np.floor(np.sqrt(bound / 0.5053)))
    greys = [(np.array([200] * 3), np.array([200 - step] * 3)),
             (np.array([200] * 3), np.array([200 - step - 1] * 3))]
    pairs = [(p[0], p[1]) for p in below + above] + greys
    n_above = len(above) + 1
    cols = 6
    rows = (len(pairs) + cols - 1) // cols
    w, h = 2 + cols * 5, 2 + rows * 5
    a = np.full((h, w, 4), 255, np.uint8)
    b = a.copy()
    for k, (c1, c2) in enumerate(pairs):
        x, y = 2 + (k % cols) * 5, 2 + (k // cols) * 5
        a[y:y + 3, x:x + 3, :3] = c1
        b[y:y + 3, x:x + 3, :3] = c2
    print(f"threshold {threshold}: distance bound {bound:.4f}; below {[round(p[2], 3) for p in below]}; "
          f"above {[round(p[2], 3) for p in above]}; grey steps {step} (under) and {step + 1} (over)")
    return a, b, 9 * n_above


def alpha_fixtures(rng):
    out = []
    # pixelmatch's published case (its test suite, 7.2.0)
    out.append(("alpha-published-1x1", np.array([[[0, 0, 0, 128]]], np.uint8),
                np.array([[[127, 127, 127, 255]]], np.uint8)))
    # blocks of random colours and alphas; b changes some alphas and colours
    h, w = 47, 53
    blocks = rng.integers(0, 256, (h // 4 + 1, w // 4 + 1, 4)).astype(np.uint8)
    a = np.repeat(np.repeat(blocks, 4, 0), 4, 1)[:h, :w].copy()
    a[..., 3] = np.where(rng.random((h, w)) < 0.2, 255, a[..., 3])
    b = a.copy()
    pick = rng.random((h, w)) < 0.15
    b[pick, 3] = rng.integers(0, 256, pick.sum())
    pick = rng.random((h, w)) < 0.1
    b[pick, :3] = rng.integers(0, 256, (pick.sum(), 3))
    out.append(("alpha-blocks", a, b))
    # transparent pixels of different colours, and the same colour at
    # different alphas
    a = np.zeros((9, 16, 4), np.uint8)
    b = a.copy()
    a[..., :3] = rng.integers(0, 256, (9, 16, 3))
    b[..., :3] = rng.integers(0, 256, (9, 16, 3))
    b[4:, :, 3] = rng.integers(0, 256, (5, 16))
    out.append(("alpha-transparent", a, b))
    return out


def palette_image(rng, w, h, palette, blob):
    small = rng.integers(0, len(palette), ((h + blob - 1) // blob, (w + blob - 1) // blob))
    idx = np.repeat(np.repeat(small, blob, 0), blob, 1)[:h, :w]
    noise = rng.random((h, w)) < 0.15
    idx = np.where(noise, rng.integers(0, len(palette), (h, w)), idx)
    return np.array(palette, np.uint8)[idx]


def tie_fixtures(rng):
    palette = [(255, 255, 255, 255), (31, 89, 217, 255), (214, 39, 40, 255), (40, 40, 40, 255),
               (140, 140, 140, 255)]
    out = []
    sizes = [(1, 1), (9, 1), (1, 9), (2, 2), (3, 5), (5, 3), (64, 48), (63, 47)]
    for k, (w, h) in enumerate(sizes):
        for rep in range(2 if w * h < 100 else 3):
            a = palette_image(rng, w, h, palette, 1 + (k + rep) % 3)
            b = a.copy()
            pick = rng.random((h, w)) < 0.3
            if not pick.any():
                pick[0, 0] = True
            b[pick] = np.array(palette, np.uint8)[rng.integers(0, len(palette), pick.sum())]
            out.append((f"ties-{w}x{h}-{rep}", a, b))
    return out


# ---- running anet ----

def anet_compare(pa, pb, args, diff):
    cmd = [anet, "compare", pa, pb, "--json", "--diff", diff] + args
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode not in (0, 1):
        raise SystemExit(f"{' '.join(cmd)}: exit {r.returncode}: {r.stderr}")
    return json.loads(r.stdout)


def check(name, a, b, threshold=0.1, include_aa=False, checkerboard=False, expect=None):
    """anet --pixelmatch against the reference on one pair, one setting."""
    global checks
    pa, pb = os.path.join(work, name + "-a.png"), os.path.join(work, name + "-b.png")
    if not os.path.exists(pa):
        ref.write_png(pa, a)
        ref.write_png(pb, b)
    args = ["--pixelmatch", "--threshold", repr(threshold),
            "--blend", "checkerboard" if checkerboard else "white"] + (["--no-aa"] if include_aa else [])
    tag = f"{name} (t={threshold}{', includeAA' if include_aa else ''}, " \
          f"{'checkerboard' if checkerboard else 'white'})"
    diff = os.path.join(work, name + "-diff.png")
    j = anet_compare(pa, pb, args, diff)
    over, aa = ref.classify(a, b, threshold, include_aa, checkerboard)
    want_diff, want_aa = int((over & ~aa).sum()), int(aa.sum())
    checks += 1
    if j["tolerance"]["rule"] != "pixelmatch":
        fail(f"{tag}: rule {j['tolerance']['rule']}")
    if (j["diff_pixels"], j["aa_pixels"]) != (want_diff, want_aa):
        fail(f"{tag}: anet {j['diff_pixels']} differing, {j['aa_pixels']} anti-aliasing; "
             f"reference {want_diff}, {want_aa}")
    d = ref.read_png(diff)
    red = (d[..., 0] == 255) & (d[..., 1] == 0) & (d[..., 2] == 0)
    yellow = (d[..., 0] == 255) & (d[..., 1] == 255) & (d[..., 2] == 0)
    if not (np.array_equal(red, over & ~aa) and np.array_equal(yellow, aa)):
        fail(f"{tag}: the diff image marks other pixels than the reference "
             f"({int((red != (over & ~aa)).sum())} red, {int((yellow != aa).sum())} yellow differ)")
    if expect is not None and want_diff != expect:
        fail(f"{tag}: {want_diff} differing pixels, {expect} by construction")
    return want_diff


def default_count(name, threshold=0.1):
    pa, pb = os.path.join(work, name + "-a.png"), os.path.join(work, name + "-b.png")
    return anet_compare(pa, pb, ["--threshold", repr(threshold)],
                        os.path.join(work, name + "-default-diff.png"))["diff_pixels"]


def settings(a, b):
    """(threshold, includeAA, checkerboard) to try: both thresholds and
    both anti-aliasing settings; the checkerboard once for opaque pairs
    (where it must not matter), everywhere for semi-transparent ones."""
    opaque = (a[..., 3] == 255).all() and (b[..., 3] == 255).all()
    out = [(0.1, False, False), (0.1, True, False), (0.05, False, False), (0.1, False, True)]
    if not opaque:
        out += [(0.1, True, True), (0.05, False, True)]
    return out


rng = np.random.default_rng(20240615)
pairs = line_fixtures() + alpha_fixtures(rng) + tie_fixtures(rng)
for name, a, b in pairs:
    counts = {s: check(name, a, b, *s) for s in settings(a, b)}
    dflt = {}
    for t in (0.1, 0.05):
        dflt[t] = default_count(name, t)
        if dflt[t] > counts[t, False, False]:
            fail(f"{name} (t={t}): the default rule counts {dflt[t]}, more than "
                 f"pixelmatch's {counts[t, False, False]}")
    print(f"{name:30s} {a.shape[1]:3d} x {a.shape[0]:3d}: pixelmatch {counts[0.1, False, False]:4d} "
          f"(includeAA {counts[0.1, True, False]:4d}, checkerboard {counts[0.1, False, True]:4d}, "
          f"t=0.05 {counts[0.05, False, False]:4d}); default rule {dflt[0.1]:4d}")

# what the displacement rule forgives: a line moved one pixel across itself
for name in ("line-horizontal-1px-down", "line-shallow-1px-down", "line-diagonal-1px-right",
             "line-network-1px-diag"):
    a, b = pairs[[p[0] for p in pairs].index(name)][1:]
    pm, dflt = ref.count(a, b, 0.1, checkerboard=False), default_count(name)
    if not dflt < pm:
        fail(f"{name}: default rule {dflt}, pixelmatch {pm}: the displacement rule forgave nothing")

for t in (0.1, 0.05):
    a, b, want = threshold_fixture(rng, t)
    for cb in (False, True):  # opaque: the background does not matter
        check(f"threshold-{t}", a, b, t, False, cb, expect=want)
        check(f"threshold-{t}", a, b, t, True, cb, expect=want)

# pixelmatch's published 1 x 1 case: 0 over white, 1 over the checkerboard
a, b = pairs[[p[0] for p in pairs].index("alpha-published-1x1")][1:]
for cb, want in ((False, 0), (True, 1)):
    check("alpha-published-1x1", a, b, 0.1, False, cb, expect=want)

print(f"pixelmatch_check.py: {checks} comparisons, {len(failures)} failed")
sys.exit(1 if failures else 0)
