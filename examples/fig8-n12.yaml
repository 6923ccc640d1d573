# Paper figure 8 (right): mu = 0.4 + 0.5i at iteration depth 12: more detail, thinner strands,
# so a finer z-resolution.
fractal: {algebra: quaternion, mu: [0.4, 0.5, 0, 0], max_iterations: 12}
camera: {position: [0, 0, 4, 0], target: [0, 0, 0, 0], fov: 40}
march: {method: hybrid, z_resolution: 2000}
image: {width: 640, height: 480}
shading: {preset: paper}  # the paper's look: Lambert + Phong, one light, black background
