# Figure 6 as a move: the camera slides from w = 0 to w = 8 while looking at the origin. The set
# shrinks as the camera recedes in the fourth dimension and its rays cross it at a growing slant.
scene: ../examples/fig6.yaml
fps: 30
duration: 5
image: {width: 1280, height: 720}
tracks:
  camera.position.w:
    - {time: 0, value: 0, interp: ease}
    - {time: 5, value: 8}
