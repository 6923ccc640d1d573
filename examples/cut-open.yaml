# The default set cut open by one 4D plane (cut.plane1): the plane faces the camera a little
# off-axis and removes the front of the set, so its inside shows as a flat cut face, shaded with
# the plane's normal and coloured like the surface (the studio orbit trap: the inside's orbits
# come close to the trap, so the face takes the palette's deep end). See docs/cut.png.
fractal:
  mu: [-0.2, 0.8, 0, 0]
cut:
  plane1: {normal: [-0.1, 0.15, 1, 0], offset: 0.5}   # keeps dot(n / |n|, p) <= 0.5
image: {width: 1280, height: 720}
