#!/usr/bin/python3
"""Measures how a video keeps a background gradient (banding, chroma levels, I-frame breathing).

    scripts/measure-banding.py VIDEO --alpha 'frames/a_%05d.exr' [--check] [--json FILE]
                               [--crop X,Y,W,H,FRAME --crop-out crop.png]

VIDEO is decoded by ffmpeg in its own pixel format (8-bit or 10-bit 4:2:0, 4:2:2 or 4:4:4);
the background is where the render's alpha is 0 in the matching EXR frame (`julia4d animate
TIMELINE -o 'frames/a_%05d.exr' --passes none`), shrunk by a margin so that the coding of the
set's edges does not count. Values are in 8-bit code values whatever the stream's depth.

- flat run: for each row, the longest run of equal luma values over consecutive background
  pixels; the median over the rows of every frame (a dithered gradient has short runs; a banded
  one has runs as wide as its steps).
- chroma levels: for each frame, the mean Cb (Cr) of each background row of the chroma plane
  (what the eye averages a dithered row to), rounded to 1/8 code value; the values that hold
  a band at least 1/45 of the plane's rows tall (16 px at 720 lines; the rows where a banded
  gradient's ragged step edges cross give lone in-between means, which do not count), the
  fewest over the frames. A row that is one flat value gives whole code values only, so a
  banded gradient has as many levels as it spans code values (the default background spans
  6 Cb and 3 Cr, so 8-bit code values alone can never reach 12); the count of distinct code
  values is printed too.
- breathing: at each I-frame after the first, the share of background pixels (of this frame
  and the one before) whose luma changed by more than 1, against the largest share on the
  other frames.

--check exits 1 unless flat run <= 6 px, both chroma levels >= 12, and breathing <= 3% at
every I-frame (the targets of issue 32). Needs Debian's python3-numpy and ffmpeg/ffprobe.
"""
import argparse
import collections
import json
import subprocess
import sys

import numpy as np

MARGIN = 4  # pixels of background next to the set left out


def probe(video):
    out = subprocess.run(["ffprobe", "-v", "error", "-select_streams", "v:0", "-show_entries",
                          "stream=width,height,pix_fmt", "-of", "json", video],
                         check=True, capture_output=True, text=True).stdout
    s = json.loads(out)["streams"][0]
    types = subprocess.run(["ffprobe", "-v", "error", "-select_streams", "v:0", "-show_entries",
                            "frame=pict_type", "-of", "csv=p=0", video],
                           check=True, capture_output=True, text=True).stdout.split()
    return s["width"], s["height"], s["pix_fmt"], [t.strip(",") for t in types]


