#!/usr/bin/env python3
"""The studio's editors in a real headless Chromium (the harness of tests/studio_browser.py).

Usage: studio_graph_browser.py JULIA4D_BINARY SOURCE_DIR

Opens a timeline with a soundtrack, a keyed track with a bezier segment and an audio track, and
checks against the real server, the real page and the real CLI:
  - the graph editor draws each track from the server's samples, which equal `julia4d sample`;
    a drag moves a key in time and value, the inspector changes its interp, value and bezier
    control, and the saved timeline has the key moved;
  - the look panel (generated from the key registry) edits exposure, a 4D light direction and
    the tone curve, and the view equals `julia4d render` of the sampled frame with those keys;
  - a formula track made and edited as text is saved; a syntax error is shown at its column;
  - the audio track is drawn over the soundtrack's waveform and band envelope, and the page's
    audio element plays in sync with the timeline while it plays.
Exit 77 (skipped) when Chromium, chromedriver or selenium is missing.
"""

import base64
import math
import os
import re
import shutil
import struct
import subprocess
import sys
import tempfile
import time
import wave

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from studio_browser import (JS_CANVAS_RGB, SKIP, Failure, browser_binaries, check, png_rgb,  # noqa: E402
                            shut_down, start_chrome)

FPS, FRAMES, RATE = 10, 20, 22050
TIMELINE = """# the graph editor test's timeline
fps: 10
frames: 20
audio: beat.wav
fractal: {mu: [-0.2, 0.8, 0, 0], max_iterations: 8}
camera: {position: [0, 0, 3, 0], fov: 40}
image: {width: 320, height: 180}
tracks:
  camera.fov:
    - {frame: 0, value: 40, interp: linear}
    - {frame: 10, value: 50, interp: bezier, out: 58}
    - {frame: 19, value: 45}
  fractal.mu.j: {audio: {band: [60, 200], attack: 0.01, release: 0.1, range: [0, 0.1]}}
"""


def write_beat(path):
    """2 s of silence with 100 Hz bursts at 0.2-0.5 s and 1.2-1.5 s (16-bit mono wav)."""
    frames = bytearray()
    for i in range(2 * RATE):
        t = i / RATE
        on = 0.2 <= t < 0.5 or 1.2 <= t < 1.5
        frames += struct.pack("<h", int(20000 * math.sin(2 * math.pi * 100 * t)) if on else 0)
    with wave.open(path, "wb") as w:
        w.setnchannels(1)
        w.setsampwidth(2)
        w.setframerate(RATE)
        w.writeframes(bytes(frames))


