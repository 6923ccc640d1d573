# The four algebras one after another (paper section 8), each for two seconds, on the same
# constant: quaternions, Gintz's hypercomplex numbers (square), complexified quaternions (square,
# with square holes), and the paper's naive commutative rules (irregular). The camera turns a
# little so each shape shows its depth.
fps: 30
duration: 8
fractal: {mu: [-0.7323, -0.2179, 0.1, 0], max_iterations: 8}
camera: {position: [0.8, 0.6, 2.8, 0], target: [0, 0, 0, 0], fov: 45}
image: {width: 1280, height: 720}
tracks:
  fractal.algebra:
    - {time: 0, value: quaternion}
    - {time: 2, value: hypercomplex}
    - {time: 4, value: cquat}
    - {time: 6, value: commutative}
  camera.rotate.xz:
    - {time: 0, value: -20, interp: linear}
    - {time: 8, value: 20}
