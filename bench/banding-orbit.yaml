# The banding measurement's clip (docs/video.md): the default scene, a 90-degree orbit in 30 frames.
fps: 30
frames: 30
fractal: {mu: [-0.2, 0.8, 0, 0]}
image: {width: 1280, height: 720}
tracks:
  camera.rotate.xz:
    - {frame: 0, value: 0, interp: linear}
    - {frame: 30, value: 90}
