# Paper figure 7: the naive commutative rules of eq. 15 with mu = -0.7323 - 0.2179i + 0.1j.
fractal: {algebra: commutative, mu: [-0.7323, -0.2179, 0.1, 0], max_iterations: 8}
camera: {position: [0, 0, 3, 0], target: [0, 0, 0, 0], fov: 40}
march: {method: hybrid, z_resolution: 1000}
image: {width: 640, height: 480}
shading: {preset: paper}  # the paper's look: Lambert + Phong, one light, black background
