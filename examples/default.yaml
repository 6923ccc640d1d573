# The quick-start scene: every key at its default but the constant and the size.
# Defaults: quaternion algebra, 8 iterations, bailout 4, camera at (0, 0, 3, 0) looking at the
# origin, hybrid march at z-resolution 1000, gradient normals, 16 adaptive samples a pixel.
fractal:
  mu: [-0.2, 0.8, 0, 0]
image: {width: 1280, height: 720}
