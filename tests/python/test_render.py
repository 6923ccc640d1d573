"""render() from Python gives `julia4d render`'s EXR pixel for pixel, as views of the frame."""

import threading
import time
import unittest

import numpy as np

import julia4d
from common import TempDirTest, cli, read_image


class RenderTest(TempDirTest):
    def test_default_scene_equals_the_cli_exr_pixel_for_pixel(self):
        # The default scene at a small size: every other key at its default.
        scene_file = self.write("scene.yaml", "image: {width: 96, height: 54}\n")
        exr = f"{self.tmp}/cli.exr"
        cli("render", scene_file, "-o", exr)
        names, pixels = read_image(exr)

        scene = julia4d.Scene()
        scene.set("image.width", 96)
        scene["image.height"] = 54
        frame = julia4d.render(scene, passes=True)
        self.assertEqual((frame.width, frame.height), (96, 54))
        self.assertEqual(frame.rgba.shape, (54, 96, 4))
        self.assertEqual(frame.rgba.dtype, np.float32)
        # EXR keeps its channels sorted by name; they are compared by name.
        self.assertEqual(names[:5], ["R", "G", "B", "A", "Z"])
        self.assertEqual(sorted(names[5:]), sorted(frame.channels))
        channel = {n: pixels[:, :, i] for i, n in enumerate(names)}
        # Bit for bit (array_equal treats the misses' +inf depths as equal).
        self.assertTrue(np.array_equal(frame.rgba, pixels[:, :, 0:4]))
        self.assertTrue(np.array_equal(frame.depth, channel["Z"]))
        self.assertTrue(np.isinf(frame.depth).any() and np.isfinite(frame.depth).any())
        compared = 0
        for name, arr in frame.passes.items():
            group = [n for n in frame.channels if n.split(".")[0] == name]
            self.assertEqual(arr.shape, (54, 96, len(group)))
            for c, n in enumerate(group):
                self.assertTrue(np.array_equal(arr[:, :, c], channel[n]), n)
                compared += 1
        self.assertEqual(compared, len(names) - 5)
        self.assertEqual(set(frame.passes), {"N", "P", "diffuse", "specular", "shadow", "ao", "fog"})
        # Saved from Python, the same file byte for byte.
        frame.save(f"{self.tmp}/py.exr")
        with open(exr, "rb") as a, open(f"{self.tmp}/py.exr", "rb") as b:
            self.assertEqual(a.read(), b.read())

    def test_arrays_are_views_of_the_frame(self):
        scene = julia4d.load_scene({"image": {"width": 32, "height": 18}})
        frame = scene.render(passes=["N"])
        rgba, depth, normal = frame.rgba, frame.depth, frame.passes["N"]
        for a in (rgba, depth, normal):
            self.assertFalse(a.flags.owndata)
        # Two reads are the same memory, not two copies; the views keep the frame alive.
        self.assertTrue(np.shares_memory(rgba, frame.rgba))
        self.assertEqual(list(frame.passes), ["N"])
        del frame
        self.assertEqual(rgba.shape, (18, 32, 4))
        self.assertTrue(np.isfinite(rgba).all())
        with self.assertRaisesRegex(ValueError, "no pass \"nope\""):
            scene.render(passes=["nope"])

    def test_repr_png_is_the_cli_png(self):
        scene_file = self.write("scene.yaml", "fractal: {mu: [-0.2, 0.8, 0, 0]}\nimage: {width: 40, height: 30}\n")
        png = f"{self.tmp}/cli.png"
        cli("render", scene_file, "-o", png)
        frame = julia4d.render(julia4d.load_scene(scene_file))
        data = frame._repr_png_()
        self.assertEqual(data[:8], b"\x89PNG\r\n\x1a\n")
        mine = self.write("mine.png", "")
        with open(mine, "wb") as f:
            f.write(data)
        _, a = read_image(png)
        _, b = read_image(mine)
        self.assertEqual(a.shape, (30, 40, 3))
        self.assertTrue(np.array_equal(a, b))

    def test_render_releases_the_gil(self):
        # Long enough on a fast machine to tell (640x360 took 0.05 s here, the bound below).
        scene = julia4d.load_scene({"image": {"width": 1280, "height": 720, "samples": 16}})
        done = threading.Event()
        frames = []

        def work():
            frames.append(scene.render(threads=1))
            done.set()

        t = threading.Thread(target=work)
        start = time.monotonic()
        t.start()
        ticks = 0
        while not done.is_set():
            ticks += 1
            time.sleep(0.001)
        t.join()
        elapsed = time.monotonic() - start
        # With the GIL held for the whole render this thread would not run until it ended.
        self.assertGreater(elapsed, 0.05, "the render was too quick to tell")
        self.assertGreater(ticks, 10)
        self.assertEqual(frames[0].width, 1280)


if __name__ == "__main__":
    unittest.main()