def main():
    if len(sys.argv) != 3:
        print(__doc__)
        return 2
    exe = os.path.abspath(sys.argv[1])
    binaries = browser_binaries()
    if binaries is None:
        return SKIP
    from selenium.webdriver.common.actions.action_builder import ActionBuilder
    from selenium.webdriver.common.by import By

    work = tempfile.mkdtemp(prefix="julia4d-studio-graph-")
    folder = os.path.join(work, "project")
    os.makedirs(folder)
    with open(os.path.join(folder, "edit.yaml"), "w") as f:
        f.write(TIMELINE)
    write_beat(os.path.join(folder, "beat.wav"))

    server = subprocess.Popen([exe, "studio", "edit.yaml", "--port", "0"], cwd=folder,
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    driver = None
    try:
        url = server.stdout.readline().strip()
        check(url.startswith("http://127.0.0.1:"),
              "the studio opens a timeline with a soundtrack and an audio track (%r; %s)"
              % (url, "" if url else server.stderr.read().strip()))

        driver = start_chrome(binaries, (1400, 900), ["--autoplay-policy=no-user-gesture-required"],
                              {"goog:loggingPrefs": {"browser": "ALL"}})
        driver.get(url)

        def js(code, *args):
            return driver.execute_script(code, *args)

        def wait(cond_js, what, timeout=60):
            end = time.time() + timeout
            while time.time() < end:
                if js("return !!(" + cond_js + ")"):
                    return
                time.sleep(0.02)
            raise Failure("timed out waiting for " + what + "; page says: " +
                          driver.find_element(By.ID, "message").text)

        def settle():
            wait("studio.drawnFull === studio.gen && !studio.pumping", "the full frame")

        def set_input(selector, value, event="change"):
            js("const e = document.querySelector(arguments[0]); e.value = arguments[1];"
               "e.dispatchEvent(new Event(arguments[2], {bubbles: true}));", selector, str(value), event)

        def sample(path, frame):
            return subprocess.run([exe, "sample", path, "--frame", str(frame)], capture_output=True,
                                  text=True, check=True).stdout

        def sampled_number(text, section, key):
            block = re.search(r"^%s:\n((?:  .*\n)+)" % section, text, re.M).group(1)
            v = re.search(r"^\s+%s: (.*)$" % key, block, re.M).group(1).strip()
            return [float(x) for x in v.strip("[]").split(",")] if v.startswith("[") else float(v)

        def track(path):
            return js("return graph.tracks.find((t) => t.path === arguments[0]) || null", path)

        def save(name):
            set_input("#saveName", name)
            js("delete document.body.dataset.saved")
            driver.find_element(By.ID, "save").click()
            wait("document.body.dataset.saved === '%s'" % name, "the save")
            return os.path.join(folder, name)

        wait("document.body.dataset.ready === '1' && studio.drawnFull > 0 && document.body.dataset.graphDrawn",
             "the page and the graph")
        timeline = os.path.join(folder, "edit.yaml")

        # ---- the graph editor draws what the timeline evaluates ----
        frames = js("return graph.frames")
        fov = js("return graph.curves['camera.fov'][0]")
        check(frames == list(range(FRAMES)), "the graph has a sample per frame (%d)" % len(frames))
        for f in (3, 12, 15, 19):
            want = sampled_number(sample(timeline, f), "camera", "fov")
            check(fov[f] == want, "the fov curve at frame %d is what `julia4d sample` gives (%r, %r)" % (f, fov[f], want))

        # ---- a drag moves a key in time and value ----
        js("document.getElementById('graphShow').value = 'camera.fov#0';"
           "document.getElementById('graphShow').dispatchEvent(new Event('change'));"
           "document.getElementById('graphCanvas').scrollIntoView({block: 'center'})")
        x0, y0 = js("return graph.keyPoint('camera.fov', 0, 10)")
        x1, y1 = js("return graph.toClient(14, 56)")
        action = ActionBuilder(driver)
        action.pointer_action.move_to_location(int(round(x0)), int(round(y0))).pointer_down()
        action.pointer_action.move_to_location(int(round(x1)), int(round(y1))).pointer_up()
        before = js("return Number(document.body.dataset.graphDrawn)")
        action.perform()
        wait("Number(document.body.dataset.graphDrawn) > %d" % before, "the graph after the drag")
        t = track("camera.fov")
        keys = [k["frame"] for k in t["keys"]]
        moved = [k for k in t["keys"] if k["frame"] == 14]
        check(keys == [0, 14, 19] and moved and abs(moved[0]["value"][0] - 56) < 0.5,
              "a drag in the graph moves the fov key from frame 10 to 14 and its value near 56 (%s)" % t["keys"])
        check(moved[0]["interp"] == "bezier" and moved[0]["out"] == [58], "the moved key keeps its interp and control")
        dragged = moved[0]["value"][0]
        settle()

        # the inspector: the key's value typed, its interp and its bezier control changed
        set_input('[data-graph="out"]', 60)
        wait("graph.tracks.find((t) => t.path === 'camera.fov').keys[1].out[0] === 60", "the typed bezier control")
        fov = js("return graph.curves['camera.fov'][0]")
        check(fov[16] == sampled_number(sample(save("graph.yaml"), 16), "camera", "fov"),
              "after the control moved, the curve still equals the saved timeline's frames (%r)" % fov[16])
        set_input('[data-graph="interp"]', "linear")
        wait("graph.tracks.find((t) => t.path === 'camera.fov').keys[1].interp === 'linear'", "the interp change")
        fov = js("return graph.curves['camera.fov'][0]")
        check(abs(fov[16] - (dragged + (45 - dragged) * 2 / 5)) < 1e-9, "a linear key draws a straight segment (%r)" % fov[16])
        saved = save("graph.yaml")
        text = open(saved).read()
        fov_track = re.search(r"^  camera.fov:\n((?:    .*\n)+)", text, re.M).group(1)
        check(re.findall(r"frame: (\d+)", fov_track) == ["0", "14", "19"] and "frame: 14, value: %s, interp: linear, out: 60}" % ("%r" % dragged).removesuffix(".0") in fov_track,
              "the saved timeline has the fov key at frame 14, not 10 (%s)" % fov_track.strip())
        s14 = sample(saved, 14)
        check(sampled_number(s14, "camera", "fov") == dragged,
              "`julia4d sample --frame 14` of the saved file has the dragged value %r" % dragged)
        settle()

        # ---- the selected key deleted alone, then undone ----
        keys_of = lambda: {t["path"]: [k["frame"] for k in t.get("keys", [])] for t in js("return graph.tracks")}
        before_delete = keys_of()
        before = js("return Number(document.body.dataset.graphDrawn)")
        driver.find_element(By.CSS_SELECTOR, '[data-graph="delete"]').click()
        wait("Number(document.body.dataset.graphDrawn) > %d" % before, "the graph after the key's delete")
        after_delete = keys_of()
        check(after_delete["camera.fov"] == [0, 19] and
              all(after_delete[p] == f for p, f in before_delete.items() if p != "camera.fov"),
              "the graph's delete takes the selected fov key at 14 and no other key (%s)" % after_delete)
        check(sampled_number(sample(save("deleted.yaml"), 14), "camera", "fov") != dragged,
              "the saved timeline no longer holds the deleted key's value at frame 14")
        before = js("return Number(document.body.dataset.graphDrawn)")
        js("undo()")
        wait("Number(document.body.dataset.graphDrawn) > %d" % before, "the graph after undo")
        check(keys_of() == before_delete, "undo brings the deleted key back")
        settle()

        # ---- the look panel, from the key registry ----
        registry = js("return look.registry.map((p) => p.path)")
        keys_out = subprocess.run([exe, "keys"], capture_output=True, text=True, check=True).stdout
        listed = re.findall(r"^\| `([a-z0-9_]+\.[a-z0-9_.]+)` \|", keys_out, re.M)
        check(registry == listed and len(listed) > 60,
              "the look panel knows every key `julia4d keys` lists, in its order (%d, %d)" % (len(registry), len(listed)))
        generated = js("return document.querySelectorAll('#look [data-key]').length")
        check(generated > 100, "the look panel has a control for every key or component the other panels lack (%d)" % generated)
        for key in ["shading.exposure", "shading.light.y", "shading.tone", "shading.fog.density", "shading.ao",
                    "cut.plane1.normal.w", "image.samples", "shading.palette.low.r", "shading.coloring"]:
            check(len(driver.find_elements(By.CSS_SELECTOR, '#look [data-key="%s"]' % key)) == 1,
                  "the look panel has a control for %s" % key)
        w, h, b64 = js(JS_CANVAS_RGB)
        plain = base64.b64decode(b64)
        set_input('#look [data-key="shading.exposure"]', 1)
        set_input('#look [data-key="shading.light.y"]', -0.8)
        set_input('#look [data-key="shading.tone"]', "filmic")
        settle()
        w, h, b64 = js(JS_CANVAS_RGB)
        page = base64.b64decode(b64)
        scene = os.path.join(work, "frame.yaml")
        frame = js("return studio.frame")
        with open(scene, "w") as f:
            f.write(sample(saved, frame))
        light = js("return studio.values['shading.light']")
        png = os.path.join(work, "look.png")
        subprocess.run([exe, "render", scene, "-o", png, "--set", "shading.exposure=1",
                        "--set", "shading.light=[%s]" % ", ".join(repr(x) for x in light),
                        "--set", "shading.tone=filmic"], check=True, capture_output=True)
        rw, rh, ref = png_rgb(png)
        check(page != plain, "a look-panel change renders a different image")
        diff = sum(1 for a, b in zip(page, ref) if a != b)
        check((w, h) == (rw, rh) and diff == 0,
              "the view of frame %d equals `julia4d render` with exposure 1, the light's y -0.8 and filmic tone (%d of %d bytes differ)"
              % (frame, diff, len(ref)))
        check(js("return studio.touched.has('shading.exposure')"), "a look-panel edit marks its key touched (Add key keys it)")

        # ---- a formula track, edited as text ----
        set_input("#newFormulaPath", "camera.rotate.xw", "input")
        set_input("#newFormula", "360*t/T", "input")
        driver.find_element(By.ID, "addFormula").click()
        wait("graph.tracks.some((t) => t.path === 'camera.rotate.xw' && t.form === 'expr')", "the formula track")
        check(js("return graph.curves['camera.rotate.xw'][0][5]") == 90.0, "the formula's curve: 90 degrees at frame 5")
        field = '[data-formula="camera.rotate.xw:expr"]'
        set_input(field, "20*sin(2*pi*t/8))", "input")
        driver.find_element(By.CSS_SELECTOR, '[data-set-formula="camera.rotate.xw:expr"]').click()
        box = '[data-formula-error="camera.rotate.xw:expr"]'
        wait("document.querySelector('%s').dataset.column" % box, "the formula's error")
        column = js("return document.querySelector(arguments[0]).dataset.column", box)
        shown = js("return document.querySelector(arguments[0]).textContent", box)
        sel = js("const e = document.querySelector(arguments[0]); return [e.selectionStart, e.selectionEnd]", field)
        check(column == "17" and "\n" + " " * 16 + "^ column 17" in shown and "parenthesis" in shown,
              "a syntax error is shown at its column, a caret under the extra ')' (%r)" % shown)
        check(sel == [16, 17], "the bad character is selected in the formula's field (%s)" % sel)
        # the CLI's own column for it, inside the YAML scalar, agrees
        bad = os.path.join(work, "bad.yaml")
        with open(bad, "w") as f:
            f.write("fps: 10\nframes: 20\ntracks:\n  camera.rotate.xw: {expr: \"20*sin(2*pi*t/8))\"}\n")
        err = subprocess.run([exe, "validate", bad], capture_output=True, text=True).stderr
        m = re.search(r"bad.yaml:4:(\d+):", err)
        check(m is not None and int(m.group(1)) == len('  camera.rotate.xw: {expr: "') + 17,
              "`julia4d validate` names the same character (%s)" % err.strip())
        set_input(field, "20*sin(2*pi*t/8)", "input")
        driver.find_element(By.CSS_SELECTOR, '[data-set-formula="camera.rotate.xw:expr"]').click()
        wait("graph.tracks.find((t) => t.path === 'camera.rotate.xw').expr[0] === '20*sin(2*pi*t/8)'", "the fixed formula")
        wait("!document.querySelector('%s').textContent" % box, "the error to clear")
        saved = save("formula.yaml")
        text = open(saved).read()
        check('camera.rotate.xw: {expr: "20*sin(2*pi*t/8)"}' in text, "the saved timeline has the formula track")
        rot = re.search(r"^  rotate:\n((?:    .*\n)+)", sample(saved, 6), re.M).group(1)
        xw = float(re.search(r"xw: (.*)", rot).group(1))
        check(abs(xw - 20 * math.sin(2 * math.pi * 0.6 / 8)) < 1e-12, "the saved formula drives frame 6 (xw %r)" % xw)
        check("audio: beat.wav" in text and "fractal.mu.j: {audio: {band: [60, 200]" in text,
              "saving keeps the soundtrack and the audio track")

        # ---- the audio track over the waveform and envelope ----
        wait("document.querySelector('[data-audio-track=\"fractal.mu.j\"]')?.dataset.drawn !== undefined", "the audio track")
        audio = js("return tracksView.audio")
        dt = audio["waveSeconds"]
        check(abs(audio["duration"] - 2.0) < 1e-9 and abs(len(audio["waveMax"]) * dt - FRAMES / FPS) < 1e-9,
              "the soundtrack's waveform, a min and max over %d pieces of %.4f s" % (len(audio["waveMax"]), dt))

        def peak(t0, t1):
            return max(audio["waveMax"][int(t0 / dt + 1e-9):int(t1 / dt + 1e-9)])
        check(peak(0.21, 0.49) > 0.6 and peak(0.51, 1.19) == 0 and peak(1.21, 1.49) > 0.6 and peak(1.51, 2.0) == 0,
              "the waveform shows the bursts at 0.2-0.5 s and 1.2-1.5 s and silence between")
        check(audio["envFrames"] == list(range(FRAMES)), "an envelope value per frame")
        env = audio["envelopes"]["fractal.mu.j"]["envelope"]
        mu = js("return graph.curves['fractal.mu.j'][0]")
        for f in (3, 8, 13):
            want = sampled_number(sample(saved, f), "fractal", "mu")[2]
            check(mu[f] == want and abs(env[f] * 0.1 - want) < 1e-12,
                  "frame %d: the audio track's value %r is the envelope mapped to its range, as `julia4d sample` gives" % (f, want))
        pix = js("""const c = document.querySelector('[data-audio-track="fractal.mu.j"]');
                    const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
                    let wave = 0, env = 0;
                    for (let i = 0; i < d.length; i += 4) {
                      if (d[i] === 0x3b && d[i + 1] === 0x44 && d[i + 2] === 0x52) wave++;
                      if (d[i] > 200 && d[i + 1] > 140 && d[i + 1] < 200 && d[i + 2] < 90) env++;
                    }
                    return [wave, env];""")
        check(pix[0] > 200 and pix[1] > 50, "the track's canvas shows the waveform and the envelope (%s pixels)" % pix)

        # ---- the audio track's band and range typed on the page ----
        before = js("return Number(document.body.dataset.graphDrawn)")
        set_input('[data-audio-field="fractal.mu.j:to"]', "150", event="input")
        js("document.querySelectorAll('[data-audio-field=\"fractal.mu.j:to\"]')[1].value = '0.2'")
        driver.find_element(By.CSS_SELECTOR, '[data-set-audio="fractal.mu.j"]').click()
        wait("Number(document.body.dataset.graphDrawn) > %d" % before, "the graph after the band was set")
        band = track("fractal.mu.j")["audio"]
        check(band["band"] == [60, 150] and band["range"] == [[0], [0.2]],
              "the audio track's band and range are set from the page (%s)" % band)
        saved = save("band.yaml")
        text = open(saved).read()
        check("fractal.mu.j: {audio: {band: [60, 150], attack: 0.01, release: 0.1, range: [0, 0.2]}}" in text,
              "the saved timeline holds the new band and range")
        mu = js("return graph.curves['fractal.mu.j'][0]")
        for f in (3, 13):
            want = sampled_number(sample(saved, f), "fractal", "mu")[2]
            check(mu[f] == want, "frame %d: the graph shows the new band's value %r, as `julia4d sample` gives" % (f, want))
        settle()

        # ---- bezier for new keys ----
        before = js("return Number(document.body.dataset.graphDrawn)")
        js("document.getElementById('interp').value = 'bezier'")
        driver.find_element(By.ID, "addKey").click()
        wait("Number(document.body.dataset.graphDrawn) > %d" % before, "the graph after Add key")
        key0 = track("camera.fov")["keys"][0]
        check(key0["frame"] == 0 and key0["interp"] == "bezier", "Add key with bezier keys bezier (%s)" % key0)
        check(track("camera.rotate.xw")["form"] == "expr" and track("fractal.mu.j")["form"] == "audio",
              "Add key leaves the formula and audio tracks as they are")

        # The docs' picture, on request only (a test run leaves the tree clean).
        shot = os.environ.get("J4D_STUDIO_GRAPH_SCREENSHOT")
        if shot:
            driver.set_window_size(1400, 1240)
            js("document.querySelector('#look details[data-group=\"shading\"]').open = true;"
               "document.getElementById('graphShow').value = 'all';"
               "document.getElementById('graphShow').dispatchEvent(new Event('change'));"
               "window.scrollTo(0, 0)")
            before = js("return studio.gen")
            set_input("#frame", 14)
            wait("studio.gen > %d && studio.drawnFull === studio.gen && !studio.pumping" % before, "frame 14")
            driver.save_screenshot(shot)
            print("screenshot:", shot)
            driver.set_window_size(1400, 900)

        # ---- the soundtrack plays in sync with the timeline ----
        wait("document.getElementById('soundtrack').readyState >= 1", "the soundtrack to load")
        check(abs(js("return document.getElementById('soundtrack').duration") - 2.0) < 0.01,
              "the page's audio element holds the soundtrack (2 s)")
        before = js("return studio.gen")
        set_input("#frame", 0)
        wait("studio.gen > %d && studio.drawnFull === studio.gen && !studio.pumping" % before, "frame 0")
        driver.find_element(By.ID, "play").click()
        wait("studio.playing && document.getElementById('soundtrack').currentTime > 0.6", "the sound to play", timeout=20)
        drift = js("""const a = document.getElementById('soundtrack');
                      return [a.paused, a.currentTime, studio.frame / studio.state.fps];""")
        check(not drift[0] and abs(drift[1] - drift[2]) < 0.35,
              "while the timeline plays, the sound plays and the frame follows it (sound %.2f s, frame at %.2f s)"
              % (drift[1], drift[2]))
        driver.find_element(By.ID, "play").click()
        wait("document.body.dataset.playing === '0'", "playback to stop")
        check(js("return document.getElementById('soundtrack').paused"), "stopping the timeline pauses the sound")

        severe = [e["message"] for e in driver.get_log("browser")
                  if e["level"] == "SEVERE" and "status of 400" not in e["message"]]
        check(not severe, "the page logged no errors (%s)" % severe)
        print("PASS")
        return 0
    except Failure as e:
        print("FAIL:", e)
        return 1
    finally:
        shut_down(driver, server, work)


if __name__ == "__main__":
    sys.exit(main())
