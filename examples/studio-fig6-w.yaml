# The studio look on figure 6's set, coloured by the hit's w coordinate, with the camera turned
# 35 degrees in the x-w plane, so the image's horizontal axis leans into the fourth dimension
# (blue: w < 0, cream: w > 0). The key light leans into w as well: its shadow rays leave the visible 3-space and are
# also blocked by parts of the 4D set the camera does not see.
fractal: {algebra: quaternion, mu: [-0.7323, -0.2179, 0, 0], max_iterations: 8}
camera: {position: [-2, 1, 5, 0], target: [0, 0, 0, 0], fov: 22, rotate: {xw: 35}}
image: {width: 1280, height: 720}
shading:
  preset: studio
  coloring: w
  palette: {low: [0.05, 0.15, 0.5], mid: [0.8, 0.45, 0.12], high: [0.95, 0.88, 0.7], offset: 0.5, scale: 1.6}
  light: [-1, 1, 1, 0.4]
