# A cut plane sweeping through the default set (Quat's classic move): the plane faces the camera
# and travels from in front of the set to behind its middle, slicing it open; as it goes its
# normal turns toward the key light, so the cut face catches more light. The kept side is
# dot(n / |n|, p) <= offset: the plane removes the side its normal points to (toward the eye).
scene: ../examples/default.yaml
fps: 30
duration: 6
image: {width: 1280, height: 720}
cut:
  plane1: {normal: [0, 0, 1, 0], offset: 1}
tracks:
  cut.plane1.offset:
    - {time: 0, value: 1, interp: ease}
    - {time: 6, value: -0.4}
  cut.plane1.normal:
    - {time: 0, value: [0, 0, 1, 0], interp: linear}
    - {time: 6, value: [-0.15, 0.25, 1, 0]}
