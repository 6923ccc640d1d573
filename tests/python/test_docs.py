"""The examples of docs/python.md run, in order, as the page shows them."""

import contextlib
import io
import os
import re
import unittest

from common import SOURCE_DIR, TempDirTest, cli


class DocsTest(TempDirTest):
    def test_the_examples_run(self):
        with open(os.path.join(SOURCE_DIR, "docs", "python.md")) as f:
            page = f.read()
        blocks = re.findall(r"```python\n(.*?)```", page, re.S)
        self.assertGreaterEqual(len(blocks), 5)
        for d in ("examples", "timelines"):
            os.symlink(os.path.join(SOURCE_DIR, d), os.path.join(self.tmp, d))
        here = os.getcwd()
        os.chdir(self.tmp)
        out = io.StringIO()
        try:
            namespace = {}
            with contextlib.redirect_stdout(out):
                for i, code in enumerate(blocks):
                    exec(compile(code, f"docs/python.md block {i + 1}", "exec"), namespace)
        finally:
            os.chdir(here)
        text = out.getvalue()
        self.assertEqual(text.count("the set covers"), 6)
        self.assertIn("rendered 12 frames", text)
        # The notebook's last cell wrote a playable video of those frames.
        self.assertRegex(cli("probe", f"{self.tmp}/w-sweep.mp4").stdout, r"frames: 12\b")
        self.assertEqual(namespace["frame"]._repr_png_()[:4], b"\x89PNG")


if __name__ == "__main__":
    unittest.main()
