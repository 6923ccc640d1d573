"""Ctrl-C (SIGINT to the Python process) during animate() keeps whole frames and raises
KeyboardInterrupt once the frame in hand is finished."""

import os
import re
import signal
import subprocess
import sys
import textwrap
import time
import unittest

from common import TempDirTest, cli, read_image

TIMELINE = """fps: 10
duration: 4
fractal: {mu: [-0.2, 0.8, 0, 0]}
image: {width: 320, height: 180}
tracks:
  camera.rotate.xw:
    - {time: 0, value: 0, interp: linear}
    - {time: 4, value: 90}
"""

CHILD = textwrap.dedent("""
    import sys, julia4d
    def progress(done, total):
        print("frame", done, total, flush=True)
    try:
        julia4d.animate(sys.argv[1], sys.argv[2], progress=progress, threads=1)
        print("finished", flush=True)
    except KeyboardInterrupt:
        print("KeyboardInterrupt", flush=True)
        sys.exit(3)
""")


RENDER_CHILD = textwrap.dedent("""
    import sys, time, julia4d
    # About 20 minutes on one thread (its 192x108 version takes 13 s).
    scene = julia4d.load_scene({"fractal": {"max_iterations": 50}, "march": {"z_resolution": 20000},
                                "image": {"width": 1920, "height": 1080, "samples": 256}})
    print("rendering", flush=True)
    start = time.monotonic()
    try:
        julia4d.render(scene, threads=1)
        print("finished", flush=True)
    except KeyboardInterrupt:
        print("KeyboardInterrupt after", time.monotonic() - start, flush=True)
        sys.exit(3)
""")


class InterruptTest(TempDirTest):
    def interrupt(self, output):
        tl = self.write("long.yaml", TIMELINE)
        child = subprocess.Popen([sys.executable, "-c", CHILD, tl, output], stdout=subprocess.PIPE, text=True)
        lines = []
        for line in child.stdout:
            lines.append(line.strip())
            if line.startswith("frame 2 "):
                child.send_signal(signal.SIGINT)  # Ctrl-C, as a terminal sends it
        status = child.wait(timeout=120)
        child.stdout.close()
        self.assertEqual(status, 3, lines)
        self.assertEqual(lines[-1], "KeyboardInterrupt")
        done = [int(l.split()[1]) for l in lines if l.startswith("frame ")]
        self.assertEqual(done, list(range(1, len(done) + 1)))
        self.assertGreaterEqual(len(done), 2)
        return done[-1]

    def assert_count(self, kept, reported):
        # Every frame finished is kept, and reported unless Ctrl-C landed in its callback.
        self.assertIn(kept, (reported, reported + 1))
        self.assertLess(kept, 40, "the animation ran to its end")

    def test_ctrl_c_stops_a_render(self):
        child = subprocess.Popen([sys.executable, "-c", RENDER_CHILD], stdout=subprocess.PIPE, text=True)
        self.assertEqual(child.stdout.readline().strip(), "rendering")
        time.sleep(0.5)
        child.send_signal(signal.SIGINT)
        out = child.stdout.read()
        child.stdout.close()
        self.assertEqual(child.wait(timeout=60), 3, out)
        self.assertLess(float(out.split()[-1]), 20, out)

    def test_frames_kept_whole(self):
        os.mkdir(f"{self.tmp}/f")
        done = self.interrupt(f"{self.tmp}/f/f_%03d.png")
        names = sorted(os.listdir(f"{self.tmp}/f"))
        # The finished frames, whole, and nothing else (no temporaries).
        self.assert_count(len(names), done)
        self.assertEqual(names, [f"f_{i:03d}.png" for i in range(len(names))])
        for n in names:
            _, pixels = read_image(f"{self.tmp}/f/{n}")
            self.assertEqual(pixels.shape, (180, 320, 3))

    def test_a_video_stays_playable(self):
        done = self.interrupt(f"{self.tmp}/v.mp4")
        self.assertEqual(os.listdir(self.tmp).count("v.mp4"), 1)
        probe = cli("probe", f"{self.tmp}/v.mp4").stdout
        self.assert_count(int(re.search(r"frames: (\d+)", probe).group(1)), done)


if __name__ == "__main__":
    unittest.main()
