# Paper figure 9 (bottom): as fig9.yaml but at z-resolution 35: rays overstep the set.
fractal: {algebra: quaternion, mu: [-0.8, 0.4, 0, 0], max_iterations: 8}
camera: {position: [0, 0, 3, 0], target: [0, 0, 0, 0], fov: 40}
march: {method: poststep, z_resolution: 35, post_steps: 10}
image: {width: 640, height: 480}
shading: {preset: paper}  # the paper's look: Lambert + Phong, one light, black background
