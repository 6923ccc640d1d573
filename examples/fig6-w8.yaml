# Paper figure 6 (right): the same set from (-2, 1, 5, 8). The camera is further away in the
# fourth dimension, so the set looks smaller, and the rays cross it at a slant in w.
fractal: {algebra: quaternion, mu: [-0.7323, -0.2179, 0, 0], max_iterations: 8}
camera: {position: [-2, 1, 5, 8], target: [0, 0, 0, 0], fov: 30}
march: {method: hybrid, z_resolution: 1000}
image: {width: 640, height: 480}
shading: {preset: paper}  # the paper's look: Lambert + Phong, one light, black background
