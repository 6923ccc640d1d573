# Paper figure 9 (top): mu = -0.8 + 0.4i at z-resolution 2000 with post-stepping.
# The bottom image uses z-resolution 35: examples/fig9-z35.yaml, where big steps jump over
# thin parts of the set although the surface found is still smooth.
fractal: {algebra: quaternion, mu: [-0.8, 0.4, 0, 0], max_iterations: 8}
camera: {position: [0, 0, 3, 0], target: [0, 0, 0, 0], fov: 40}
march: {method: poststep, z_resolution: 2000, post_steps: 10}
image: {width: 640, height: 480}
shading: {preset: paper}  # the paper's look: Lambert + Phong, one light, black background
