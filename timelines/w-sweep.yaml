# The paper's section 9 sweep: the camera stays put while the point it looks at moves in the
# fourth dimension from w = -1.5 to w = 1.5. The rays tilt into w, so the set seems to grow
# out of nothing, reach its full size as the target passes w = 0, and shrink away again.
scene: ../examples/fig6.yaml
fps: 30
duration: 6
image: {width: 1280, height: 720}
camera: {position: [0, 0, 3, 0], target: [0, 0, 0, 0], fov: 45}
tracks:
  camera.target.w:
    - {time: 0, value: -1.5, interp: linear}
    - {time: 6, value: 1.5}
# The studio look (shadows, AO, gold on a dark gradient) for the README's main job.
shading: {preset: studio}
