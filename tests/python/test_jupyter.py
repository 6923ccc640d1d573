"""A rendered frame shows inline in Jupyter: IPython's own display formatter, as a notebook
cell's result, gives its PNG."""

import unittest

import julia4d
from common import TempDirTest, read_image

try:
    from IPython.core.interactiveshell import InteractiveShell
except ImportError:  # scripts/install-deps.sh installs python3-ipython
    InteractiveShell = None


@unittest.skipIf(InteractiveShell is None, "IPython is not installed (Debian's python3-ipython)")
class JupyterTest(TempDirTest):
    def test_a_cell_ending_in_a_frame_shows_its_png(self):
        shell = InteractiveShell.instance()
        result = shell.run_cell("import julia4d\n"
                                "scene = julia4d.load_scene({'image': {'width': 48, 'height': 27, 'samples': 4}})\n"
                                "frame = julia4d.render(scene)\n"
                                "frame\n")
        result.raise_error()
        frame = result.result
        self.assertIsInstance(frame, julia4d.Frame)
        data, _ = shell.display_formatter.format(frame)
        self.assertIn("image/png", data)
        png = data["image/png"]
        self.assertEqual(png, frame.png())
        path = f"{self.tmp}/cell.png"
        with open(path, "wb") as f:
            f.write(png)
        _, pixels = read_image(path)
        self.assertEqual(pixels.shape, (27, 48, 3))
        self.assertGreater(pixels.max(), 0.2)  # the set, not a blank image


if __name__ == "__main__":
    unittest.main()
