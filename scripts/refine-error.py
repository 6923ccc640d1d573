#!/usr/bin/python3
"""Error of delivered 8-bit frames against a reference frame (issue 36, round five).

    scripts/refine-error.py REFERENCE.png TEST.png [TEST.png ...] [--worst N] [--crop OUT.png [--at X,Y]]

For each TEST, in the delivered 8-bit sRGB values (every channel, 0..255): PSNR over RGB, the
largest error, the 99.9th percentile of the per-pixel largest channel error, and the count of
pixels off by more than 8/255 in some channel. --worst N prints the N worst pixels' positions.
--crop OUT.png writes a 48x48 window around the worst pixel of the first TEST (or around X,Y with
--at X,Y): a top row of REFERENCE and each TEST, a bottom row of each TEST's difference (x4),
enlarged 6x by nearest neighbour.
Needs numpy and OpenImageIO's Python module (Debian: python3-numpy, python3-openimageio).
"""
import sys

import numpy as np
import OpenImageIO as oiio


def load(path):
    buf = oiio.ImageBuf(path)
    px = buf.get_pixels(oiio.UINT8)
    if px is None or px.size == 0:
        sys.exit(f"{path}: cannot read: {buf.geterror()}")
    return px[:, :, :3].astype(np.int32)


def measure(ref, img):
    d = np.abs(ref - img)
    mse = float(np.mean(d.astype(np.float64) ** 2))
    psnr = float("inf") if mse == 0 else 10 * np.log10(255.0 ** 2 / mse)
    per = d.max(axis=2)
    return psnr, int(per.max()), float(np.percentile(per, 99.9)), int((per > 8).sum()), per


def crop(ref, imgs, at, out, half=24, zoom=6):
    x, y = at
    h, w = ref.shape[:2]
    y0 = int(np.clip(y - half, 0, max(0, h - 2 * half)))
    x0 = int(np.clip(x - half, 0, max(0, w - 2 * half)))
    win = (slice(y0, y0 + 2 * half), slice(x0, x0 + 2 * half))
    big = lambda t: np.kron(t, np.ones((zoom, zoom, 1), dtype=np.int32))
    top = [ref[win]] + [i[win] for i in imgs]
    bottom = [np.zeros_like(ref[win])] + [np.clip(np.abs(ref - i)[win] * 4, 0, 255) for i in imgs]
    grid = np.concatenate([np.concatenate([big(t) for t in r], axis=1) for r in (top, bottom)], axis=0)
    grid = np.ascontiguousarray(grid.astype(np.uint8))
    spec = oiio.ImageSpec(grid.shape[1], grid.shape[0], 3, oiio.UINT8)
    o = oiio.ImageOutput.create(out)
    o.open(out, spec)
    o.write_image(grid)
    o.close()
    print(f"  crop of ({x0},{y0})-({x0 + 2 * half},{y0 + 2 * half}) around ({x},{y}) -> {out}")


def main(argv):
    worst, out, at, files = 0, None, None, []
    it = iter(argv)
    for a in it:
        if a == "--worst":
            worst = int(next(it))
        elif a == "--crop":
            out = next(it)
        elif a == "--at":
            at = tuple(int(v) for v in next(it).split(","))
        else:
            files.append(a)
    if len(files) < 2:
        sys.exit(__doc__)
    ref = load(files[0])
    print("file\tPSNR_dB\tmax\tp99.9\tover8")
    imgs = []
    for k, f in enumerate(files[1:]):
        img = load(f)
        if img.shape != ref.shape:
            sys.exit(f"{f}: size {img.shape} differs from the reference's {ref.shape}")
        psnr, mx, p999, over, per = measure(ref, img)
        print(f"{f}\t{psnr:.2f}\t{mx}\t{p999:.1f}\t{over}")
        if worst:
            ys, xs = np.unravel_index(np.argsort(per, axis=None)[::-1][:worst], per.shape)
            print("  worst:", " ".join(f"({x},{y}):{per[y, x]}" for x, y in zip(xs, ys)))
        imgs.append(img)
        if k == 0 and at is None:
            yy, xx = np.unravel_index(np.argmax(per), per.shape)
            at = (int(xx), int(yy))
    if out:
        crop(ref, imgs, at, out)


if __name__ == "__main__":
    main(sys.argv[1:])
