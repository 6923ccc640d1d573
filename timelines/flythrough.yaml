# A flight into the connected set mu = -0.125 + 0.744i (Douady's rabbit, in 4D) in the default
# look: in from the front, through the set's upper-left lobe (frames 93-104 have the eye inside:
# the interior colouring), down through the notch between the upper-left lobes, along the back of
# the set, out through the notch between the lower-right ones and round to face it again. The
# camera.position keys are the path's points (a Catmull-Rom curve through them); the view looks
# 0.35 s ahead along it and banks into the turns (camera.path, docs/flythrough.md).
fps: 30
duration: 12
fractal: {mu: [-0.125, 0.744, 0, 0], max_iterations: 8}
camera: {position: [0, 0.2, 3.2, 0], fov: 55, path: {look_ahead: 0.35, bank: 0.05}}
image: {width: 1280, height: 720}
tracks:
  camera.position:
    - {time: 0, value: [0, 0.1, 3.4, 0]}
    - {time: 2, value: [0, 0.1, 1.5, 0]}
    - {time: 3, value: [-0.15, 0.35, 0.95, 0]}
    - {time: 4, value: [-0.4, 0.8, 0.5, 0]}
    - {time: 5, value: [-0.45, 0.9, -0.15, 0]}
    - {time: 6, value: [-0.35, 0.7, -0.95, 0]}
    - {time: 7, value: [0.0, 0.1, -1.15, 0]}
    - {time: 8, value: [0.35, -0.55, -0.95, 0]}
    - {time: 9, value: [0.45, -0.9, -0.2, 0]}
    - {time: 10, value: [0.7, -0.7, 0.8, 0]}
    - {time: 11, value: [1.0, -0.35, 1.7, 0]}
    - {time: 12, value: [0.45, -0.05, 1.6, 0]}
