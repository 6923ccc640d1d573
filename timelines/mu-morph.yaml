# A sphere morphing into a convoluted Julia set: mu = 0 gives the unit ball; the constant then
# travels through the figure-1 and figure-5 sets to the dusty set of mu = -0.2 + 0.8i.
fps: 30
duration: 8
fractal: {mu: [0, 0, 0, 0], max_iterations: 8}
camera: {position: [0, 0, 3.2, 0], target: [0, 0, 0, 0], fov: 40}
image: {width: 1280, height: 720}
tracks:
  mu:
    - {time: 0, value: [0, 0, 0, 0], interp: smooth}
    - {time: 2.5, value: [-0.7, -0.2, 0, 0]}
    - {time: 5, value: [-0.803762, -0.40615, 0, 0]}
    - {time: 8, value: [-0.2, 0.8, 0, 0]}
