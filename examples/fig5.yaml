# Paper figure 5: mu = -0.803762 - 0.40615i, iteration depth 8, z-resolution 250 with 10
# post-steps (the right-hand image). Render the left-hand one with
#   julia4d render examples/fig5.yaml -o fig5-fixed.png --set march.method=fixed
fractal: {algebra: quaternion, mu: [-0.803762, -0.40615, 0, 0], max_iterations: 8}
camera: {position: [0, 0, 3, 0], target: [0, 0, 0, 0], fov: 40}
march: {method: poststep, z_resolution: 250, post_steps: 10}
image: {width: 640, height: 480}
shading: {preset: paper}  # the paper's look: Lambert + Phong, one light, black background
