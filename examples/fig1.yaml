# Paper figure 1: the quaternion Julia set of mu = -0.7 - 0.2i, the 3D cousin of the
# familiar 2D Julia set of the same constant.
fractal: {algebra: quaternion, mu: [-0.7, -0.2, 0, 0], max_iterations: 8}
camera: {position: [0, 0, 3, 0], target: [0, 0, 0, 0], fov: 40}
march: {method: hybrid, z_resolution: 1000}
image: {width: 640, height: 480}
shading: {preset: paper}  # the paper's look: Lambert + Phong, one light, black background
