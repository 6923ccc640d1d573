#!/usr/bin/env python3
"""Where a frame's CPU time goes, from `perf record` data of whole julia4d processes, grouped by
function into the parts of docs/performance.md's table "Where the defaults' frame goes".

    perf record -F 4000 -o a.data -- bash -c 'for i in 1 2 3; do build/julia4d render \\
        examples/default.yaml -o /tmp/x.png --threads 1; done'
    scripts/perf-shares.py a.data[,b.data...] FRAMES

prints each part's share of the process, its milliseconds a frame (at 4 kHz, FRAMES frames in
all the files together) and its share of the rendering: the PNG encoding, the kernel, the
set's fits and start-up are left out of the rendering."""
import collections
import re
import subprocess
import sys

HZ = 4000.0

# (part, substrings of the function names it takes), the first that matches wins.
PARTS = [
    ('march', ['MarchPacket', 'certifiedSkips', 'ConeStart', 'orbitsOf', 'PackTileRays', 'traceDepth', 'rowRays',
               'rowIntervals', 'traceView', 'marchSecondSpans', 'closeUpHit', 'remarch', 'coneLean', 'marchRay',
               'CertProbe', 'Refill']),
    ('shadow rays', ['ShadowRays']),
    ('gradient normals', ['FieldPotential', 'gradientNormal', 'doubleGradient', 'gradientTaps']),
    ('ambient occlusion', ['FieldDistance', 'OcclusionLanes', 'occlusionOf']),
    ('colouring', ['ColorOrbits', 'surfaceColors', 'orbitColor', 'albedo', 'palette', 'Palette']),
    ('lighting', ['lightSurfaces', 'LightSamples', 'applyLightFill']),
    ('shading setup', ['shadeHits', 'shadeTile', 'shadeView', 'shadeAtLevels', 'writeShadePasses', 'CentreShading',
                       'TileRays', 'depthNormal']),
    ('background', ['missColor', 'BackgroundLanes', 'writeMiss']),
    ('refiner', ['pixelSamples', 'permute', 'Refiner', 'needsRefinement', 'quantile', 'SampleOffset',
                 'filterWeight']),
    ('marks', ['markRefinement', 'markRing']),
    ('buffers', ['memset', 'memmove', 'memcpy']),
]
# Not the rendering: the PNG encoding, the kernel, the set's fits, start-up.
LEFT_OUT = ['Dither', 'insideSet', 'fitPalette', 'fitLine', 'lineEntries', 'LightFit', 'lightFit', 'TimerResolution']


def part(dso, kind, sym):
    if dso.startswith(('libz', 'libpng', 'ld-')) or kind == 'k' or any(x in sym for x in LEFT_OUT):
        return 'left out'
    for name, keys in PARTS:
        if any(x in sym for x in keys):
            return name
    return 'rest'


def main():
    files, frames = sys.argv[1].split(','), float(sys.argv[2]) if len(sys.argv) > 2 else 6
    samples = collections.OrderedDict((p, 0) for p in ['left out'] + [n for n, _ in PARTS] + ['rest'])
    rest = collections.Counter()
    for data in files:
        out = subprocess.run(['perf', 'report', '-i', data, '--no-children', '-n', '--sort', 'dso,sym', '--stdio',
                              '-q'], capture_output=True, text=True, check=True).stdout
        for line in out.splitlines():
            m = re.match(r'\s*[\d.]+%\s+(\d+)\s+(\S+)\s+\[(.)\]\s+(.*)', line)
            if not m:
                continue
            n, dso, kind, sym = int(m.group(1)), m.group(2), m.group(3), m.group(4).strip()
            p = part(dso, kind, sym)
            samples[p] += n
            if p == 'rest':
                rest[sym[:70]] += n
    total = sum(samples.values())
    render = total - samples['left out']
    for p, n in samples.items():
        line = f'{p:20s} {100 * n / total:6.2f}% of process {1000 * n / HZ / frames:7.1f} ms/frame'
        if p != 'left out':
            line += f'  {100 * n / render:5.1f}% of rendering'
        print(line)
    print(f'rendering {1000 * render / HZ / frames:.1f} ms/frame, process {1000 * total / HZ / frames:.1f} ms/frame')
    print('the rest, most:', rest.most_common(8))


if __name__ == '__main__':
    main()
