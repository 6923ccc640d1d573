#!/usr/bin/env python3
"""Where a frame's CPU time goes, from `perf record` data of whole julia4d processes, grouped by
function into the parts of docs/performance.md's table "Where the defaults' frame goes".

    perf record -F 4000 -o a.data -- bash -c 'for i in 1 2 3; do build/julia4d render \
        examples/default.yaml -o /tmp/x.png --threads 1; done'
    scripts/perf-shares.py a.data[,b.data...] FRAMES

prints each part's share of the process, its milliseconds a frame (at 4 kHz, FRAMES frames in
all the files together) and its share of the rendering: the PNG encoding, the kernel, the
set's fits and start-up are left out of the rendering."""
import collections
import re
import subprocess
import sys
datas = sys.argv[1].split(',')
out = ''.join(subprocess.run(['perf','report','-i',data,'--no-children','-n','--sort','dso,sym','--stdio','-q'],capture_output=True,text=True).stdout for data in datas)
rows=[]
for line in out.splitlines():
    m = re.match(r'\s*([\d.]+)%\s+(\d+)\s+(\S+)\s+\[(.)\]\s+(.*)', line)
    if m: rows.append((int(m.group(2)), m.group(3), m.group(4), m.group(5).strip()))
cats = [
 ('left out', lambda d,k,s: d.startswith('libz') or d.startswith('libpng') or k=='k' or 'Dither' in s or 'insideSet' in s or 'fitPalette' in s or 'fitLine' in s or 'lineEntries' in s or 'LightFit' in s or 'lightFit' in s or 'TimerResolution' in s or d.startswith('ld-') ),
 ('march', lambda d,k,s: any(x in s for x in ['MarchPacket','certifiedSkips','ConeStart','orbitsOf','PackTileRays','traceDepth','rowRays','rowIntervals','traceView','marchSecondSpans','closeUpHit','remarch','coneLean','marchRay','CertProbe','Refill'])),
 ('shadow rays', lambda d,k,s: 'ShadowRays' in s),
 ('gradient normals', lambda d,k,s: any(x in s for x in ['FieldPotential','gradientNormal','doubleGradient','gradientTaps'])),
 ('ambient occlusion', lambda d,k,s: any(x in s for x in ['FieldDistance','OcclusionLanes','occlusionOf'])),
 ('colouring', lambda d,k,s: any(x in s for x in ['ColorOrbits','surfaceColors','orbitColor','albedo','palette','Palette'])),
 ('lighting', lambda d,k,s: any(x in s for x in ['lightSurfaces','LightSamples','applyLightFill'])),
 ('shading setup', lambda d,k,s: any(x in s for x in ['shadeHits','shadeTile','shadeView','shadeAtLevels','writeShadePasses','CentreShading','TileRays','depthNormal'])),
 ('background', lambda d,k,s: any(x in s for x in ['missColor','BackgroundLanes','writeMiss'])),
 ('refiner', lambda d,k,s: any(x in s for x in ['pixelSamples','permute','Refiner','needsRefinement','quantile','SampleOffset','filterWeight'])),
 ('marks', lambda d,k,s: any(x in s for x in ['markRefinement','markRing'])),
 ('buffers', lambda d,k,s: 'memset' in s or 'memmove' in s or 'memcpy' in s),
]
tot=collections.OrderedDict((c,0.0) for c,_ in cats); tot['rest']=0.0
rest=collections.Counter()
for p,d,k,s in rows:
    for c,f in cats:
        if f(d,k,s): tot[c]+=p; break
    else:
        tot['rest']+=p; rest[s[:70]]+=p
render = sum(v for c,v in tot.items() if c!='left out')
allp = sum(tot.values())
frames = float(sys.argv[2]) if len(sys.argv) > 2 else 6; hz = 4000.0
for c,v in tot.items():
    print(f'{c:20s} {100*v/allp:6.2f}% of process {1000*v/hz/frames:7.1f} ms/frame' + ('' if c=='left out' else f'  {100*v/render:5.1f}% of rendering'))
print(f'rendering {1000*render/hz/frames:.1f} ms/frame, process {1000*allp/hz/frames:.1f} ms/frame')
print('rest top:', rest.most_common(8))
