# A full turn in the x-w plane: the camera, with its up and limbo vectors, circles the set
# through the fourth dimension. The 3-space the rays travel in turns with it, so the set is seen
# through ever other 3D sections: after a quarter turn the real axis has left the picture and the
# view is of the (w, y, z) space; after a full turn the first view returns.
scene: ../examples/fig6.yaml
fps: 30
duration: 8
camera: {position: [1.5, 0.3, 2.6, 0], target: [0, 0, 0, 0], fov: 45}
image: {width: 1280, height: 720}
tracks:
  camera.rotate.xw:
    - {time: 0, value: 0, interp: linear}
    - {time: 8, value: 360}
