# An octant cut-away: three planes through the centre with cut.remove: overlap remove only the
# points on the removed side of all three (x > 0, y > 0 and z > 0), so the corner facing the
# camera opens onto three cut faces meeting at the centre. The key light comes from above and a
# little to the left, so the floor of the opening is lit and the walls cast shadows into it.
fractal:
  mu: [-0.2, 0.8, 0, 0]
camera:
  position: [1.8, 1.4, 2.0, 0]
shading:
  light: [-0.3, 1, 0.6, 0]
cut:
  remove: overlap
  plane1: {normal: [1, 0, 0, 0], offset: 0}
  plane2: {normal: [0, 1, 0, 0], offset: 0}
  plane3: {normal: [0, 0, 1, 0], offset: 0}
image: {width: 1280, height: 720}
