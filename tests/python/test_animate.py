"""animate() from Python writes what `julia4d animate` writes, byte for byte."""

import os
import unittest

import julia4d
from common import TempDirTest, cli, read_image

TIMELINE = """fps: 10
duration: 0.6
fractal: {mu: [-0.2, 0.8, 0, 0]}
image: {width: 64, height: 36, samples: 4}
tracks:
  camera.rotate.xw:
    - {time: 0, value: 0, interp: linear}
    - {time: 0.6, value: 30}
"""


class AnimateTest(TempDirTest):
    def test_video_bytes_equal_the_cli(self):
        tl = self.write("move.yaml", TIMELINE)
        cli("animate", tl, "-o", f"{self.tmp}/cli.mp4", "--quiet")
        calls = []
        stats = julia4d.animate(tl, f"{self.tmp}/py.mp4", progress=lambda done, total: calls.append((done, total)))
        with open(f"{self.tmp}/cli.mp4", "rb") as a, open(f"{self.tmp}/py.mp4", "rb") as b:
            cli_bytes, py_bytes = a.read(), b.read()
        self.assertGreater(len(cli_bytes), 1000)
        self.assertEqual(cli_bytes, py_bytes)
        self.assertEqual(calls, [(i, 6) for i in range(1, 7)])
        self.assertEqual(stats["rendered"], 6)
        probe = cli("probe", f"{self.tmp}/py.mp4").stdout
        self.assertRegex(probe, r"frames: 6\b")

    def test_frames_from_a_loaded_timeline_and_a_range(self):
        tl = self.write("move.yaml", TIMELINE)
        os.mkdir(f"{self.tmp}/cli")
        os.mkdir(f"{self.tmp}/py")
        cli("animate", tl, "-o", f"{self.tmp}/cli/f_%03d.png", "--frames", "2-4", "--quiet")
        timeline = julia4d.load_timeline(tl)
        self.assertEqual((timeline.frame_count, timeline.fps), (6, 10))
        julia4d.animate(timeline, f"{self.tmp}/py/f_%03d.png", frames=range(2, 5))
        self.assertEqual(sorted(os.listdir(f"{self.tmp}/py")), ["f_002.png", "f_003.png", "f_004.png"])
        for name in os.listdir(f"{self.tmp}/cli"):
            with open(f"{self.tmp}/cli/{name}", "rb") as a, open(f"{self.tmp}/py/{name}", "rb") as b:
                self.assertEqual(a.read(), b.read(), name)

    def test_sample_renders_the_frame(self):
        tl = self.write("move.yaml", TIMELINE)
        os.mkdir(f"{self.tmp}/f")
        cli("animate", tl, "-o", f"{self.tmp}/f/f_%02d.exr", "--frames", "3", "--quiet", "--passes", "none")
        timeline = julia4d.load_timeline(tl)
        scene = timeline.sample(3)
        self.assertAlmostEqual(scene["camera.rotate.xw"], 15)
        printed = cli("sample", tl, "--frame", "3").stdout
        self.assertEqual(scene.yaml, "".join(l for l in printed.splitlines(True) if not l.startswith("#")))
        frame = julia4d.render(scene)
        _, pixels = read_image(f"{self.tmp}/f/f_03.exr")
        import numpy as np
        self.assertTrue(np.array_equal(frame.rgba, pixels[:, :, 0:4]))
        with self.assertRaises(IndexError):
            timeline.sample(6)

    def test_an_error_in_progress_stops_after_whole_frames(self):
        tl = self.write("move.yaml", TIMELINE.replace("duration: 0.6", "duration: 4"))  # 40 frames

        def progress(done, total):
            if done == 2:
                raise ValueError("enough")

        with self.assertRaisesRegex(ValueError, "enough"):
            julia4d.animate(tl, f"{self.tmp}/f_%d.png", progress=progress)
        names = sorted(os.listdir(self.tmp))
        frames = [n for n in names if n.startswith("f_")]
        self.assertGreaterEqual(len(frames), 2)
        self.assertLess(len(frames), 40)
        self.assertEqual(names, sorted(frames + ["move.yaml"]))  # no temporaries
        for n in frames:
            _, pixels = read_image(f"{self.tmp}/{n}")
            self.assertEqual(pixels.shape, (36, 64, 3))

    def test_a_dict_timeline(self):
        tl = julia4d.load_timeline({"fps": 5, "duration": 0.4, "image": {"width": 16, "height": 16, "samples": 1},
                                    "tracks": {"fractal.mu.i": [{"time": 0, "value": 0.7}, {"time": 0.4, "value": 0.8}]}})
        self.assertEqual(len(tl), 2)
        self.assertAlmostEqual(tl.sample(1)["fractal.mu.i"], 0.75)
        stats = julia4d.animate(tl, f"{self.tmp}/d_%d.png")
        self.assertEqual(stats["rendered"], 2)
        self.assertTrue(os.path.exists(f"{self.tmp}/d_1.png"))


if __name__ == "__main__":
    unittest.main()
