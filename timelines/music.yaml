# Moves to music and to formulas: the soundtrack (music.flac, synthesised by
# scripts/make-music.py: a kick on every beat, a hi-hat between, a bass line) is muxed into the
# video, and its bands drive the set. The kick (40-120 Hz) swells the j component of mu, the
# hi-hat (4-8 kHz) narrows the view, the bass notes (100-200 Hz) tint the palette's middle
# stop toward rose (the default orbit_trap colouring takes its colours from it); formulas turn
# the camera once around the x-w plane over the song and rock it in y-w, and a 2 Hz wobble (the
# beat) rides on a keyed path of mu.i.  julia4d animate timelines/music.yaml -o music.mp4
audio: music.flac
fps: 30
duration: audio                # the song's length: 8 s, 240 frames
fractal: {mu: [-0.2, 0.8, 0, 0], max_iterations: 8}
camera: {position: [0, 0, 3.2, 0], target: [0, 0, 0, 0], fov: 40}
image: {width: 1280, height: 720}
tracks:
  fractal.mu.j: {audio: {band: [30, 90], attack: 0.02, release: 0.2, range: [0, 0.18]}}
  camera.fov: {audio: {band: [4000, 8000], attack: 0.005, release: 0.12, range: [40, 37.5]}}
  shading.palette.mid.b: {audio: {band: [100, 200], attack: 0.05, release: 0.6, range: [0.1, 0.45]}}
  camera.rotate.xw: {expr: "360*t/T"}
  camera.rotate.yw: {expr: "10*sin(2*pi*t/4) + 4*noise(t)"}
  fractal.mu.i:
    keys:
      - {time: 0, value: 0.8, interp: smooth}
      - {time: 4, value: 0.6}
      - {time: 8, value: 0.8}
    add: "0.015*sin(2*pi*2*t)"
