# A 3D flyby: the camera swings around the figure-5 set and dips below it, all in x, y, z
# (w stays 0), so this is the view Norton and Hart et al. had, in motion.
fps: 30
duration: 6
fractal: {mu: [-0.803762, -0.40615, 0, 0], max_iterations: 8}
camera: {position: [0, 0.5, 3, 0], target: [0, 0, 0, 0], fov: 40}
image: {width: 1280, height: 720}
tracks:
  camera.rotate.xz:
    - {time: 0, value: 0, interp: linear}
    - {time: 6, value: 180}
  camera.position.y:
    - {time: 0, value: 0.5, interp: smooth}
    - {time: 3, value: -1.2}
    - {time: 6, value: 0.5}
  camera.fov:
    - {time: 0, value: 40, interp: ease}
    - {time: 3, value: 50}
    - {time: 6, value: 40}
