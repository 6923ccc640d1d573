#!/usr/bin/env python3
"""julia4d studio in a real headless Chromium (Debian's chromium + chromium-driver + python3-selenium).

Usage: studio_browser.py JULIA4D_BINARY SOURCE_DIR

Checks, against the real server and the real page:
  - the page loads with the token and shows a rendered (non-blank) canvas;
  - a drag changes the image and the camera fields;
  - adding two keys and saving writes a timeline whose tracks hold those values;
  - scrubbing to a frame shows exactly the pixels of `julia4d render` of `julia4d sample`;
  - requests without the token get 403; path traversal (.., absolute, a symlink out) is refused;
    an oversized body is refused;
  - "render video" runs in the background, links the finished file, and keeps running when the
    page is closed; SIGINT stops the server cleanly.
Prints the latency from a drag event to the first draft image and to the full frame, measured on
the page with performance.now(), and saves a screenshot (to $J4D_STUDIO_SCREENSHOT, e.g. docs/studio.png, when set).
Exit 77 (skipped) when Chromium, chromedriver or selenium is missing.
"""

import json
import os
import re
import shutil
import signal
import statistics
import struct
import subprocess
import sys
import tempfile
import time
import urllib.error
import urllib.request
import zlib

SKIP = 77


def find_selenium():
    try:
        import selenium  # noqa: F401
    except ImportError:
        # Debian's python3-selenium lives in the system Python's dist-packages; a pyenv or venv
        # python3 earlier on PATH does not see it.
        sys.path.append("/usr/lib/python3/dist-packages")
        try:
            import selenium  # noqa: F401
        except ImportError:
            return False
    return True


def png_rgb(path):
    """Decodes an 8-bit RGB, non-interlaced PNG (what julia4d writes) to (w, h, bytes)."""
    data = open(path, "rb").read()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", path
    i, idat = 8, b""
    while i < len(data):
        (n,) = struct.unpack(">I", data[i : i + 4])
        kind, chunk = data[i + 4 : i + 8], data[i + 8 : i + 8 + n]
        i += 12 + n
        if kind == b"IHDR":
            w, h, depth, ctype, _, _, interlace = struct.unpack(">IIBBBBB", chunk)
            assert depth == 8 and ctype == 2 and interlace == 0, (depth, ctype, interlace)
        elif kind == b"IDAT":
            idat += chunk
    raw = zlib.decompress(idat)
    stride = w * 3
    out = bytearray(h * stride)
    prev = bytearray(stride)
    pos = 0
    for y in range(h):
        f = raw[pos]
        line = bytearray(raw[pos + 1 : pos + 1 + stride])
        pos += 1 + stride
        if f == 1:
            for x in range(3, stride):
                line[x] = (line[x] + line[x - 3]) & 255
        elif f == 2:
            for x in range(stride):
                line[x] = (line[x] + prev[x]) & 255
        elif f == 3:
            for x in range(stride):
                left = line[x - 3] if x >= 3 else 0
                line[x] = (line[x] + ((left + prev[x]) >> 1)) & 255
        elif f == 4:
            for x in range(stride):
                a = line[x - 3] if x >= 3 else 0
                b = prev[x]
                c = prev[x - 3] if x >= 3 else 0
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                pr = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
                line[x] = (line[x] + pr) & 255
        out[y * stride : (y + 1) * stride] = line
        prev = line
    return w, h, bytes(out)


class Failure(Exception):
    pass


def check(cond, what):
    if not cond:
        raise Failure(what)
    print("ok:", what)


def http(url, method="GET", body=None):
    req = urllib.request.Request(url, data=body, method=method)
    try:
        with urllib.request.urlopen(req, timeout=30) as r:
            return r.status, r.read()
    except urllib.error.HTTPError as e:
        return e.code, e.read()


def split_steps(body):
    """The images of a quality=steps answer: [(head, png)], each a line of JSON and its bytes."""
    parts = []
    while body:
        nl = body.index(b"\n")
        head = json.loads(body[:nl])
        parts.append((head, body[nl + 1 : nl + 1 + head["bytes"]]))
        body = body[nl + 1 + head["bytes"] :]
    return parts


