# The studio look with potential colouring on the default set: thin tips and creases, close to the
# limit set J, take the palette's low end; round bulbs, far from it, the high end. Exposure is
# raised half a stop and the material is less metallic.
fractal: {mu: [-0.2, 0.8, 0, 0]}
image: {width: 1280, height: 720}
shading:
  preset: studio
  coloring: potential
  palette: {low: [0.4, 0.05, 0.1], mid: [0.9, 0.5, 0.15], high: [0.95, 0.9, 0.75], offset: 1.3, scale: 0.5}
  metallic: 0.3
  exposure: 0.5
