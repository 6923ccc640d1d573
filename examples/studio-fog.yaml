# The studio look with a depth cue: figure 1's set from close up, the far side fading into a
# blue-grey fog that matches the background's top colour, and hard shadows from a low side light.
fractal: {algebra: quaternion, mu: [-1, 0.2, 0, 0], max_iterations: 10}
camera: {position: [0.6, 0.7, 2.2, 0], target: [0, 0, 0, 0], fov: 45}
image: {width: 1280, height: 720}
shading:
  preset: studio
  shadows: hard
  light: [-1, 0.4, 0.3, 0]
  fog: {density: 0.6, start: 1.6, color: [0.12, 0.14, 0.2]}
  background: {top: [0.12, 0.14, 0.2], bottom: [0.01, 0.01, 0.02]}
