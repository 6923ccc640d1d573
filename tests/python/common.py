"""What the Python tests share: the julia4d binary, the source tree, temporary folders."""

import os
import shutil
import subprocess
import sys
import tempfile
import unittest

import numpy as np

BINARY = os.environ.get("J4D_BINARY", "julia4d")
SOURCE_DIR = os.environ.get("J4D_SOURCE_DIR", os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..")))


def cli(*args, check=True, **kw):
    """Runs the julia4d executable; returns the CompletedProcess (text)."""
    r = subprocess.run([BINARY, *map(str, args)], capture_output=True, text=True, **kw)
    if check and r.returncode != 0:
        raise AssertionError(f"julia4d {' '.join(map(str, args))} exited {r.returncode}: {r.stderr}")
    return r


def read_image(path):
    """(channel names, float32 array (h, w, channels)) through OpenImageIO's own Python binding."""
    import OpenImageIO as oiio
    inp = oiio.ImageInput.open(str(path))
    if inp is None:
        raise AssertionError(f"OpenImageIO cannot open {path}: {oiio.geterror()}")
    spec = inp.spec()
    pixels = inp.read_image(0, 0, 0, spec.nchannels, "float")
    inp.close()
    return list(spec.channelnames), np.asarray(pixels, dtype=np.float32).reshape(spec.height, spec.width, spec.nchannels)


class TempDirTest(unittest.TestCase):
    """A fresh folder, self.tmp, for each test."""

    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="j4d-py-")

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def write(self, name, text):
        path = os.path.join(self.tmp, name)
        with open(path, "w") as f:
            f.write(text)
        return path


def python():
    return sys.executable