TIMELINE = """# the studio browser test's timeline
fps: 10
frames: 20
fractal: {mu: [-0.2, 0.8, 0, 0], max_iterations: 8}
camera: {position: [0, 0, 3, 0], fov: 40}
image: {width: 640, height: 360}
"""

# JavaScript run in the page.
JS_CANVAS_RGB = """
const c = document.getElementById('canvas');
const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
const rgb = new Uint8Array(c.width * c.height * 3);
for (let i = 0, j = 0; i < d.length; i += 4) { rgb[j++] = d[i]; rgb[j++] = d[i + 1]; rgb[j++] = d[i + 2]; }
let s = '';
for (let i = 0; i < rgb.length; i += 0x8000) s += String.fromCharCode.apply(null, rgb.subarray(i, i + 0x8000));
return [c.width, c.height, btoa(s)];
"""


def browser_binaries():
    """(chromium, chromedriver) when they and selenium are installed, else None (the test skips)."""
    chromium = shutil.which("chromium") or shutil.which("chromium-browser")
    driver_bin = shutil.which("chromedriver") or (
        "/usr/bin/chromedriver" if os.path.exists("/usr/bin/chromedriver") else None
    )
    if not chromium or not driver_bin or not find_selenium():
        print("SKIPPED: needs chromium, chromium-driver and python3-selenium (scripts/install-deps.sh)")
        return None
    return chromium, driver_bin


def start_chrome(binaries, size, extra_args=(), capabilities=None):
    """Headless Chromium at `size` (w, h) in sRGB at scale 1, with the given capabilities."""
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service

    opts = webdriver.ChromeOptions()
    opts.binary_location = binaries[0]
    for a in ["--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
              "--window-size=%d,%d" % size, "--force-device-scale-factor=1", "--force-color-profile=srgb",
              *extra_args]:
        opts.add_argument(a)
    for k, v in (capabilities or {}).items():
        opts.set_capability(k, v)
    driver = webdriver.Chrome(service=Service(binaries[1]), options=opts)
    driver.set_script_timeout(60)
    return driver


def shut_down(driver, server, work):
    """Closes the browser, stops the studio and removes the test's folder."""
    if driver is not None:
        try:
            driver.quit()
        except Exception:
            pass
    if server.poll() is None:
        server.kill()
        server.wait()
    shutil.rmtree(work, ignore_errors=True)


