#!/usr/bin/env python3
"""Renders the README's motion blur and depth of field picture, docs/motion-blur-pair.png.

Above: frame 10 of an orbit of 3 degrees a frame about the default scene, sharp and at
camera.shutter 0.5; below: the default scene through a pinhole and through a lens of aperture
0.06 focused at 2.0. Each is rendered at 480x270 and shown at 360x202.

    scripts/motion-blur-pair.py [build/julia4d] [docs/motion-blur-pair.png]

Needs Pillow (/usr/bin/python3 on Debian: python3-pil).
"""
import os
import subprocess
import sys
import tempfile

from PIL import Image

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)


def main():
    binary = sys.argv[1] if len(sys.argv) > 1 else os.path.join(ROOT, "build", "julia4d")
    target = sys.argv[2] if len(sys.argv) > 2 else os.path.join(ROOT, "docs", "motion-blur-pair.png")
    scene = os.path.join(ROOT, "examples", "default.yaml")
    with tempfile.TemporaryDirectory() as tmp:
        orbit = os.path.join(tmp, "orbit.yaml")
        with open(orbit, "w") as f:
            f.write(f"scene: {scene}\nfps: 30\nduration: 1\nimage: {{width: 480, height: 270}}\n"
                    "tracks:\n  camera.rotate.xz:\n"
                    "    - {time: 0, value: 0, interp: linear}\n    - {time: 1, value: 90}\n")
        size = ["--width", "480", "--height", "270"]
        shots = [
            [orbit, "--frame", "10"],
            [orbit, "--frame", "10", "--set", "camera.shutter=0.5"],
            [scene] + size,
            [scene] + size + ["--set", "camera.aperture=0.06", "--set", "camera.focus_distance=2.0"],
        ]
        tiles = []
        for k, args in enumerate(shots):
            out = os.path.join(tmp, f"{k}.png")
            subprocess.run([binary, "render"] + args + ["-o", out], check=True)
            tiles.append(Image.open(out).convert("RGB").resize((360, 202), Image.LANCZOS))
        sheet = Image.new("RGB", (720, 405), (0, 0, 0))
        for k, tile in enumerate(tiles):
            sheet.paste(tile, ((k % 2) * 360, (k // 2) * 203))
        sheet.save(target, optimize=True)
    print(target)


if __name__ == "__main__":
    main()
