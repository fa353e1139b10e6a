"""A reference count of differing pixels as pixelmatch 7 (YIQ) defines it,
written for anet's tests from pixelmatch's published description (its
README and the algorithm of mapbox/pixelmatch 7.x), independently of
anet's C code: whole-image numpy arrays instead of per-pixel loops, PNG
files read and written with zlib alone.

The algorithm, as published:
- Each pixel pair's channel differences dR, dG, dB, each pixel blended by
  its alpha over a background (white, or the checkerboard, below), give
  dY, dI, dQ (NTSC YIQ) and the distance 0.5053 dY^2 + 0.299 dI^2 +
  0.1957 dQ^2; a pixel is over the threshold t when that exceeds
  35215 t^2.
- Unless anti-aliased pixels are included, a pixel over the threshold is
  not counted when it is anti-aliased in either image: at most 2 of its
  neighbours (8, or fewer at the border, where the border itself counts
  as one) have its brightness; some are darker and some brighter; and the
  darkest or the brightest one (the first met, scanning the window column
  by column) has 3 or more neighbours of exactly its RGBA bytes (border
  counting as one) in both images.
- The checkerboard: for the pixel at byte offset k = 4 i, the background's
  channels are 48 + 159 (floor(k / c) mod 2) with c = 1, the golden ratio
  and its square (1.618033988749895, 2.618033988749895) for red, green and
  blue; brightness against a neighbour uses the centre's background.
"""
import struct
import zlib

import numpy as np

MAX_DELTA = 35215.0
GOLDEN = (1.0, 1.618033988749895, 2.618033988749895)

# The 8 neighbours in pixelmatch's scan order: x outer, y inner.
NEIGHBOURS = [(dx, dy) for dx in (-1, 0, 1) for dy in (-1, 0, 1) if (dx, dy) != (0, 0)]


# ---- PNG files through zlib ----

def _unfilter(ftype, line, prev, bpp):
    """Undoes one row's PNG filter in place (line, prev: bytearrays)."""
    n = len(line)
    if ftype == 1:
        for x in range(bpp, n):
            line[x] = (line[x] + line[x - bpp]) & 255
    elif ftype == 2:
        line[:] = ((np.frombuffer(line, np.uint8).astype(np.int32)
                    + np.frombuffer(prev, np.uint8)) & 255).astype(np.uint8).tobytes()
    elif ftype == 3:
        for x in range(n):
            left = line[x - bpp] if x >= bpp else 0
            line[x] = (line[x] + ((left + prev[x]) >> 1)) & 255
    elif ftype == 4:
        for x in range(n):
            a = line[x - bpp] if x >= bpp else 0
            b = prev[x]
            c = prev[x - bpp] if x >= bpp else 0
            pa, pb, pc = abs(b - c), abs(a - c), abs(a + b - 2 * c)
            pred = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
            line[x] = (line[x] + pred) & 255
    elif ftype != 0:
        raise ValueError(f"PNG filter type {ftype}")


def read_png(path):
    """8-bit grey, RGB, palette (with tRNS), grey+alpha or RGBA, not
    interlaced, as an (h, w, 4) uint8 array; anything else raises."""
    with open(path, "rb") as f:
        data = f.read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise ValueError(f"{path}: not a PNG")
    pos, idat, plte, trns, ihdr = 8, [], None, None, None
    while pos < len(data):
        (n,) = struct.unpack(">I", data[pos:pos + 4])
        kind, body = data[pos + 4:pos + 8], data[pos + 8:pos + 8 + n]
        pos += 12 + n
        if kind == b"IHDR":
            ihdr = struct.unpack(">IIBBBBB", body)
        elif kind == b"PLTE":
            plte = np.frombuffer(body, np.uint8).reshape(-1, 3)
        elif kind == b"tRNS":
            trns = np.frombuffer(body, np.uint8)
        elif kind == b"IDAT":
            idat.append(body)
        elif kind == b"IEND":
            break
    w, h, depth, ctype, _, _, interlace = ihdr
    channels = {0: 1, 2: 3, 3: 1, 4: 2, 6: 4}[ctype]
    if depth != 8 or interlace != 0:
        raise ValueError(f"{path}: depth {depth}, interlace {interlace}: not supported here")
    raw = zlib.decompress(b"".join(idat))
    stride = w * channels
    out = np.zeros((h, stride), np.uint8)
    prev = bytearray(stride)
    for y in range(h):
        ftype = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        _unfilter(ftype, line, prev, channels)
        out[y] = np.frombuffer(bytes(line), np.uint8)
        prev = line
    px = out.reshape(h, w, channels)
    rgba = np.full((h, w, 4), 255, np.uint8)
    if ctype == 0:
        rgba[..., :3] = px[..., :1]
    elif ctype == 2:
        rgba[..., :3] = px
    elif ctype == 3:
        idx = px[..., 0]
        rgba[..., :3] = plte[idx]
        if trns is not None:
            alpha = np.full(256, 255, np.uint8)
            alpha[:len(trns)] = trns
            rgba[..., 3] = alpha[idx]
    elif ctype == 4:
        rgba[..., :3] = px[..., :1]
        rgba[..., 3] = px[..., 1]
    else:
        rgba[...] = px
    return rgba


