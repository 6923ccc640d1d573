#!/usr/bin/env python3
"""The colour-across-constants table (issue 31): renders the default camera and look at 320x180
for mu in {(-0.2, 0.8), (-0.125, 0.744), (-1, 0.2)} x n in {8, 12, 20} and compares each set's
median sRGB luma (Rec. 709 weights) and the hue histogram of its saturated pixels (12 bins of 30
degrees; HSV saturation >= 0.25, value >= 20/255) with the default scene's (mu = (-0.2, 0.8),
n = 8). The set's pixels are those it covers whole: rendered with a transparent background
(misses exactly black), a pixel that is a hit and whose four neighbours are hits too.

  scripts/palette-table.py JULIA4D [--set key=value ...] [--keep DIR] [--check]

--check exits 1 unless every case keeps its luma within 0.7x-1.3x and its hue histogram within
a total-variation distance of 0.3. Standard library only (PNG decoded with zlib)."""
import argparse
import colorsys
import os
import struct
import subprocess
import sys
import tempfile
import zlib

CASES = [(r, i, n) for (r, i) in [(-0.2, 0.8), (-0.125, 0.744), (-1, 0.2)] for n in (8, 12, 20)]


def read_png(path):
    """8-bit RGB or RGBA PNG (non-interlaced) -> (width, height, channels, rows of bytes)."""
    data = open(path, "rb").read()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", path
    pos, idat, width = 8, b"", 0
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            width, height, depth, ctype, _, _, interlace = struct.unpack(">IIBBBBB", body)
            assert depth == 8 and ctype in (2, 6) and interlace == 0, "want 8-bit RGB(A)"
            bpp = 3 if ctype == 2 else 4
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    raw, stride = zlib.decompress(idat), width * bpp
    rows, prev = [], bytearray(stride)
    for y in range(height):
        f, line = raw[y * (stride + 1)], bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for x in range(stride):
            a = line[x - bpp] if x >= bpp else 0
            b, c = prev[x], prev[x - bpp] if x >= bpp else 0
            if f == 1:
                line[x] = (line[x] + a) & 255
            elif f == 2:
                line[x] = (line[x] + b) & 255
            elif f == 3:
                line[x] = (line[x] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[x] = (line[x] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append(bytes(line))
        prev = line
    return width, height, bpp, rows


def stats(path):
    width, height, bpp, rows = read_png(path)
    lumas, hist, sat = [], [0] * 12, 0

    def covered(x, y):  # misses are exactly black with a transparent background
        return 0 <= x < width and 0 <= y < height and any(rows[y][bpp * x:bpp * x + 3])

    for y, row in enumerate(rows):
        for x in range(width):
            r, g, b = row[bpp * x:bpp * x + 3]
            # The set covers the pixel whole: it and its four neighbours are hits.
            if not all(covered(x + dx, y + dy) for dx, dy in ((0, 0), (1, 0), (-1, 0), (0, 1), (0, -1))):
                continue
            lumas.append(0.2126 * r + 0.7152 * g + 0.0722 * b)
            mx, mn = max(r, g, b), min(r, g, b)
            if mx < 20 or mx - mn < 0.25 * mx:
                continue
            h = colorsys.rgb_to_hsv(r / 255, g / 255, b / 255)[0]
            hist[min(11, int(h * 12))] += 1
            sat += 1
    lumas.sort()
    return lumas[len(lumas) // 2] if lumas else 0.0, [v / sat for v in hist] if sat else hist


def render(exe, r, i, n, sets, out):
    cmd = [exe, "render", "-", "-o", out, "--width", "320", "--height", "180",
           "--set", f"fractal.mu=[{r},{i},0,0]", "--set", f"fractal.max_iterations={n}",
           "--set", "image.background=transparent"]
    for s in sets:
        cmd += ["--set", s]
    subprocess.run(cmd, input=b"{}\n", check=True)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("julia4d")
    ap.add_argument("--set", action="append", default=[])
    ap.add_argument("--keep")
    ap.add_argument("--check", action="store_true")
    a = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        out = a.keep or tmp
        os.makedirs(out, exist_ok=True)
        ref_png = os.path.join(out, "reference.png")
        render(a.julia4d, -0.2, 0.8, 8, a.set, ref_png)
        ref_luma, ref_hist = stats(ref_png)
        passed = 0
        print(f"reference: median luma {ref_luma:.1f}")
        print("mu              n   luma   ratio  TV     pass")
        for r, i, n in CASES:
            png = os.path.join(out, f"mu{r}_{i}_n{n}.png")
            render(a.julia4d, r, i, n, a.set, png)
            luma, hist = stats(png)
            ratio = luma / ref_luma
            tv = 0.5 * sum(abs(p - q) for p, q in zip(hist, ref_hist))
            ok = 0.7 <= ratio <= 1.3 and tv <= 0.3
            passed += ok
            print(f"({r}, {i})".ljust(15), f"{n:2d}  {luma:5.1f}  {ratio:5.2f}  {tv:5.2f}  {'yes' if ok else 'no'}")
        print(f"{passed} of {len(CASES)} pass")
    return 1 if a.check and passed < len(CASES) else 0


if __name__ == "__main__":
    sys.exit(main())
