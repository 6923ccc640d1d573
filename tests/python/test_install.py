"""`cmake --install` puts a working package under the prefix: imported from there (not the build
tree), it renders and writes an EXR through the image module it carries."""

import os
import subprocess
import sys
import unittest

from common import TempDirTest


class InstallTest(TempDirTest):
    def test_the_installed_package_renders_and_writes(self):
        build = os.environ.get("J4D_BUILD_DIR")
        if not build:
            self.skipTest("J4D_BUILD_DIR is not set (ctest sets it)")
        prefix = f"{self.tmp}/prefix"
        subprocess.run(["cmake", "--install", build, "--prefix", prefix], check=True, capture_output=True)
        site = f"{prefix}/lib/python{sys.version_info[0]}.{sys.version_info[1]}/dist-packages"
        self.assertTrue(os.path.isfile(f"{site}/julia4d/__init__.pyi"))
        self.assertTrue(os.path.isfile(f"{site}/julia4d/libjulia4d_oiio.so"))
        code = ("import julia4d, sys; s = julia4d.Scene(); s['image.width'] = 16; s['image.height'] = 8; "
                "julia4d.render(s, passes=True).save(sys.argv[1]); print(julia4d.__file__)")
        env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "JULIA4D_MODULE_DIR")}
        env["PYTHONPATH"] = site
        r = subprocess.run([sys.executable, "-c", code, f"{self.tmp}/x.exr"], capture_output=True, text=True,
                           env=env, cwd=self.tmp)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertTrue(r.stdout.strip().startswith(site), r.stdout)
        self.assertGreater(os.path.getsize(f"{self.tmp}/x.exr"), 100)


if __name__ == "__main__":
    unittest.main()