def decode(video, w, h, pix_fmt):
    """The frames as (Y, Cb, Cr) float arrays in 8-bit code values."""
    deep = "10" in pix_fmt or "12" in pix_fmt or "16" in pix_fmt
    sub = "444" if "444" in pix_fmt else "422" if "422" in pix_fmt else "420"
    fmt = {"420": "yuv420p", "422": "yuv422p", "444": "yuv444p"}[sub] + ("10le" if deep else "")
    raw = subprocess.run(["ffmpeg", "-v", "error", "-i", video, "-f", "rawvideo", "-pix_fmt", fmt, "-"],
                         check=True, capture_output=True).stdout
    data = np.frombuffer(raw, dtype=np.uint16 if deep else np.uint8).astype(np.float64)
    if deep:
        data /= 4
    cw = w // 2 if sub != "444" else w
    ch = h // 2 if sub == "420" else h
    size = w * h + 2 * cw * ch
    frames = []
    for f in range(len(data) // size):
        d = data[f * size:(f + 1) * size]
        y = d[:w * h].reshape(h, w)
        cb = d[w * h:w * h + cw * ch].reshape(ch, cw)
        cr = d[w * h + cw * ch:].reshape(ch, cw)
        frames.append((y, cb, cr))
    return frames


def background(alpha_pattern, index, w, h):
    """True where alpha is 0 and so is every pixel within MARGIN."""
    path = alpha_pattern % index
    raw = subprocess.run(["ffmpeg", "-v", "error", "-i", path, "-f", "rawvideo", "-pix_fmt", "gbrapf32le", "-"],
                         check=True, capture_output=True).stdout
    a = np.frombuffer(raw, dtype=np.float32).reshape(4, h, w)[3]
    bg = a <= 0
    grown = bg.copy()
    for dy in range(-MARGIN, MARGIN + 1):
        for dx in range(-MARGIN, MARGIN + 1):
            grown &= np.roll(np.roll(bg, dy, 0), dx, 1)
    grown[:MARGIN, :] = grown[-MARGIN:, :] = False
    grown[:, :MARGIN] = grown[:, -MARGIN:] = False
    return grown


def longest_runs(y, bg, min_pixels=64):
    """Per row with at least min_pixels background pixels: the longest run of equal values."""
    same = (y[:, 1:] == y[:, :-1]) & bg[:, 1:] & bg[:, :-1]
    runs = []
    for r in np.flatnonzero(bg.sum(axis=1) >= min_pixels):
        breaks = np.flatnonzero(~same[r])
        edges = np.concatenate(([-1], breaks, [same.shape[1]]))
        runs.append(int(np.diff(edges).max()))
    return runs


def chroma_levels(c, bgc, min_pixels=32):
    """Row means to 1/8 code value that hold a band of rows, and the distinct code values."""
    rows = [c[r][bgc[r]] for r in range(c.shape[0]) if bgc[r].sum() >= min_pixels]
    if not rows:
        return 0, 0
    held = collections.Counter(round(8 * float(v.mean())) for v in rows)
    band = max(2, c.shape[0] // 45)  # rows: 16 px of a 720-line picture
    raw = len(np.unique(np.concatenate(rows)))
    return sum(1 for n in held.values() if n >= band), raw


def measure(video, alpha_pattern):
    w, h, pix_fmt, types = probe(video)
    frames = decode(video, w, h, pix_fmt)
    if len(types) != len(frames):
        sys.exit(f"{video}: {len(frames)} frames decoded but {len(types)} frame types")
    masks = [background(alpha_pattern, i, w, h) for i in range(len(frames))]
    runs, cb_levels, cr_levels, cb_raw, cr_raw, changed = [], [], [], [], [], []
    for i, ((y, cb, cr), bg) in enumerate(zip(frames, masks)):
        runs += longest_runs(y, bg)
        ch, cw = cb.shape
        sy, sx = h // ch, w // cw  # chroma subsampling
        bgc = np.ones((ch, cw), dtype=bool)
        for dy in range(sy):
            for dx in range(sx):
                bgc &= bg[dy::sy, dx::sx][:ch, :cw]
        n, r = chroma_levels(cb, bgc)
        cb_levels.append(n)
        cb_raw.append(r)
        n, r = chroma_levels(cr, bgc)
        cr_levels.append(n)
        cr_raw.append(r)
        if i > 0:
            both = bg & masks[i - 1]
            diff = np.abs(y - frames[i - 1][0]) > 1
            changed.append((i, types[i], float((diff & both).sum()) / max(1, int(both.sum()))))
    iframes = [(i, c) for i, t, c in changed if t == "I"]
    others = [c for i, t, c in changed if t != "I"]
    return {
        "video": video, "pix_fmt": pix_fmt, "frames": len(frames),
        "i_frames": [i for i, t in enumerate(types) if t == "I"],
        "flat_run_median_px": float(np.median(runs)) if runs else 0.0,
        "flat_run_p90_px": float(np.percentile(runs, 90)) if runs else 0.0,
        "cb_levels": min(cb_levels), "cr_levels": min(cr_levels),
        "cb_code_values": min(cb_raw), "cr_code_values": min(cr_raw),
        "iframe_changed": {str(i): c for i, c in iframes},
        "iframe_changed_max": max((c for _, c in iframes), default=0.0),
        "other_changed_max": max(others, default=0.0),
    }


def stretched_crop(video, spec, out):
    """A crop of one decoded frame, contrast stretched to the full range, 4x nearest neighbour."""
    x, y, w, h, frame = (int(v) for v in spec.split(","))
    # 16-bit RGB, so a 10-bit stream's steps are not those of an 8-bit conversion.
    vf = (f"select=eq(n\\,{frame}),crop={w}:{h}:{x}:{y},format=rgb48le,"
          f"scale={4 * w}:{4 * h}:flags=neighbor")
    raw = subprocess.run(["ffmpeg", "-v", "error", "-i", video, "-vf", vf, "-frames:v", "1", "-f", "rawvideo",
                          "-pix_fmt", "rgb48le", "-"], check=True, capture_output=True).stdout
    img = np.frombuffer(raw, dtype=np.uint16).reshape(4 * h, 4 * w, 3).astype(np.float64) / 257
    lo, hi = np.percentile(img, 1), np.percentile(img, 99)
    img = np.clip((img - lo) * 255 / max(1.0, hi - lo), 0, 255).astype(np.uint8)
    subprocess.run(["ffmpeg", "-v", "error", "-y", "-f", "rawvideo", "-pix_fmt", "rgb24", "-s", f"{4 * w}x{4 * h}",
                    "-i", "-", out], input=img.tobytes(), check=True)


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("video")
    p.add_argument("--alpha", required=True, help="the render's EXR frames, a printf pattern")
    p.add_argument("--check", action="store_true", help="exit 1 unless the targets are met")
    p.add_argument("--json", help="also write the figures to this file")
    p.add_argument("--crop", help="X,Y,W,H,FRAME of a stretched-contrast crop (4x) to write to --crop-out")
    p.add_argument("--crop-out")
    a = p.parse_args()
    m = measure(a.video, a.alpha)
    print(f"{m['video']}: {m['pix_fmt']}, {m['frames']} frames, I-frames at {m['i_frames']}")
    print(f"  luma flat run per row: median {m['flat_run_median_px']:.0f} px, 90th percentile "
          f"{m['flat_run_p90_px']:.0f} px")
    print(f"  chroma levels over the height (row means to 1/8 code value): Cb {m['cb_levels']}, "
          f"Cr {m['cr_levels']} (distinct code values: Cb {m['cb_code_values']}, Cr {m['cr_code_values']})")
    ic = ", ".join(f"{i}: {100 * c:.1f}%" for i, c in m["iframe_changed"].items()) or "none after the first"
    print(f"  background pixels changing beyond +-1: at I-frames {ic}; other frames at most "
          f"{100 * m['other_changed_max']:.1f}%")
    if a.json:
        with open(a.json, "w") as f:
            json.dump(m, f, indent=1)
    if a.crop:
        stretched_crop(a.video, a.crop, a.crop_out)
    if a.check:
        bad = []
        if m["flat_run_median_px"] > 6:
            bad.append(f"median flat run {m['flat_run_median_px']:.0f} px > 6")
        if m["cb_levels"] < 12 or m["cr_levels"] < 12:
            bad.append(f"chroma levels Cb {m['cb_levels']} Cr {m['cr_levels']} < 12")
        if m["iframe_changed_max"] > 0.03:
            bad.append(f"I-frame breathing {100 * m['iframe_changed_max']:.1f}% > 3%")
        if bad:
            print("FAIL: " + "; ".join(bad))
            return 1
        print("OK")
    return 0


if __name__ == "__main__":
    sys.exit(main())
