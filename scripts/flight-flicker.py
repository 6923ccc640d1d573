#!/usr/bin/env python3
"""Issue 31's flicker measure over a whole flight: renders the flight along the centre ray of
mu = (-0.125, 0.744, 0, 0) in the default look, FRAMES stills from 2 units to 0.008 units of the
surface (distance_k = 2 (0.008 / 2)^(k / (FRAMES - 1)), as tests/render/closeup_test.cpp's
flightFrame), and prints, for every 5 consecutive frames, the share of pixels whose
frame-to-frame luma change (8-bit, Rec. 709 weights, changes above 6/255) flips its sign three
or more times (tests/flicker.h), the worst window and how many windows exceed 0.1%.

  scripts/flight-flicker.py JULIA4D [--frames 120] [--first K] [--last K] [--set key=value ...]
                            [--keep DIR] [--check]

--first/--last render only frames K.. of the FRAMES-frame flight (its far stretch: --last 40).
--check exits 1 when a window exceeds 0.1%. docs/flight-flicker.md ("What takes it out")
has what the measure shows. Standard library only (PNGs read with palette-table.py's
reader)."""
import argparse
import importlib.util
import os
import re
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
_spec = importlib.util.spec_from_file_location("palette_table", os.path.join(HERE, "palette-table.py"))
_palette_table = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(_palette_table)
read_png = _palette_table.read_png

MU = "[-0.125, 0.744, 0, 0]"


def surface_z(julia, work):
    """Where the ray from (0, 0, 3, 0) toward the origin enters the set: the depth of the one
    pixel of a 1x1 frame (its centre ray is the axis), bisected 30 times; fixed membership, as the
    tests' flightFrame, whatever --set says."""
    scene = os.path.join(work, "axis.yaml")
    with open(scene, "w") as f:
        f.write(f"fractal: {{mu: {MU}}}\nimage: {{width: 1, height: 1}}\n")
    out = subprocess.run([julia, "render", scene, "--pixel", "0,0", "-o", os.path.join(work, "axis.png"),
                          "--set", "march.post_steps=30"], capture_output=True, text=True, check=True)
    depth = float(re.search(r"^depth: (\S+)", out.stdout, re.M).group(1))
    return 3.0 - depth


def lumas(path):
    w, h, bpp, rows = read_png(path)
    return [0.2126 * r[i] + 0.7152 * r[i + 1] + 0.0722 * r[i + 2] for r in rows for i in range(0, w * bpp, bpp)], w


def flicker(frames, first):
    """tests/flicker.h's flickerShare: pixels whose big changes flip sign three times over 5 frames."""
    count, where = 0, []
    for i in range(len(frames[first])):
        flips, last = 0, 0
        for f in range(first, first + 4):
            change = frames[f + 1][i] - frames[f][i]
            if abs(change) <= 6:
                continue
            sign = 1 if change > 0 else -1
            flips += last != 0 and sign != last
            last = sign
        if flips >= 3:
            count += 1
            where.append(i)
    return count / len(frames[first]), where


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("julia4d")
    ap.add_argument("--frames", type=int, default=120)
    ap.add_argument("--first", type=int, default=0)
    ap.add_argument("--last", type=int, default=None)
    ap.add_argument("--width", type=int, default=320)
    ap.add_argument("--height", type=int, default=180)
    ap.add_argument("--set", action="append", default=[], help="key=value for every frame")
    ap.add_argument("--keep", help="write the frames here")
    ap.add_argument("--check", action="store_true")
    a = ap.parse_args()
    last = a.frames - 1 if a.last is None else min(a.last, a.frames - 1)
    extra = [x for kv in a.set for x in ("--set", kv)]
    with tempfile.TemporaryDirectory() as tmp:
        work = a.keep or tmp
        os.makedirs(work, exist_ok=True)
        z = surface_z(a.julia4d, work)
        scene = os.path.join(work, "flight.yaml")
        with open(scene, "w") as f:
            f.write(f"fractal: {{mu: {MU}}}\nimage: {{width: {a.width}, height: {a.height}}}\n")
        frames, width = [], a.width
        for k in range(a.first, last + 1):
            distance = 2.0 * (0.008 / 2.0) ** (k / (a.frames - 1))
            png = os.path.join(work, f"f{k:04d}.png")
            subprocess.run([a.julia4d, "render", scene, "-o", png, "--set", f"camera.position=[0,0,{z + distance!r},0]"]
                           + extra, check=True, capture_output=True)
            frames.append(lumas(png)[0])
    shares = [flicker(frames, s) for s in range(len(frames) - 4)]
    over = [(a.first + s, v) for s, (v, _) in enumerate(shares) if v > 0.001]
    worst = max(range(len(shares)), key=lambda s: shares[s][0])
    xs = [i % width for i in shares[worst][1]]
    ys = [i // width for i in shares[worst][1]]
    print(f"surface z {z:.12f}; frames {a.first}..{last} of {a.frames}; {len(shares)} windows of 5")
    print("windows above 0.05%: " + " ".join(f"{a.first + s}:{v * 100:.3f}%" for s, (v, _) in enumerate(shares)
                                              if v > 0.0005))
    box = f" in x {min(xs)}..{max(xs)}, y {min(ys)}..{max(ys)}" if xs else ""
    print(f"worst window: frames {a.first + worst}..{a.first + worst + 4}, {shares[worst][0] * 100:.3f}% "
          f"({len(xs)} pixels{box}); windows over 0.1%: {len(over)}")
    return 1 if a.check and over else 0


if __name__ == "__main__":
    sys.exit(main())
