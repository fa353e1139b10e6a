"""pixelmatch_published.py ANET WORKDIR FIXTURES: `anet compare
--pixelmatch` on pixelmatch's own test fixtures gives the counts that
pixelmatch's test suite publishes.

Source: mapbox/pixelmatch, version 7.2.0 (the last release that measures
colour in YIQ; 8.0 moved to OKLab), test/fixtures/*.png and the expected
counts in test/test.js; ISC licence, copyright Mapbox. The images are not
kept in this repository: FIXTURES is a folder holding a copy of that
test/fixtures (configure with -DANET_PIXELMATCH_FIXTURES=DIR). Each file
is checked against its SHA-256 below, so a different copy is refused
rather than compared.

pixelmatch 7 blends semi-transparent pixels over its checkerboard by
default, so the 7.2.0 counts are checked with --blend checkerboard. The
suites of pixelmatch 5.0.2 to 6.0.0, which blended over white, published
0 for 5a/5b at threshold 0.05 (the same files since 2019): checked with
--blend white. The reference implementation (pixelmatch_ref.py) must give
the same published numbers.
"""
import hashlib
import json
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import pixelmatch_ref as ref  # noqa: E402

anet, work, fixtures = sys.argv[1], sys.argv[2], sys.argv[3]

SHA256 = {
    "1a": "b90f2c0ea9e2f768835dcc03a1f4a4526550d0267be38d87900f4cb2250a6581",
    "1b": "4a7770534fb7559d8ce1d18e0b9f547b6cdf19500e5cd8bd13ee2615b27bdd94",
    "2a": "4462106013f6bd57d670ec9115e6413683905976d5234f0b8efa5f1ab4691bf6",
    "2b": "f0c1978598423a43defb3cd7c253123f860a6b531c77f81e88e199c913fcd618",
    "3a": "d288a9fcdf477b39f23decab30c7360d82096327ff11014ac819d2cd19638379",
    "3b": "5ca514be867312f2486fd59b4e192e7dccff5f1621620f4e0c9e05144080f6b2",
    "4a": "08e460797353eb81a5433f5eb0874e417bf960422e5d1621de58f9190926dd96",
    "4b": "ea0ec4a7dadd57613b37a43942fc711db46625ba9956afc822ea3b7f03249c33",
    "5a": "4471266bd8207228789873bea8e7ec758ecea534be4716653e500e02d5089213",
    "5b": "8fa9b806d3b54ba311f97c083580f3d3045719e06411d12d4855b858d31d0681",
    "6a": "041a95291f6717bd4b2ab4246ee2b2758314987bdff60b3a1f2dd1d4b584d9e4",
    "6b": "12edb432045427d11a039ef48e3254fdcbe7d14e2602d6b2c38972579f56eae6",
    "7a": "fb24ab30a62bfbc2c0c894aef93b7a315f53bcd277983ae3b328a679f048d938",
    "7b": "aa9165da2b1c272e67279b61ab515e94c2da7ac64aed5cac945451fb544cd6d9",
    "8a": "11b3e2bd17a519d1f4421559946432a844ba9412a334358da8f1a6a259940a17",
}

# img1, img2, threshold, blend, the published count and the versions
# whose test suite publishes it. The options of test.js that only draw
# the diff image (alpha, aaColor, diffColor, diffColorAlt, diffMask) do
# not change the count.
PUBLISHED = """
1a 1b 0.05 checkerboard   143 7.2.0
1a 1b 0.1  checkerboard   106 7.2.0 (default threshold)
1a 1a 0    checkerboard     0 7.2.0
2a 2b 0.05 checkerboard 12437 7.2.0
3a 3b 0.05 checkerboard   212 7.2.0
4a 4b 0.05 checkerboard 36049 7.2.0
5a 5b 0.05 checkerboard     6 7.2.0
6a 6b 0.05 checkerboard    51 7.2.0
6a 6a 0    checkerboard     0 7.2.0
7a 7b 0.1  checkerboard  2448 7.2.0
8a 5b 0.05 checkerboard 32896 7.2.0
5a 5b 0.05 white            0 5.0.2 to 6.0.0
"""
CASES = [(f[0], f[1], float(f[2]), f[3], int(f[4]), " ".join(f[5:]))
         for f in (line.split() for line in PUBLISHED.strip().splitlines())]

for name, digest in SHA256.items():
    path = os.path.join(fixtures, name + ".png")
    with open(path, "rb") as f:
        got = hashlib.sha256(f.read()).hexdigest()
    if got != digest:
        raise SystemExit(f"{path}: SHA-256 {got}, not pixelmatch 7.2.0's {digest}")

os.makedirs(work, exist_ok=True)
failed = 0
for a, b, t, blend, want, where in CASES:
    pa, pb = (os.path.join(fixtures, n + ".png") for n in (a, b))
    r = subprocess.run([anet, "compare", pa, pb, "--pixelmatch", "--threshold", repr(t),
                        "--blend", blend, "--json"], capture_output=True, text=True)
    if r.returncode not in (0, 1):
        raise SystemExit(f"anet compare {a} {b}: exit {r.returncode}: {r.stderr}")
    got = json.loads(r.stdout)["diff_pixels"]
    mine = ref.count(ref.read_png(pa), ref.read_png(pb), t, checkerboard=blend == "checkerboard")
    ok = got == want and mine == want
    failed += not ok
    print(f"{'ok  ' if ok else 'FAIL'} {a} {b} threshold {t} {blend:12s}: published {want:6d} "
          f"(pixelmatch {where}), anet --pixelmatch {got:6d}, reference {mine:6d}")
print(f"pixelmatch_published.py: {len(CASES) - failed} passed, {failed} failed")
sys.exit(1 if failed else 0)
