# Paper figure 6 (left): mu = -0.7323 - 0.2179i seen from (-2, 1, 5, 0).
# The right-hand image is the same set from w = 8: examples/fig6-w8.yaml.
fractal: {algebra: quaternion, mu: [-0.7323, -0.2179, 0, 0], max_iterations: 8}
camera: {position: [-2, 1, 5, 0], target: [0, 0, 0, 0], fov: 30}
march: {method: hybrid, z_resolution: 1000}
image: {width: 640, height: 480}
shading: {preset: paper}  # the paper's look: Lambert + Phong, one light, black background
