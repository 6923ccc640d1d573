"""Errors raise julia4d.InputError with the located message the command line prints."""

import json
import unittest

import julia4d
from common import TempDirTest, cli


class ErrorTest(TempDirTest):
    def test_a_dict_error_names_its_key_and_message_as_the_cli_does(self):
        scene = {"fractal": {"mu": [-0.2, 0.8, 0, 0], "max_iterations": 0}, "image": {"width": 64}}
        with self.assertRaises(julia4d.InputError) as caught:
            julia4d.load_scene(scene)
        e = caught.exception
        self.assertIsInstance(e, ValueError)
        self.assertEqual(e.key, "fractal.max_iterations")
        self.assertEqual(e.message, "0 is out of range [1, 100000]")
        self.assertEqual(e.file, "<dict>")
        self.assertGreater(e.line, 0)
        self.assertGreater(e.column, 0)
        # The same text in a file: the CLI's line is the exception's, file name aside.
        path = self.write("scene.yaml", json.dumps(scene, indent=2))
        r = cli("validate", path, check=False)
        self.assertEqual(r.returncode, 2)
        self.assertEqual(r.stderr.strip(), str(e).replace("<dict>", path, 1))
        self.assertRegex(str(e), r"^<dict>:\d+:\d+: error: fractal\.max_iterations: 0 is out of range")

    def test_a_timeline_dict_error_is_located_at_its_track(self):
        timeline = {"fps": 10, "duration": 1, "image": {"width": 16, "height": 16},
                    "tracks": {"camera.fov": [{"time": 0, "value": 40}, {"time": 1, "value": 500}]}}
        with self.assertRaises(julia4d.InputError) as caught:
            julia4d.load_timeline(timeline)
        path = self.write("tl.yaml", json.dumps(timeline, indent=2))
        r = cli("validate", path, check=False)
        self.assertEqual(r.returncode, 2)
        self.assertEqual(r.stderr.strip(), str(caught.exception).replace("<dict>", path, 1))
        self.assertEqual(caught.exception.key, "camera.fov")

    def test_unknown_keys_and_wrong_types(self):
        with self.assertRaisesRegex(julia4d.InputError, r"fractal\.mue: unknown key"):
            julia4d.load_scene({"fractal": {"mue": 1}})
        with self.assertRaisesRegex(julia4d.InputError, "camera.fov"):
            julia4d.load_scene({"camera": {"fov": "wide"}})
        with self.assertRaises(TypeError):
            julia4d.load_scene(42)

    def test_set_raises_what_set_flags_raise_and_changes_nothing(self):
        scene = julia4d.Scene()
        fov = scene["camera.fov"]
        with self.assertRaises(julia4d.InputError) as caught:
            scene.set("camera.fov", 500)
        path = self.write("scene.yaml", "{}\n")
        r = cli("render", path, "-o", f"{self.tmp}/x.png", "--set", "camera.fov=500", check=False)
        self.assertEqual(r.returncode, 2)
        self.assertEqual(r.stderr.strip(), str(caught.exception))
        self.assertEqual(caught.exception.key, "camera.fov")
        self.assertEqual(scene["camera.fov"], fov)
        with self.assertRaisesRegex(julia4d.InputError, r"camera\.fob: unknown key \(did you mean camera\.fov\?\)"):
            scene.set("camera.fob", 40)
        with self.assertRaisesRegex(julia4d.InputError, "march.method"):
            scene.set("march.method", "sideways")
        scene.set("march.method", "de")
        self.assertEqual(scene["march.method"], "de")
        scene.set("march.near", 0.5)
        self.assertEqual(scene["march.near"], 0.5)
        scene.set("march.near", None)
        self.assertIsNone(scene["march.near"])
        import numpy as np
        scene.set("camera.position", np.array([0, 0, 4, 0.5]))
        self.assertEqual(scene["camera.position"], [0, 0, 4, 0.5])
        self.assertEqual(scene["camera.position.w"], 0.5)

    def test_a_missing_file(self):
        with self.assertRaises(julia4d.InputError) as caught:
            julia4d.load_timeline(f"{self.tmp}/none.yaml")
        r = cli("validate", f"{self.tmp}/none.yaml", check=False)
        self.assertEqual(r.stderr.strip(), str(caught.exception))

    def test_animate_checks_its_output_as_the_cli(self):
        tl = julia4d.load_timeline({"fps": 5, "duration": 0.2, "image": {"width": 8, "height": 8}})
        with self.assertRaisesRegex(julia4d.InputError, r"--output: .* is neither a video"):
            julia4d.animate(tl, f"{self.tmp}/out.txt")


if __name__ == "__main__":
    unittest.main()
