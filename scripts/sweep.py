#!/usr/bin/env python3
"""A hostile-input sweep of the julia4d command line, run by hand (not in CI):

    scripts/sweep.py [JULIA4D_BINARY] [--only REGEX] [--list]

Each case is an input an attacker or a careless user might give (bad flags, empty values,
huge numbers, broken YAML, broken audio, FIFOs and /dev/zero links in place of files, outputs
that collide with inputs, signals during long phases) and the promises the README makes for
it: the exit status, one located error line ("file:line:column: error: ..." or "command line:
error: --flag: ..."), a bounded time, and nothing left behind (no output file, no temporary).
It prints one row per case and a summary "N held, M broke"; the exit status is 1 if any broke.
Debian's python3 only; every case runs in a fresh folder under a mkdtemp() root.
"""

import os
import re
import shutil
import signal
import struct
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BIN = os.path.abspath(next((a for a in sys.argv[1:] if not a.startswith("-") and os.path.isfile(a)),
                           os.path.join(ROOT, "build", "julia4d")))
ONLY = None
if "--only" in sys.argv:
    ONLY = re.compile(sys.argv[sys.argv.index("--only") + 1])

SCENE = "fractal: {mu: [-0.2, 0.8, 0, 0]}\nimage: {width: 32, height: 24}\nmarch: {z_resolution: 100}\n"
TIMELINE = SCENE + "fps: 10\nframes: 3\n"
# A located error: file:line:column, the command line, or (for what is wrong with a whole file,
# such as binary bytes) the file itself.
LOCATED = re.compile(r"^(\S.*):\d+:\d+: error: |^command line: error: |^julia4d: error: |^/\S.*: error: ")


