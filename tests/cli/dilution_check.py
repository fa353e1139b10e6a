#!/usr/bin/env python3
"""dilution_check.py ANET: the bond counts of diluted sheets, derived here.

The intact triangular sheet of R x C nodes has R (C - 1) horizontal bonds
and (R - 1)(2C - 1) bonds to the next row. Dilution draws one uniform
number per intact bond from the dilution stream of network.seed and
removes the bond when the number is >= keep (docs/architecture.md,
"Random streams", gives the stream: SplitMix64 started from the seed and
the stream's id). So the bonds left are the intact count less the draws
>= keep among the first (intact count) draws, whatever the order of the
bonds. For several sheets, keeps and seeds, `anet info` must print both
counts as computed here.
"""
import re
import subprocess
import sys

M64 = (1 << 64) - 1
G = 0x9E3779B97F4A7C15
DILUTION = 0x100000001


def mix(z):
    z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & M64
    z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & M64
    return z ^ (z >> 31)


def uniforms(seed, stream, n):
    s = mix(mix((seed + G) & M64) ^ ((stream * G) & M64))
    for _ in range(n):
        s = (s + G) & M64
        yield (mix(s) >> 11) * 2.0**-53


def expected(rows, cols, keep, seed):
    intact = rows * (cols - 1) + (rows - 1) * (2 * cols - 1)
    if keep >= 1.0:
        return intact, intact
    removed = sum(1 for u in uniforms(seed, DILUTION, intact) if u >= keep)
    return intact, intact - removed


def main():
    anet = sys.argv[1]
    cases = [(50, 50, 0.99, 7), (50, 50, 0.98, 7), (50, 50, 0.97, 7), (50, 50, 1.0, 7),
             (12, 17, 0.9, 1), (30, 20, 0.5, 123456789)]
    bad = 0
    for rows, cols, keep, seed in cases:
        intact, kept = expected(rows, cols, keep, seed)
        out = subprocess.run(
            [anet, "info", "--set", f"network.rows={rows}", "--set", f"network.cols={cols}",
             "--set", f"network.keep={keep}", "--set", f"network.seed={seed}"],
            capture_output=True, text=True)
        if out.returncode != 0:
            print(f"dilution_check.py: anet info failed: {out.stderr}")
            return 1
        got_kept = re.search(r"^bonds: (\d+)", out.stdout, re.M)
        got_intact = re.search(r"^bonds_intact: (\d+)", out.stdout, re.M)
        if got_intact is None:  # an intact sheet prints only bonds
            got_intact = got_kept
        g = (int(got_intact.group(1)), int(got_kept.group(1))) if got_kept else None
        ok = g == (intact, kept)
        bad += not ok
        print(f"dilution_check.py: {rows} x {cols}, keep {keep}, seed {seed}: intact {intact}, "
              f"kept {kept} derived; anet: {g} {'ok' if ok else 'DIFFERS'}")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
