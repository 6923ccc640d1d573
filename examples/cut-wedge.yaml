# Two cut planes at once: each removes the side its normal points to, so together they leave a
# wedge whose ridge points at the camera; the two cut faces catch the key light differently.
# (Three planes leave a corner: every plane that is on removes its side.)
fractal:
  mu: [-0.2, 0.8, 0, 0]
camera:
  rotate: {yz: 15}
cut:
  plane1: {normal: [1, 0, 1.5, 0], offset: 0.2}
  plane2: {normal: [-1, 0, 1.5, 0], offset: 0.2}
image: {width: 1280, height: 720}