def main():
    if len(sys.argv) != 3:
        print(__doc__)
        return 2
    exe, source = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    binaries = browser_binaries()
    if binaries is None:
        return SKIP
    import base64

    from selenium.webdriver.common.action_chains import ActionChains
    from selenium.webdriver.common.by import By

    work = tempfile.mkdtemp(prefix="julia4d-studio-")
    folder = os.path.join(work, "project")
    os.makedirs(folder)
    with open(os.path.join(folder, "orbit.yaml"), "w") as f:
        f.write(TIMELINE)
    with open(os.path.join(work, "secret.txt"), "w") as f:
        f.write("SECRET\n")
    os.symlink(work, os.path.join(folder, "out"))  # a symlink that leads out of the folder

    server = subprocess.Popen(
        [exe, "studio", "orbit.yaml", "--port", "0"],
        cwd=folder,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    driver = None
    try:
        url = server.stdout.readline().strip()
        m = re.match(r"^(http://127\.0\.0\.1:\d+)/\?token=([0-9a-f]{32})$", url)
        check(m is not None, "the server prints http://127.0.0.1:PORT/?token=... (got %r)" % url)
        base, token = m.group(1), m.group(2)

        # ---- the token and the folder wall, over plain HTTP ----
        check(http(base + "/")[0] == 403, "the page without the token: 403")
        check(http(base + "/?token=" + "0" * 32)[0] == 403, "the page with a wrong token: 403")
        check(http(base + "/api/state")[0] == 403, "the API without the token: 403")
        check(http(base + "/studio.js")[0] == 403, "a page asset without the token: 403")
        status, _ = http(base + "/api/save?path=x.yaml", "POST", b"")
        check(status == 403 and not os.path.exists(os.path.join(folder, "x.yaml")), "save without the token: 403")
        t = "token=" + token
        for path, why in [
            ("../secret.txt", "'..'"),
            (os.path.join(work, "secret.txt"), "an absolute path"),
            ("out/secret.txt", "a symlink out of the folder"),
        ]:
            q = urllib.request.quote(path)
            status, body = http(base + "/files?%s&path=%s" % (t, q))
            check(status == 403 and b"SECRET" not in body, "reading %s is refused (403)" % why)
            status, _ = http(base + "/api/open?%s&path=%s" % (t, q), "POST", b"")
            check(status == 403, "opening %s is refused (403)" % why)
        status, _ = http(base + "/api/save?%s&path=%s" % (t, urllib.request.quote("../escaped.yaml")), "POST", b"")
        check(status == 403 and not os.path.exists(os.path.join(work, "escaped.yaml")), "saving to '..' is refused (403)")
        status, _ = http(base + "/api/render?%s&gen=1&quality=draft" % t, "POST", b"x" * (1 << 20))
        check(status == 413, "a 1 MiB request body is refused (413)")
        check(http(base + "/api/state?%s&x=%s" % (t, "a" * 9000))[0] == 414, "a 9 KB URL is refused (414)")
        check(http(base + "/files?%s&path=orbit.yaml" % t)[0] == 403, "a timeline is not served (only videos, stills, sound)")

        # ---- the full frame in steps: one render streams the one-sample image, then the antialiased one ----
        render = base + "/api/render?%s&client=steps&frame=3&gen=%d&quality=%s"
        _, first = http(render % (t, 1, "first"), "POST", b"")
        _, full = http(render % (t, 2, "full"), "POST", b"")
        status, body = http(render % (t, 3, "steps"), "POST", b"")
        parts = split_steps(body)
        check(status == 200 and [head["step"] for head, _ in parts] == ["first", "full"]
              and parts[0][1] == first and parts[1][1] == full and first != full,
              "quality=steps streams the one-sample view, then the antialiased one, each the PNG its own quality gives")
        check(http(render % (t, 2, "steps"), "POST", b"")[0] == 400, "a stale counter is refused before the stream starts (400)")
        status, body = http(render % (t, 4, "steps") + "&format=rgba", "POST", b"")
        raw = split_steps(body)
        for (head, pixels), (_, png) in zip(raw, parts):
            with open(os.path.join(work, "step.png"), "wb") as f:
                f.write(png)
            w, h, rgb = png_rgb(os.path.join(work, "step.png"))
            check(head["format"] == "rgba" and head["size"] == "%dx%d" % (w, h) and pixels[3::4] == b"\xff" * (w * h)
                  and bytes(b for i, b in enumerate(pixels) if i % 4 != 3) == rgb,
                  "format=rgba streams the %s step's own pixels: the PNG's bytes, opaque" % head["step"])
        check(len(raw) == 2, "format=rgba streams both steps")

        # ---- the page in Chromium ----
        driver = start_chrome(binaries, (1400, 900), capabilities={"goog:loggingPrefs": {"browser": "ALL"}})
        driver.get(url)

        def wait(cond_js, what, timeout=60):
            end = time.time() + timeout
            while time.time() < end:
                if driver.execute_script("return !!(" + cond_js + ")"):
                    return
                time.sleep(0.02)
            raise Failure("timed out waiting for " + what + "; page says: " +
                          driver.find_element(By.ID, "message").text)

        def wait_full(before):
            wait("window.studio && studio.gen > %d && studio.drawnFull === studio.gen" % before, "the full frame")

        def gen():
            return driver.execute_script("return studio.gen")

        def canvas_rgb():
            w, h, b64 = driver.execute_script(JS_CANVAS_RGB)
            return w, h, base64.b64decode(b64)

        def field(key):
            return driver.find_element(By.CSS_SELECTOR, '[data-key="%s"]' % key)

        def set_field(key, value):
            driver.execute_script(
                "const e = document.querySelector(arguments[0]); e.value = arguments[1];"
                "e.dispatchEvent(new Event('change'));", '[data-key="%s"]' % key, str(value))

        def goto(frame):
            before = gen()
            set_field_id("frame", frame)
            wait_full(before)

        def set_field_id(i, value):
            driver.execute_script(
                "const e = document.getElementById(arguments[0]); e.value = arguments[1];"
                "e.dispatchEvent(new Event('change'));", i, str(value))

        wait("document.body.dataset.ready === '1' && studio.drawnFull > 0", "the first frame")
        w, h, rgb = canvas_rgb()
        lit = sum(1 for i in range(0, len(rgb), 3 * 7) if max(rgb[i : i + 3]) > 16)
        check((w, h) == (640, 360) and lit > (w * h // 7) * 0.02,
              "the page shows a rendered, non-blank canvas (%dx%d, %d of %d sampled pixels lit)" % (w, h, lit, w * h // 7))

        # ---- drags: the image and the camera fields change; latency from the event ----
        canvas = driver.find_element(By.ID, "canvas")
        xz0 = field("camera.rotate.xz").get_attribute("value")
        yz0 = field("camera.rotate.yz").get_attribute("value")

        def drag(dx, dy):
            before = gen()
            actions = ActionChains(driver, duration=0)
            actions.move_to_element(canvas).click_and_hold().move_by_offset(dx, dy).release().perform()
            wait_full(before)

        drag(40, 0)
        _, _, rgb2 = canvas_rgb()
        xz1 = field("camera.rotate.xz").get_attribute("value")
        check(rgb2 != rgb, "a drag changes the image")
        check(xz1 != xz0 and abs(float(xz1) - 16.0) < 1e-9,
              "a horizontal drag of 40 px turns camera.rotate.xz by 16 degrees (%s -> %s)" % (xz0, xz1))
        drag(0, -25)
        check(field("camera.rotate.yz").get_attribute("value") != yz0, "a vertical drag turns camera.rotate.yz")
        # a continuous drag, a move every 4 ms for 1.5 s (faster than a draft comes back), keeps
        # showing new drafts while it lasts
        draws_during = driver.execute_async_script("""
            const done = arguments[arguments.length - 1];
            const c = document.getElementById('canvas');
            const r = c.getBoundingClientRect();
            let x = r.left + r.width / 2, y = r.top + r.height / 2, n = 0;
            const ev = (type) => new PointerEvent(type, {clientX: x, clientY: y, pointerId: 7, bubbles: true});
            c.dispatchEvent(ev('pointerdown'));
            const draws0 = studio.draws;
            const timer = setInterval(() => {
                x += (n++ < 190) ? 1 : -1;
                c.dispatchEvent(ev('pointermove'));
                if (n === 375) {
                    clearInterval(timer);
                    const drawn = studio.draws - draws0;
                    c.dispatchEvent(ev('pointerup'));
                    done(drawn);
                }
            }, 4);
        """)
        wait("studio.drawnFull === studio.gen", "the full frame after the continuous drag")
        check(draws_during >= 10, "a continuous drag shows images while it lasts (%d drawn in 1.5 s)" % draws_during)

        # a slow view (fixed method, 2M samples a ray) does not hold up the next one: its draft
        # is abandoned after 250 ms and its render cancelled on the server
        driver.execute_script("studio.saved = [studio.values['march.method'], studio.values['march.z_resolution']];"
                              "studio.values['march.method'] = 'fixed'; studio.values['march.z_resolution'] = 2000000;"
                              "studio.fromFrame = false; refresh();")
        time.sleep(0.5)
        t_fast = time.time()
        driver.execute_script("[studio.values['march.method'], studio.values['march.z_resolution']] = studio.saved;"
                              "refresh();")
        wait("studio.drawnFull === studio.gen && !studio.pumping", "the view after a slow one", timeout=20)
        check(time.time() - t_fast < 10, "a slow view is abandoned for a newer one (%.1f s)" % (time.time() - t_fast))

        # the wheel dollies (toward the target), pan mode moves the target and the eye together
        before = gen()
        driver.execute_script("document.getElementById('canvas').dispatchEvent("
                              "new WheelEvent('wheel', {deltaY: -200, bubbles: true, cancelable: true}))")
        wait_full(before)
        pos = driver.execute_script("return studio.values['camera.position']")
        check(abs(pos[2] - 3 * 2.718281828459045 ** -0.2) < 1e-9, "the wheel dollies the eye toward the target (z %s)" % pos[2])
        driver.find_element(By.CSS_SELECTOR, "input[name=mode][value=pan]").click()
        tgt0 = driver.execute_script("return studio.values['camera.target']")
        drag(30, 0)
        tgt1 = driver.execute_script("return studio.values['camera.target']")
        pos1 = driver.execute_script("return studio.values['camera.position']")
        moved = [b - a for a, b in zip(tgt0, tgt1)]
        check(any(abs(d) > 1e-6 for d in moved) and all(abs((q - p) - d) < 1e-9 for p, q, d in zip(pos, pos1, moved)),
              "a drag in pan mode moves the target, and the eye by the same amount (%s)" % moved)
        driver.find_element(By.CSS_SELECTOR, "input[name=mode][value=orbit]").click()

        driver.execute_script("studio.latency = {draft: [], first: [], full: []}; studio.serverMs = {draft: [], first: [], full: []};"
                              "studio.stages = {draft: [], first: [], full: []};")
        for i in range(12):
            drag(6 if i % 2 else -6, 3 if i % 3 else -3)
        lat = driver.execute_script("return studio.latency")
        server_ms = driver.execute_script("return studio.serverMs")
        stages = driver.execute_script("return studio.stages")
        check(len(lat["draft"]) >= 10 and len(lat["first"]) >= 10 and len(lat["full"]) >= 10,
              "latencies recorded for each drag (draft, one ray a pixel, antialiased) %s" % {k: len(v) for k, v in lat.items()})
        check(driver.execute_script("return location.search") == "", "the token left the address bar")

        # a bad value is answered with the one-line error, shown on the page; the view stays
        drawn = driver.execute_script("return studio.draws")
        set_field("camera.fov", "500")
        wait("document.getElementById('message').className === 'error'", "the error for fov 500")
        text = driver.find_element(By.ID, "message").text
        check(re.match(r"^request:\d+:\d+: error: camera.fov: ", text) is not None and "\n" not in text,
              "a bad value shows the server's one-line error (%r)" % text)
        check(driver.execute_script("return studio.draws") == drawn, "a bad value draws nothing")

        # ---- two keys ----
        goto(0)
        drag(50, 20)
        set_field("fractal.mu.i", "0.75")
        wait("studio.drawnFull === studio.gen", "the view after editing mu")
        v0 = driver.execute_script("return studio.values")
        driver.find_element(By.ID, "addKey").click()
        wait("studio.state.keyFrames.length === 1", "the first key")
        goto(12)
        drag(-30, 10)
        set_field("fractal.mu.i", "0.6")
        set_field("camera.fov", "35")
        wait("studio.drawnFull === studio.gen", "the view after editing mu and fov")
        v12 = driver.execute_script("return studio.values")
        driver.find_element(By.ID, "interp").send_keys("linear")
        driver.find_element(By.ID, "addKey").click()
        wait("studio.state.keyFrames.length === 2", "the second key")
        marks = driver.find_elements(By.CSS_SELECTOR, "#marks .mark")
        check([mk.get_attribute("data-frame") for mk in marks] == ["0", "12"], "the scrubber marks keys at 0 and 12")
        set_field_id("saveName", "keyed.yaml")
        driver.find_element(By.ID, "save").click()
        wait("document.body.dataset.saved === 'keyed.yaml'", "the save")
        saved = os.path.join(folder, "keyed.yaml")
        text = open(saved).read()
        check("tracks:" in text and "camera.rotate.xz:" in text and "fractal.mu:" in text,
              "the saved file has tracks for the camera and mu")

        def sample(frame):
            r = subprocess.run([exe, "sample", saved, "--frame", str(frame)], capture_output=True, text=True, check=True)
            return r.stdout

        def yaml_value(text, section, key):
            block = re.search(r"^%s:\n((?:  .*\n)+)" % section, text, re.M).group(1)
            m = re.search(r"^\s+%s: (.*)$" % key, block, re.M)
            v = m.group(1).strip()
            return json.loads(v) if v.startswith("[") else float(v)

        for frame, v in [(0, v0), (12, v12)]:
            s = sample(frame)
            check(yaml_value(s, "fractal", "mu") == v["fractal.mu"], "frame %d of the saved file has the key's mu %s" % (frame, v["fractal.mu"]))
            rot = re.search(r"^  rotate:\n((?:    .*\n)+)", s, re.M).group(1)
            xz = float(re.search(r"xz: (.*)", rot).group(1))
            check(xz == v["camera.rotate.xz"], "frame %d of the saved file has the key's rotate.xz %s" % (frame, xz))
            check(yaml_value(s, "camera", "position") == v["camera.position"], "frame %d has the key's camera position" % frame)
            check(yaml_value(s, "camera", "fov") == v["camera.fov"], "frame %d has the key's fov %s" % (frame, v["camera.fov"]))
        check(re.search(r"camera.rotate.xz:\n\s+- \{frame: 0, [^\n]*interp: smooth\}\n\s+- \{frame: 12, [^\n]*interp: linear\}",
                        text) is not None, "the keys carry the chosen interps")

        # ---- scrubbing shows what sample + render give, pixel for pixel ----
        for frame in (5, 12, 17):
            goto(frame)
            w, h, page = canvas_rgb()
            scene = os.path.join(work, "f%d.yaml" % frame)
            png = os.path.join(work, "f%d.png" % frame)
            with open(scene, "w") as f:
                f.write(sample(frame))
            subprocess.run([exe, "render", scene, "-o", png], check=True)
            rw, rh, ref = png_rgb(png)
            diff = sum(1 for a, b in zip(page, ref) if a != b)
            check((w, h) == (rw, rh) and diff == 0,
                  "scrubbed to frame %d: the canvas equals `julia4d render` of `julia4d sample` (%d of %d bytes differ)"
                  % (frame, diff, len(ref)))

        goto(8)
        # The README's picture is refreshed on request only, so a test run leaves the tree clean.
        shot = os.environ.get("J4D_STUDIO_SCREENSHOT") or os.path.join(work, "studio.png")
        driver.save_screenshot(shot)
        print("screenshot:", shot)

        # ---- play, move and delete keys (after the checks on the saved file) ----
        driver.find_element(By.ID, "play").click()
        wait("studio.playing && studio.frame >= 3", "playback to reach frame 3")
        driver.find_element(By.ID, "play").click()
        wait("document.body.dataset.playing === '0'", "playback to stop")
        # playback keeps the timeline's clock at draft size: 30 fps for 2 s
        set_field_id("fps", 30)
        driver.find_element(By.ID, "setLength").click()
        wait("studio.state.fps === 30", "fps 30")
        driver.find_element(By.ID, "play").click()
        time.sleep(2.2)
        driver.find_element(By.ID, "play").click()
        wait("document.body.dataset.playing === '0'", "playback to stop")
        times = driver.execute_script("return studio.playTimes")
        play_fps = (len(times) - 1) * 1000.0 / (times[-1] - times[0]) if len(times) > 1 else 0
        # (the rate is printed at the end, not asserted: speed belongs in benchmarks)
        check(len(times) >= 5, "playback at 30 fps draws drafts (%.1f a second)" % play_fps)
        set_field_id("fps", 10)
        driver.find_element(By.ID, "setLength").click()
        wait("studio.state.fps === 10", "fps 10 again")
        goto(12)
        set_field_id("moveTo", 14)
        driver.find_element(By.ID, "moveKey").click()
        wait("studio.state.keyFrames.join() === '0,14'", "the key to move to frame 14")
        driver.find_element(By.ID, "deleteKey").click()
        wait("studio.state.keyFrames.join() === '0'", "the key at 14 to go")
        print("ok: play runs the timeline; move and delete act on the keys at the scrubber's frame")

        # ---- render video: background job, progress, link ----
        set_field_id("videoName", "draft.mp4")
        driver.execute_script("document.getElementById('videoPreview').checked = true")
        driver.find_element(By.ID, "video").click()
        wait("document.querySelector('#jobs a[data-job]')", "the finished draft video's link", timeout=120)
        href = driver.find_element(By.CSS_SELECTOR, "#jobs a[data-job]").get_attribute("href")
        status, body = http(href + "&" + t)
        check(status == 200 and body == open(os.path.join(folder, "draft.mp4"), "rb").read() and len(body) > 1000,
              "the page links the finished video (%d bytes)" % len(body))
        probe = subprocess.run([exe, "probe", os.path.join(folder, "draft.mp4")], capture_output=True, text=True).stdout
        check("frames: 20" in probe and "width: 160" in probe, "the draft video has the timeline's 20 frames at draft size")

        driver.execute_script("document.getElementById('videoPreview').checked = false")
        set_field_id("videoName", "full.mp4")
        driver.find_element(By.ID, "video").click()
        wait("document.querySelectorAll('#jobs .job').length === 2", "the second job")
        # (the 400 the bad fov above asked for is expected)
        severe = [entry["message"] for entry in driver.get_log("browser")
                  if entry["level"] == "SEVERE" and "status of 400" not in entry["message"]]
        check(not severe, "the page logged no errors (%s)" % severe)
        msg = driver.find_element(By.ID, "message")
        check(msg.get_attribute("class") != "error", "the page shows no error (%r)" % msg.text)
        driver.quit()
        driver = None
        end = time.time() + 180
        while time.time() < end:
            jobs = json.loads(http(base + "/api/jobs?" + t)[1])
            if not jobs[1]["running"]:
                break
            time.sleep(0.2)
        check(jobs[1]["exitCode"] == 0 and jobs[1]["done"] == 20, "closing the page does not stop a running video (%s)" % jobs[1])
        probe = subprocess.run([exe, "probe", os.path.join(folder, "full.mp4")], capture_output=True, text=True).stdout
        check("frames: 20" in probe and "width: 640" in probe, "the full video has 20 frames at 640x360")

        # ---- Ctrl-C stops the server cleanly, and asks a running video to stop ----
        status, body = http(base + "/api/video?%s&save=keyed.yaml&output=stopped.mp4" % t, "POST", b"")
        check(status == 200, "a video started over the API (%s)" % body)
        end = time.time() + 60
        while time.time() < end and json.loads(http(base + "/api/jobs?" + t)[1])[2]["done"] < 1:
            time.sleep(0.05)
        check(json.loads(http(base + "/api/jobs?" + t)[1])[2]["state"] == "running", "the third video is running")
        server.send_signal(signal.SIGINT)
        rc = server.wait(timeout=20)
        err = server.stderr.read()
        check(rc == 0 and "stopped" in err, "SIGINT stops the server cleanly (exit %d)" % rc)
        probe = subprocess.run([exe, "probe", os.path.join(folder, "stopped.mp4")], capture_output=True, text=True).stdout
        frames = int(re.search(r"frames: (\d+)", probe).group(1)) if "frames:" in probe else 0
        check(1 <= frames <= 20, "the video running at SIGINT was closed playable (%d frames)" % frames)
        leftovers = [n for n in os.listdir(folder) if n.startswith(".")]
        check(not leftovers, "no temporary files left in the folder (%s)" % leftovers)

        med = lambda a: statistics.median(a)
        print("studio latency at 640x360 in Chromium (performance.now, drag event -> image drawn), %d drags:" % len(lat["draft"]))
        for q, size in [("draft", "160x90, z/4"), ("first", "640x360, 1 sample"), ("full", "640x360")]:
            print("  %-5s (%s): median %.1f ms, min %.1f, max %.1f; of which server render + PNG median %.1f ms"
                  % (q, size, med(lat[q]), min(lat[q]), max(lat[q]), med(server_ms[q])))
            st = stages[q]
            print("        stages (median ms): event to request %.1f, request to PNG received %.1f, decode + draw %.1f"
                  % tuple(med([x[k] for x in st]) for k in ("toRequest", "http", "draw")))
        print("  playback at the timeline's 30 fps, draft size: %.1f frames a second" % play_fps)
        print("  load average while measuring: %.2f %.2f %.2f" % os.getloadavg())
        print("PASS")
        return 0
    except Failure as e:
        print("FAIL:", e)
        return 1
    finally:
        shut_down(driver, server, work)


if __name__ == "__main__":
    sys.exit(main())