def write_png(path, rgba):
    """An (h, w, 4) uint8 array as an RGBA PNG."""
    h, w, _ = rgba.shape
    rows = b"".join(b"\x00" + rgba[y].tobytes() for y in range(h))

    def chunk(kind, body):
        return (struct.pack(">I", len(body)) + kind + body
                + struct.pack(">I", zlib.crc32(kind + body) & 0xFFFFFFFF))

    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 6, 0, 0, 0))
                + chunk(b"IDAT", zlib.compress(rows, 9)) + chunk(b"IEND", b""))


# ---- the count ----

def backgrounds(h, w, checkerboard):
    """(h, w, 3) int64: each pixel's background channels."""
    if not checkerboard:
        return np.full((h, w, 3), 255, np.int64)
    k = 4.0 * np.arange(h * w, dtype=np.float64)
    chans = [48 + 159 * (np.floor(k / c).astype(np.int64) % 2) for c in GOLDEN]
    return np.stack(chans, axis=-1).reshape(h, w, 3)


def blended_diff(p, q, bg):
    """dR, dG, dB (float64, each (...)) of pixels p against q, both
    blended over bg by their alpha; plain differences for opaque pairs."""
    p = p.astype(np.int64)
    q = q.astype(np.int64)
    ap, aq = p[..., 3:4], q[..., 3:4]
    blended = (p[..., :3] * ap - q[..., :3] * aq - bg * (ap - aq)) / 255.0
    plain = (p[..., :3] - q[..., :3]).astype(np.float64)
    opaque = (ap == 255) & (aq == 255)
    d = np.where(opaque, plain, blended)
    return d[..., 0], d[..., 1], d[..., 2]


def yiq(dr, dg, db):
    y = dr * 0.29889531 + dg * 0.58662247 + db * 0.11448223
    i = dr * 0.59597799 - dg * 0.27417610 - db * 0.32180189
    q = dr * 0.21147017 - dg * 0.52261711 + db * 0.31114694
    return y, i, q


def distance(a, b, bg):
    y, i, q = yiq(*blended_diff(a, b, bg))
    return 0.5053 * y * y + 0.299 * i * i + 0.1957 * q * q


def _shifted(img, dx, dy, fill):
    """img moved so that out[y, x] = img[y + dy, x + dx]; outside: fill."""
    h, w = img.shape[:2]
    out = np.full_like(img, fill)
    ys, yd = (slice(dy, h), slice(0, h - dy)) if dy >= 0 else (slice(0, h + dy), slice(-dy, h))
    xs, xd = (slice(dx, w), slice(0, w - dx)) if dx >= 0 else (slice(0, w + dx), slice(-dx, w))
    out[yd, xd] = img[ys, xs]
    return out


def _on_border(h, w):
    y, x = np.mgrid[0:h, 0:w]
    return ((x == 0) | (x == w - 1) | (y == 0) | (y == h - 1)).astype(np.int64)


def many_siblings(img):
    """(h, w) bool: 3 or more neighbours of exactly the pixel's bytes."""
    h, w = img.shape[:2]
    flat = img.view(np.uint32).reshape(h, w).astype(np.int64)
    count = _on_border(h, w)
    for dx, dy in NEIGHBOURS:
        valid = _shifted(np.ones((h, w), bool), dx, dy, False)
        count += valid & (_shifted(flat, dx, dy, -1) == flat)
    return count > 2


def antialiased(img, sib_img, sib_other, bg):
    """(h, w) bool: pixelmatch's anti-aliasing test on img (sib_* the
    many-siblings maps of img and of the other image)."""
    h, w = img.shape[:2]
    zeros = _on_border(h, w)
    low = np.zeros((h, w))
    high = np.zeros((h, w))
    low_at = np.zeros((h, w, 2), np.int64)
    high_at = np.zeros((h, w, 2), np.int64)
    gy, gx = np.mgrid[0:h, 0:w]
    for dx, dy in NEIGHBOURS:
        valid = _shifted(np.ones((h, w), bool), dx, dy, False)
        nb = _shifted(img, dx, dy, 255)
        # brightness of the neighbour less the centre's, over the centre's background
        d = yiq(*blended_diff(nb, img, bg))[0]
        d = np.where(valid, d, 0.0)
        zeros += valid & (d == 0.0)
        darker = valid & (d < low)  # strict: the first of a tie stays
        brighter = valid & (d > high)
        low = np.where(darker, d, low)
        high = np.where(brighter, d, high)
        where = np.stack([gy + dy, gx + dx], axis=-1)
        low_at = np.where(darker[..., None], where, low_at)
        high_at = np.where(brighter[..., None], where, high_at)
    solid = sib_img & sib_other
    return ((zeros <= 2) & (low < 0) & (high > 0)
            & (solid[low_at[..., 0], low_at[..., 1]] | solid[high_at[..., 0], high_at[..., 1]]))


def classify(a, b, threshold=0.1, include_aa=False, checkerboard=True):
    """(over, aa): (h, w) bool maps of the pixels over the threshold and
    of those excused as anti-aliasing; pixelmatch's count is
    (over & ~aa).sum()."""
    h, w = a.shape[:2]
    bg = backgrounds(h, w, checkerboard)
    over = np.abs(distance(a, b, bg)) > MAX_DELTA * threshold * threshold
    if include_aa or not over.any():
        return over, np.zeros((h, w), bool)
    sa, sb = many_siblings(a), many_siblings(b)
    aa = over & (antialiased(a, sa, sb, bg) | antialiased(b, sb, sa, bg))
    return over, aa


def count(a, b, threshold=0.1, include_aa=False, checkerboard=True):
    over, aa = classify(a, b, threshold, include_aa, checkerboard)
    return int((over & ~aa).sum())