def wav(path, seconds=0.5, rate=8000, claim=None, header_only=False):
    n = int(rate * seconds)
    data = b"" if header_only else struct.pack("<%dh" % n, *([1000, -1000] * (n // 2) + [0] * (n % 2)))
    size = claim if claim is not None else len(data)
    with open(path, "wb") as f:
        f.write(b"RIFF" + struct.pack("<I", (36 + size) & 0xFFFFFFFF) + b"WAVEfmt " +
                struct.pack("<IHHIIHH", 16, 1, 1, rate, rate * 2, 2, 16) + b"data" +
                struct.pack("<I", size & 0xFFFFFFFF) + data)


class Case:
    def __init__(self, name, args, exit=(2,), setup=None, located=True, bound=10.0, absent=(), signal_at=None,
                 sig=signal.SIGTERM, stdin=None, promise=None):
        self.name, self.args, self.exit, self.setup = name, args, tuple(exit), setup
        self.located, self.bound, self.absent = located, bound, tuple(absent)
        self.signal_at, self.sig, self.stdin = signal_at, sig, stdin
        self.promise = promise or self.describe()

    def describe(self):
        p = ["exit " + "/".join(map(str, self.exit))]
        if self.located and 2 in self.exit:
            p.append("one located line")
        p.append("under %gs" % self.bound)
        if self.absent:
            p.append("no " + ",".join(self.absent))
        return "; ".join(p)


def run_case(c, work):
    os.makedirs(work)
    if c.setup:
        c.setup(work)
    args = [BIN] + [a.replace("@", work) for a in c.args]
    start = time.monotonic()
    p = subprocess.Popen(args, cwd=work, stdin=subprocess.PIPE if c.stdin is not None else subprocess.DEVNULL,
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, start_new_session=True)
    if c.signal_at is not None:
        time.sleep(c.signal_at)
        if p.poll() is None:
            p.send_signal(c.sig)
            start = time.monotonic()  # the bound counts from the signal
    try:
        out, err = p.communicate(input=c.stdin, timeout=c.bound)
        timed_out = False
    except subprocess.TimeoutExpired:
        os.killpg(p.pid, signal.SIGKILL)
        out, err = p.communicate()
        timed_out = True
    seconds = time.monotonic() - start
    rc = p.returncode if p.returncode >= 0 else 128 - p.returncode
    problems = []
    if timed_out:
        problems.append("still running after %gs" % c.bound)
    elif rc not in c.exit:
        problems.append("exit %d" % rc)
    lines = [l for l in err.decode("utf-8", "replace").splitlines() if l.strip()]
    if c.located and rc == 2 and not timed_out:
        if not lines or not LOCATED.match(lines[0]):
            problems.append("first line not a located error: %r" % (lines[0][:80] if lines else ""))
        elif len([l for l in lines if ": error: " in l]) != 1:
            problems.append("%d error lines" % len([l for l in lines if ": error: " in l]))
    if rc != 0 and not timed_out:
        for a in c.absent:
            if os.path.lexists(os.path.join(work, a)):
                problems.append("%s left behind" % a)
    for dirpath, _, files in os.walk(work):
        for f in files:
            if ".tmp-" in f:
                problems.append("temporary %s left" % f)
    first = lines[0] if lines else ""
    return problems, rc, seconds, first


def cases():
    cs = []

    def timeline(text=TIMELINE, name="t.yaml"):
        def s(w):
            with open(os.path.join(w, name), "w") as f:
                f.write(text)
        return s

    def both(*fns):
        def s(w):
            for f in fns:
                f(w)
        return s

    # Flags with bad values: every command's numeric and text flags.
    bad_numbers = ["", "-1", "abc", "1e999", "nan", "inf", "99999999999999999999", "1.5", "3x", "--"]
    flag_sets = [
        ("render", ["render", "@/s.yaml", "-o", "@/o.png"], ["--width", "--height", "--threads"], "o.png"),
        ("animate", ["animate", "@/t.yaml", "-o", "@/f/f_%03d.png"], ["--threads", "--crf", "--bitrate"], "f"),
        ("sheet", ["sheet", "@/t.yaml", "-o", "@/s.png"], ["--count", "--columns", "--thumb-width", "--threads"],
         "s.png"),
        ("sample", ["sample", "@/t.yaml"], ["--frame"], None),
        ("encode", ["encode", "@/f_%03d.png", "-o", "@/v.mp4"], ["--start", "--fps", "--crf"], "v.mp4"),
    ]
    for cmd, base, flags, out in flag_sets:
        setup = both(timeline(), timeline(SCENE, "s.yaml"))
        for flag in flags:
            for v in bad_numbers:
                if flag == "--fps" and v == "1.5":
                    continue  # a valid rate
                cs.append(Case("%s %s %r" % (cmd, flag, v), base + [flag, v], setup=setup,
                               absent=(out,) if out else ()))
    # Frame selections and shards.
    for v in ["", "5-2", "0-3", "-1", "a-b", "0-99999999999", "3", "1-", "-", "0--1"]:
        cs.append(Case("animate --frames %r" % v, ["animate", "@/t.yaml", "-o", "@/f/f_%03d.png", "--frames", v],
                       setup=timeline(), absent=("f",)))
    for v in ["", "0/0", "1/1", "3/2", "0/1000001", "a/b", "0", "/", "-1/2", "0/-2"]:
        cs.append(Case("animate --shard %r" % v, ["animate", "@/t.yaml", "-o", "@/f/f_%03d.png", "--shard", v],
                       setup=timeline(), absent=("f",)))
    for v in ["", "x", "1,2,3", "-1,0", "32,0", "0,24", "1e9,1", ","]:
        cs.append(Case("render --pixel %r" % v, ["render", "@/s.yaml", "-o", "@/o.png", "--pixel", v],
                       setup=timeline(SCENE, "s.yaml"), absent=("o.png",)))
    for flag, v in [("--codec", ""), ("--codec", "mpeg9"), ("--preset", "ludicrous"), ("--pix-fmt", "rgb999"),
                    ("--audio-codec", "mp9"), ("--passes", "some"), ("--keep-frames", "")]:
        cs.append(Case("animate video %s %r" % (flag, v), ["animate", "@/t.yaml", "-o", "@/v.mp4", flag, v],
                       setup=timeline(), absent=("v.mp4",)))
    for v in ["", "0", "-5", "1001", "30/0", "0/30", "abc", "1000/0.5", "nan", "inf/1"]:
        cs.append(Case("encode --fps %r" % v, ["encode", "@/f_%03d.png", "-o", "@/v.mp4", "--fps", v],
                       absent=("v.mp4",)))
    # Outputs: unknown extensions, bad patterns, collisions with inputs.
    for o in ["@/o.bmp", "@/o", "@/", "@/f_%d%d.png", "@/f_%10d.png", "@/f_%s.png"]:
        cs.append(Case("animate -o %s" % o.replace("@/", ""), ["animate", "@/t.yaml", "-o", o], setup=timeline()))
    cs.append(Case("render -o onto the scene", ["render", "@/s.yaml", "-o", "@/s.yaml"], setup=timeline(SCENE, "s.yaml")))
    cs.append(Case("render --stats onto the image", ["render", "@/s.yaml", "-o", "@/x.png", "--stats", "@/x.png"],
                   setup=timeline(SCENE, "s.yaml"), absent=("x.png",)))
    cs.append(Case("animate --stats onto the timeline", ["animate", "@/t.yaml", "-o", "@/h_%03d.png", "--stats",
                                                          "@/t.yaml"], setup=timeline(), absent=("h_000.png",)))
    cs.append(Case("animate --stats onto a frame", ["animate", "@/t.yaml", "-o", "@/g_%03d.png", "--stats",
                                                     "@/g_001.png"], setup=timeline(), absent=("g_000.png",)))
    cs.append(Case("animate --keep-frames onto the video", ["animate", "@/t.yaml", "-o", "@/v.mp4", "--keep-frames",
                                                             "@/v.mp4"], setup=timeline(), absent=("v.mp4",)))
    cs.append(Case("animate -o - (stdout)", ["animate", "@/t.yaml", "-o", "-"], setup=timeline()))
    # Broken and unusual YAML.
    yamls = {
        "empty file": "",
        "tab indent": "fractal:\n\tmu: [0, 0, 0, 0]\n",
        "unclosed list": "fractal: {mu: [0, 0, 0\n",
        "unknown key": "fractl: {}\n",
        "unknown nested key": "fractal: {muu: [0, 0, 0, 0]}\n",
        "wrong type": "fractal: {mu: hello}\n",
        "three components": "fractal: {mu: [0, 0, 0]}\n",
        "huge number": "fractal: {bailout: 1e400}\n",
        "nan": "camera: {fov: .nan}\n",
        "negative width": "image: {width: -5}\n",
        "width 0": "image: {width: 0}\n",
        "width huge": "image: {width: 100000}\n",
        "max iterations huge": "fractal: {max_iterations: 1e12}\n",
        "duplicate key": "fractal: {bailout: 4}\nfractal: {bailout: 5}\n",
        "alias bomb": "a: &a [x, x, x, x, x, x, x, x, x]\nb: &b [*a, *a, *a, *a, *a, *a, *a, *a, *a]\n"
                      "c: &c [*b, *b, *b, *b, *b, *b, *b, *b, *b]\nd: [*c, *c, *c, *c, *c, *c, *c, *c, *c]\n",
        "deep nesting": "[" * 5000 + "]" * 5000 + "\n",
        "binary bytes": "fractal: {mu: [0, 0, 0, 0]}\n\x00\x01\x02\n",
        "terminal escape in key": "\x1b[31mred: 1\n",
        "long line": "camera: {fov: " + "4" * 100000 + "}\n",
        "a list at the top": "- 1\n- 2\n",
        "a scalar at the top": "hello\n",
        "fov 0": "camera: {fov: 0}\n",
        "fov 180": "camera: {fov: 180}\n",
        "eye at target": "camera: {position: [0, 0, 0, 0], target: [0, 0, 0, 0]}\n",
        "up parallel": "camera: {position: [0, 3, 0, 0], up: [0, 1, 0, 0]}\n",
        "bad enum": "fractal: {algebra: octonion}\n",
        "bad method": "march: {method: magic}\n",
        "z resolution 0": "march: {z_resolution: 0}\n",
        "samples 0": "image: {samples: 0}\n",
        "bad colour": "shading: {background: [0, 1]}\n",
    }
    valid = ("empty file", "fov 0 (refused)", "eye at target (refused)")
    for name, text in yamls.items():
        for cmd in (["render", "@/s.yaml", "-o", "@/o.png"], ["validate", "@/s.yaml"]):
            cs.append(Case("%s: %s" % (cmd[0], name), cmd, exit=(0,) if name in valid else (2,),
                           setup=timeline(text, "s.yaml"), absent=() if name in valid else ("o.png",)))
    timelines = {
        "frames 0": "frames: 0\n",
        "frames over the cap": "frames: 1000001\n",
        "fps 0": "fps: 0\nframes: 3\n",
        "fps 1001": "fps: 1001\nframes: 3\n",
        "fps and duration off by one": "fps: 1000\nduration: 1000.0005\n",
        "duration and frames": "duration: 1\nframes: 3\n",
        "duration negative": "duration: -1\n",
        "duration audio without audio": "duration: audio\n",
        "key after the end (warning only)": "frames: 3\ntracks:\n  camera.fov: [{frame: 0, value: 40}, {frame: 99, value: 50}]\n",
        "track on unknown key": "frames: 3\ntracks:\n  camera.fob: [{frame: 0, value: 40}]\n",
        "two tracks on a key": "frames: 3\ntracks:\n  camera.fov: [{frame: 0, value: 40}]\n  camera.fov: [{frame: 0, value: 4}]\n",
        "formula syntax": "frames: 3\ntracks:\n  camera.fov: {expr: \"40 + (t\"}\n",
        "formula division by zero": "frames: 3\ntracks:\n  camera.fov: {expr: \"40/(f-1)\"}\n",
        "formula out of range": "frames: 3\ntracks:\n  camera.fov: {expr: \"1e300\"}\n",
        "formula integer huge": "frames: 3\ntracks:\n  fractal.max_iterations: {expr: \"1e300\"}\n",
        "formula over its cap": "frames: 3\ntracks:\n  camera.fov: {expr: \"40+0.0001*(" + "+".join(["t"] * 1000) + ")\"}\n",
        "formulas over the total cap": "frames: 3\ntracks:\n" + "".join(
            "  %s: {expr: \"0.0001*(%s)\"}\n" % (k, "+".join(["t"] * 990)) for k in
            ["fractal.mu.i", "fractal.mu.j", "fractal.mu.k", "camera.rotate.xw", "camera.rotate.yw",
             "camera.rotate.zw", "camera.rotate.xy", "camera.rotate.xz", "camera.rotate.yz"]),
        "keys unsorted": "frames: 3\ntracks:\n  camera.fov: [{frame: 2, value: 40}, {frame: 0, value: 50}]\n",
        "key frame huge": "frames: 3\ntracks:\n  camera.fov: [{frame: 1e300, value: 40}]\n",
        "key value nan": "frames: 3\ntracks:\n  camera.fov: [{frame: 0, value: .nan}]\n",
        "scene missing": "scene: nothere.yaml\nframes: 3\n",
        "scene is a directory": "scene: .\nframes: 3\n",
        "scene is /dev/zero": "scene: /dev/zero\nframes: 3\n",
        "audio missing": "audio: nothere.wav\nframes: 3\n",
        "audio track without audio": "frames: 3\ntracks:\n  fractal.mu.j: {audio: {band: [50, 200]}}\n",
        "interp unknown": "frames: 3\ntracks:\n  camera.fov: [{frame: 0, value: 40, interp: wobbly}]\n",
        "image size track to video": "frames: 3\ntracks:\n  image.width: [{frame: 0, value: 32}, {frame: 2, value: 64}]\n",
    }
    for name, text in timelines.items():
        ok = name.startswith("key after the end") or name == "image size track to video"
        cs.append(Case("validate: " + name, ["validate", "@/t.yaml"], exit=(0,) if ok else (2,),
                       setup=timeline(SCENE + text)))
        cs.append(Case("animate: " + name, ["animate", "@/t.yaml", "-q", "-o", "@/v.mp4"],
                       exit=(0,) if name.startswith("key after") else (2,), setup=timeline(SCENE + text),
                       absent=("v.mp4",)))
    # Broken audio.
    audios = {
        "header-only wav": lambda p: wav(p, header_only=True),
        "wav claiming 4 GB": lambda p: wav(p, claim=0xFFFFFFF0),
        "truncated wav": lambda p: (wav(p), os.truncate(p, 30)),
        "empty file": lambda p: open(p, "wb").close(),
        "text as wav": lambda p: open(p, "w").write("not a sound file\n"),
        "random bytes": lambda p: open(p, "wb").write(bytes((i * 7919) % 256 for i in range(4096))),
        "directory": lambda p: os.mkdir(p),
        "silence": lambda p: (wav(p), None) and None,
    }
    for name, make in audios.items():
        for ext in (".wav", ".flac"):
            def setup(w, make=make, ext=ext):
                make(os.path.join(w, "a" + ext))
                timeline(SCENE + "audio: a%s\nfps: 10\nframes: 3\n" % ext)(w)
            # A WAV whose header claims more than it holds (as streamed WAVs do) is read as far as
            # it goes, as ffmpeg and sox read it, and libav's complaint stays hidden.
            exit = (0,) if name in ("silence", "wav claiming 4 GB") else (2,)
            cs.append(Case("audio %s%s: validate" % (name, ext), ["validate", "@/t.yaml"], exit=exit, setup=setup))
            cs.append(Case("audio %s%s: animate to mp4" % (name, ext), ["animate", "@/t.yaml", "-q", "-o", "@/v.mp4"],
                           exit=exit, setup=setup, absent=() if exit == (0,) else ("v.mp4",)))
    # Special files in place of inputs: FIFOs, /dev/zero links, directories.
    def fifo(name):
        return lambda w: os.mkfifo(os.path.join(w, name))

    def link(name, target):
        return lambda w: os.symlink(target, os.path.join(w, name))

    for name, setup in [("fifo", fifo("x.yaml")), ("link to /dev/zero", link("x.yaml", "/dev/zero")),
                        ("directory", lambda w: os.mkdir(os.path.join(w, "x.yaml"))),
                        ("missing", None)]:
        for cmd in (["validate", "@/x.yaml"], ["render", "@/x.yaml", "-o", "@/o.png"], ["sample", "@/x.yaml",
                    "--frame", "0"], ["probe", "@/x.yaml"]):
            cs.append(Case("%s: input is a %s" % (cmd[0], name), cmd, exit=(1, 2), setup=setup, bound=5,
                           located=False, absent=("o.png",)))

    def frames_with(special):
        def s(w):
            timeline()(w)
            subprocess.run([BIN, "animate", os.path.join(w, "t.yaml"), "-q", "-o", os.path.join(w, "f/f_%03d.png")],
                           check=True)
            os.remove(os.path.join(w, "f/f_001.png"))
            special(os.path.join(w, "f/f_001.png"))
        return s

    for name, special in [("fifo", os.mkfifo), ("link to /dev/zero", lambda p: os.symlink("/dev/zero", p)),
                          ("empty file", lambda p: open(p, "wb").close()),
                          ("truncated png", lambda p: open(p, "wb").write(b"\x89PNG\r\n\x1a\n\0\0\0\rIHDR"))]:
        cs.append(Case("resume over a %s frame" % name, ["animate", "@/t.yaml", "-q", "--resume", "-o",
                                                          "@/f/f_%03d.png"], exit=(0, 2), setup=frames_with(special),
                       bound=5, located=False))
        cs.append(Case("encode a sequence with a %s frame" % name, ["encode", "@/f/f_%03d.png", "-q", "-o", "@/v.mp4"],
                       exit=(1, 2), setup=frames_with(special), bound=5, located=False, absent=("v.mp4",)))
    cs.append(Case("encode: a stray f_2000000000.png", ["encode", "@/f/f_%03d.png", "-q", "-o", "@/v.mp4"],
                   setup=frames_with(lambda p: open(p.replace("f_001", "f_2000000000"), "w").close()),
                   absent=("v.mp4",), located=False))
    cs.append(Case("encode: nothing matches", ["encode", "@/f_%03d.png", "-o", "@/v.mp4"], exit=(1, 2),
                   absent=("v.mp4",), located=False))
    cs.append(Case("stdin: a scene on stdin", ["render", "-", "-o", "@/o.png"], exit=(0, 2), stdin=SCENE.encode(),
                   located=False))
    # Signals during long phases: exit 130 within about a second of the first one.
    long_formula = "+".join("0.0001*sin(%d*t)" % i for i in range(100))
    long_tl = SCENE + "fps: 1000\nframes: 1000000\ntracks:\n  fractal.mu.j: {expr: \"%s\"}\n" % long_formula

    def long_audio(w):
        wav(os.path.join(w, "long.wav"), seconds=600)
        timeline(SCENE + "audio: long.wav\nfps: 1000\nduration: audio\ntracks:\n"
                 "  fractal.mu.j: {audio: {band: [100, 400]}}\n")(w)

    heavy = "image: {width: 1600, height: 1200, samples: 16}\nmarch: {z_resolution: 4000}\n"
    for sig in (signal.SIGTERM, signal.SIGINT):
        sname = signal.Signals(sig).name
        for name, args, setup in [
            ("validate a million formula frames", ["validate", "@/t.yaml"], timeline(long_tl)),
            ("animate validating a million frames", ["animate", "@/t.yaml", "-q", "-o", "@/f/f_%07d.png"],
             timeline(long_tl)),
            ("sheet of a million frames", ["sheet", "@/t.yaml", "-o", "@/s.png", "--count", "40", "--thumb-width",
                                           "600", "--threads", "1"], timeline(long_tl)),
            ("sample analysing a long soundtrack", ["sample", "@/t.yaml", "--frame", "0"], long_audio),
            ("encode reading a long soundtrack", ["encode", "@/f_%03d.png", "--timeline", "@/t.yaml", "-o", "@/v.mp4"],
             long_audio),
            ("render a heavy still", ["render", "@/s.yaml", "-o", "@/o.png", "--threads", "1"],
             timeline("image: {width: 3840, height: 2160, samples: 64}\nmarch: {z_resolution: 4000}\n", "s.yaml")),
            ("animate a heavy video", ["animate", "@/t.yaml", "-q", "--threads", "1", "-o", "@/v.mp4"],
             timeline(heavy + "fps: 10\nframes: 20\n")),
        ]:
            cs.append(Case("%s during %s" % (sname, name), args, exit=(130,), setup=setup, signal_at=0.5, sig=sig,
                           bound=1.5, located=False, promise="exit 130 within 1.5 s of %s" % sname))
    return cs


def main():
    if not os.access(BIN, os.X_OK):
        print("sweep: no julia4d at %s (build it, or give its path)" % BIN, file=sys.stderr)
        return 2
    all_cases = [c for c in cases() if not ONLY or ONLY.search(c.name)]
    if "--list" in sys.argv:
        for c in all_cases:
            print(c.name)
        return 0
    root = tempfile.mkdtemp(prefix="julia4d-sweep-")
    held = broke = 0
    width = max(len(c.name) for c in all_cases)
    try:
        for i, c in enumerate(all_cases):
            problems, rc, seconds, first = run_case(c, os.path.join(root, "c%03d" % i))
            ok = not problems
            held += ok
            broke += not ok
            print("%-*s  %-5s  exit %3d  %5.2fs  %s%s" % (width, c.name[:width], "held" if ok else "BROKE", rc, seconds,
                                                         c.promise, "" if ok else "  <- " + "; ".join(problems)))
            if not ok and first:
                print("%-*s         stderr: %s" % (width, "", first[:120]))
            sys.stdout.flush()
    finally:
        shutil.rmtree(root, ignore_errors=True)
    print("\n%d inputs: %d held, %d broke" % (held + broke, held, broke))
    return 1 if broke else 0


if __name__ == "__main__":
    sys.exit(main())
