# Paper figure 8 (left): mu = 0.4 + 0.5i at iteration depth 8.
# The right-hand image goes to depth 12: --set fractal.max_iterations=12, or examples/fig8-n12.yaml.
fractal: {algebra: quaternion, mu: [0.4, 0.5, 0, 0], max_iterations: 8}
camera: {position: [0, 0, 4, 0], target: [0, 0, 0, 0], fov: 40}
march: {method: hybrid, z_resolution: 1000}
image: {width: 640, height: 480}
shading: {preset: paper}  # the paper's look: Lambert + Phong, one light, black background
