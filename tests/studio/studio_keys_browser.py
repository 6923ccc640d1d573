#!/usr/bin/env python3
"""julia4d studio's editing in a real headless Chromium (the harness of tests/studio_browser.py).

Usage: studio_keys_browser.py JULIA4D_BINARY SOURCE_DIR

Checks, against the real server and the real page at 1280x720:
  - keying sets: key at 0 with the camera untouched, drag, key at 30, key at 59, save: frames 0,
    30 and 59 of the saved file, rendered by `julia4d render` of `julia4d sample`, equal the views
    keyed there byte for byte; the file's comments survive the save;
  - reload and a second tab draw at once; a bad (gen=-1) or stale counter is refused with 400
    and the page still draws;
  - undo restores the previous image and values (Ctrl+Z, Ctrl+Shift+Z, the buttons, and a
    timeline edit undone on the server);
  - keyboard shortcuts (Space, arrows, Home/End, I, Delete, Ctrl+S);
  - confirm before overwriting another file; the unsaved-changes prompt on leaving;
  - the small bugs: "Move key to" with an empty field moves nothing; a key past the last frame
    can be deleted; the mu sliders move at most 0.002 a pixel; errors clear on success; at
    1280x720 nothing covers the timeline's fields.
Saves a screenshot to $J4D_STUDIO_SCREENSHOT (e.g. docs/studio.png) when set.
Exit 77 (skipped) when Chromium, chromedriver or selenium is missing.
"""

import base64
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import studio_browser as harness  # noqa: E402
from studio_browser import Failure, check, http  # noqa: E402

TIMELINE = """# the keys browser test's timeline: a comment the studio must keep
fps: 30   # the rate
frames: 60
fractal: {mu: [-0.2, 0.8, 0, 0], max_iterations: 8}   # the constant
camera: {position: [0, 0, 3, 0], fov: 40}
image: {width: 320, height: 180}
"""

SHOT_TIMELINE = """# the figure-5 set, turned once around it and into w
fps: 30
frames: 60
fractal: {mu: [-0.803762, -0.40615, 0, 0], max_iterations: 8}
camera: {position: [0, 0.4, 3, 0], target: [0, 0, 0, 0], fov: 40}
image: {width: 640, height: 360}
tracks:
  camera.rotate.xz:
    - {frame: 0, value: 0, interp: smooth}
    - {frame: 30, value: 40}
    - {frame: 59, value: 80}
  camera.rotate.xw:
    - {frame: 0, value: 0, interp: linear}
    - {frame: 59, value: -30}
"""


def main():
    if len(sys.argv) != 3:
        print(__doc__)
        return 2
    exe, source = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    binaries = harness.browser_binaries()
    if binaries is None:
        return harness.SKIP
    from selenium.common.exceptions import NoAlertPresentException
    from selenium.webdriver.common.action_chains import ActionChains
    from selenium.webdriver.common.by import By
    from selenium.webdriver.common.keys import Keys

    work = tempfile.mkdtemp(prefix="julia4d-studio-keys-")
    folder = os.path.join(work, "project")
    os.makedirs(folder)
    with open(os.path.join(folder, "orbit.yaml"), "w") as f:
        f.write(TIMELINE)
    with open(os.path.join(folder, "other.yaml"), "w") as f:
        f.write("# someone else's file\n")
    server = subprocess.Popen([exe, "studio", "orbit.yaml", "--port", "0"], cwd=folder,
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    driver = None
    try:
        url = server.stdout.readline().strip()
        m = re.match(r"^(http://127\.0\.0\.1:\d+)/\?token=([0-9a-f]{32})$", url)
        check(m is not None, "the server prints its URL (got %r)" % url)
        base, token = m.group(1), m.group(2)
        t = "token=" + token

        driver = harness.start_chrome(binaries, (1280, 720), capabilities={"unhandledPromptBehavior": "ignore"})
        driver.get(url)
        # The page's inner size is 1280x720 (the headless window counts its own frame in).
        dw, dh = driver.execute_script("return [outerWidth - innerWidth, outerHeight - innerHeight]")
        driver.set_window_size(1280 + dw, 720 + dh)

        def js(code, *args):
            return driver.execute_script(code, *args)

        def wait(cond_js, what, timeout=60):
            end = time.time() + timeout
            while time.time() < end:
                try:
                    if js("return !!(" + cond_js + ")"):
                        return
                except Exception:
                    pass
                time.sleep(0.02)
            raise Failure("timed out waiting for " + what + "; page says: " + str(js(
                "return document.getElementById('message') && document.getElementById('message').textContent")))

        def ready(what):
            wait("window.studio && document.body.dataset.ready === '1' && studio.drawnFull > 0 && "
                 "studio.drawnFull === studio.gen && !studio.pumping", what)

        def settled():
            wait("studio.drawnFull === studio.gen && !studio.pumping && !studio.playing", "the full frame")

        def canvas_rgb():
            w, h, b64 = js(harness.JS_CANVAS_RGB)
            return w, h, base64.b64decode(b64)

        def lit(rgb):
            return sum(1 for i in range(0, len(rgb), 3 * 7) if max(rgb[i:i + 3]) > 16)

        def set_id(i, value, event="change"):
            js("const e = document.getElementById(arguments[0]); e.value = arguments[1];"
               "e.dispatchEvent(new Event(arguments[2]));", i, str(value), event)

        def goto(frame):
            before = js("return studio.gen")
            set_id("frame", frame)
            wait("studio.frame === %d && studio.gen > %d" % (frame, before), "frame %d" % frame)
            settled()

        def drag(dx, dy):
            before = js("return studio.gen")
            canvas = driver.find_element(By.ID, "canvas")  # this tab's
            ActionChains(driver, duration=0).move_to_element(canvas).click_and_hold().move_by_offset(dx, dy) \
                .release().perform()
            wait("studio.gen > %d" % before, "the drag's view")
            settled()

        def keys(*seq):
            chain = ActionChains(driver)
            for k in seq:
                chain = chain.send_keys(k)
            chain.perform()

        def chord(mod, key, shift=False):
            chain = ActionChains(driver).key_down(mod)
            if shift:
                chain = chain.key_down(Keys.SHIFT)
            chain = chain.send_keys(key)
            if shift:
                chain = chain.key_up(Keys.SHIFT)
            chain.key_up(mod).perform()

        def key_frames():
            return js("return studio.state.keyFrames")

        def values():
            return js("return JSON.parse(JSON.stringify(studio.values))")

        def render_saved(name, frame):
            scene = os.path.join(work, "%s-%d.yaml" % (name, frame))
            png = os.path.join(work, "%s-%d.png" % (name, frame))
            r = subprocess.run([exe, "sample", os.path.join(folder, name), "--frame", str(frame)],
                               capture_output=True, text=True, check=True)
            with open(scene, "w") as f:
                f.write(r.stdout)
            subprocess.run([exe, "render", scene, "-o", png], check=True, capture_output=True)
            return harness.png_rgb(png)

        ready("the first frame")
        _, _, first = canvas_rgb()
        check(lit(first) > 100, "the page draws (%d sampled pixels lit)" % lit(first))

        # ---- the layout at 1280x720: nothing covers the timeline's fields, nothing off screen ----
        size = js("return [innerWidth, innerHeight]")
        covered = js("""
            const out = [];
            for (const id of ['frame', 'scrub', 'addKey', 'deleteKey', 'moveKey', 'moveTo', 'fps', 'frames', 'save',
                              'undo', 'redo', 'keyingSet', 'play', 'message']) {
              const e = document.getElementById(id), r = e.getBoundingClientRect();
              const x = r.left + r.width / 2, y = r.top + Math.min(r.height / 2, 8);
              const at = document.elementFromPoint(x, y);
              if (r.bottom > innerHeight || r.right > innerWidth || !(at === e || e.contains(at))) out.push(id);
            }
            return out;""")
        check(size == [1280, 720] and not covered,
              "at %dx%d every timeline field is on screen and uncovered (covered: %s)" % (size[0], size[1], covered))
        check(js("return document.scrollingElement.scrollHeight <= innerHeight"), "the page itself does not scroll at 1280x720")

        # ---- keying sets: key at 0 untouched, drag, key at 30, key at 59, save, render ----
        js("document.getElementById('keyingSet').value = 'camera'")
        _, _, view0 = canvas_rgb()
        driver.find_element(By.ID, "addKey").click()
        wait("studio.state.keyFrames.join() === '0'", "the key at 0")
        goto(30)
        drag(60, 25)
        _, _, view30 = canvas_rgb()
        v30 = values()
        check(view30 != view0, "the drag at 30 changed the view")
        driver.find_element(By.ID, "addKey").click()
        wait("studio.state.keyFrames.join() === '0,30'", "the key at 30")
        goto(59)
        _, _, view59 = canvas_rgb()
        driver.find_element(By.ID, "addKey").click()
        wait("studio.state.keyFrames.join() === '0,30,59'", "the key at 59")
        set_id("saveName", "keyed.yaml")
        driver.find_element(By.ID, "save").click()
        wait("document.body.dataset.saved === 'keyed.yaml'", "the save")
        text = open(os.path.join(folder, "keyed.yaml")).read()
        check("# the keys browser test's timeline: a comment the studio must keep\n" in text and "fps: 30   # the rate\n" in text
              and "# the constant" in text, "the save keeps the file's comments and layout")
        for frame, view in [(0, view0), (30, view30), (59, view59)]:
            w, h, ref = render_saved("keyed.yaml", frame)
            diff = sum(1 for a, b in zip(view, ref) if a != b)
            check((w, h) == (320, 180) and diff == 0 and len(view) == len(ref),
                  "frame %d of the saved file, rendered by julia4d, equals the view keyed there (%d of %d bytes differ)"
                  % (frame, diff, len(ref)))
        goto(30)
        check(values()["camera.rotate.xz"] == v30["camera.rotate.xz"], "frame 30 shows the keyed rotate.xz again")

        # ---- undo / redo: the view's values and image, and a timeline edit ----
        goto(59)
        _, _, img_a = canvas_rgb()
        va = values()
        drag(-40, 15)
        _, _, img_b = canvas_rgb()
        vb = values()
        check(img_b != img_a and vb != va, "a drag changes the image and values")
        before = js("return studio.gen")
        chord(Keys.CONTROL, "z")
        wait("studio.gen > %d" % before, "the undo")
        settled()
        _, _, img_u = canvas_rgb()
        check(values() == va and img_u == img_a, "Ctrl+Z restores the previous values and image")
        before = js("return studio.gen")
        chord(Keys.CONTROL, "z", shift=True)
        wait("studio.gen > %d" % before, "the redo")
        settled()
        _, _, img_r = canvas_rgb()
        check(values() == vb and img_r == img_b, "Ctrl+Shift+Z redoes the drag")
        goto(45)
        driver.find_element(By.ID, "addKey").click()
        wait("studio.state.keyFrames.join() === '0,30,45,59'", "the key at 45")
        driver.find_element(By.ID, "undo").click()
        wait("studio.state.keyFrames.join() === '0,30,59'", "the undone key")
        driver.find_element(By.ID, "redo").click()
        wait("studio.state.keyFrames.join() === '0,30,45,59'", "the redone key")
        driver.find_element(By.ID, "undo").click()
        wait("studio.state.keyFrames.join() === '0,30,59' && !studio.pumping", "the undone key")
        print("ok: the Undo and Redo buttons take a key back and forth")

        # ---- shortcuts (the canvas has the focus, as after a drag) ----
        settled()
        js("document.getElementById('canvas').focus()")
        keys(Keys.END)
        wait("studio.frame === 59", "End")
        keys(Keys.HOME)
        wait("studio.frame === 0", "Home")
        keys(Keys.ARROW_RIGHT)
        wait("studio.frame === 1", "the right arrow")
        ActionChains(driver).key_down(Keys.SHIFT).send_keys(Keys.ARROW_RIGHT).key_up(Keys.SHIFT).perform()
        wait("studio.frame === 11", "Shift+right")
        keys(Keys.ARROW_LEFT)
        wait("studio.frame === 10", "the left arrow")
        settled()
        keys("i")
        wait("studio.state.keyFrames.join() === '0,10,30,59'", "I to add a key")
        keys(Keys.DELETE)
        wait("studio.state.keyFrames.join() === '0,30,59'", "Delete to delete it")
        keys(Keys.SPACE)
        wait("studio.playing && studio.frame >= 13", "Space to play")
        keys(Keys.SPACE)
        wait("document.body.dataset.playing === '0'", "Space to stop")
        print("ok: Space, the arrows, Home/End, I and Delete do what they say")
        settled()
        chord(Keys.CONTROL, "s")
        wait("document.body.dataset.saved === 'keyed.yaml' && document.body.dataset.dirty === '0'", "Ctrl+S")
        print("ok: Ctrl+S saves")

        # ---- the small bugs ----
        goto(30)
        set_id("moveTo", "")
        driver.find_element(By.ID, "moveKey").click()
        wait("document.getElementById('message').className === 'error'", "the empty Move key to")
        check(key_frames() == [0, 30, 59], "Move key to with an empty field moves nothing (%s)" % key_frames())
        goto(0)
        check(js("return document.getElementById('message').className") != "error", "an old error clears on success")
        set_id("fps", 30)
        set_id("frames", 50)
        driver.find_element(By.ID, "setLength").click()
        wait("studio.state.frames === 50", "50 frames")
        goto(49)
        driver.find_element(By.ID, "deleteKey").click()
        wait("studio.state.keyFrames.join() === '0,30'", "the key at 59, past the last frame 49, to go")
        print("ok: a key past the last frame is deleted from the last frame")
        per_px = js("""const r = document.querySelector('input[type=range][data-fine]') ||
                       [...document.querySelectorAll('#controls input[type=range]')][0];
                       return (Number(r.max) - Number(r.min)) / r.getBoundingClientRect().width;""")
        check(per_px <= 0.002, "a mu slider moves %.4f a pixel (at most 0.002)" % per_px)

        # ---- confirm before overwriting; the unsaved-changes prompt ----
        # Every text the message line shows, recorded as it is set: a later message (a state's
        # warning, a render's) may replace the refusal before a poll sees it on a loaded machine.
        js("""window.__messages = []; new MutationObserver(() => window.__messages.push(
              document.getElementById('message').textContent)).observe(document.getElementById('message'),
              {childList: true, characterData: true, subtree: true});""")
        set_id("saveName", "other.yaml")
        driver.find_element(By.ID, "save").click()
        alert = None
        end = time.time() + 10
        while time.time() < end and alert is None:
            try:
                alert = driver.switch_to.alert
                alert_text = alert.text
            except NoAlertPresentException:
                alert = None
                time.sleep(0.05)
        check(alert is not None and "other.yaml" in alert_text, "saving over another file asks first")
        alert.dismiss()
        wait("window.__messages.includes('not saved')", "the refusal")
        check(open(os.path.join(folder, "other.yaml")).read() == "# someone else's file\n", "declined: the other file is untouched")
        check(js("return document.body.dataset.dirty") == "1", "the page knows its edits are unsaved")
        # "Render video" saves first: over another file it asks too.
        set_id("videoName", "v.mp4")
        driver.find_element(By.ID, "video").click()
        alert = None
        end = time.time() + 10
        while time.time() < end and alert is None:
            try:
                alert = driver.switch_to.alert
                alert_text = alert.text
            except NoAlertPresentException:
                alert = None
                time.sleep(0.05)
        check(alert is not None and "other.yaml" in alert_text, "Render video saving over another file asks first")
        alert.dismiss()
        wait("window.__messages.includes('not saved, no video')", "the refusal")
        check(open(os.path.join(folder, "other.yaml")).read() == "# someone else's file\n" and
              not os.path.exists(os.path.join(folder, "v.mp4")), "declined: no save, no video")

        # ChromeDriver accepts a beforeunload prompt by itself on navigation, so the page's handler
        # is asked directly: it cancels the unload (the browser then asks) while edits are unsaved.
        leave = "const e = new Event('beforeunload', {cancelable: true}); window.dispatchEvent(e); return e.defaultPrevented"
        check(js(leave), "leaving with unsaved changes asks first (the beforeunload handler cancels)")
        set_id("saveName", "keyed.yaml")
        driver.find_element(By.ID, "save").click()
        wait("document.body.dataset.dirty === '0'", "the save")
        check(not js(leave), "once saved, leaving does not ask")

        # ---- reload and a second tab draw; bad and stale counters are refused, not poisonous ----
        for i in range(6):
            drag(8 if i % 2 else -8, 4)
        gen_before = js("return studio.gen")
        driver.refresh()
        t0 = time.time()
        ready("the reloaded page's first frame")
        _, _, again = canvas_rgb()
        check(gen_before > 6 and lit(again) > 100,
              "a reload draws at once (%.1f s, after %d requests of the old page)" % (time.time() - t0, gen_before))
        check(http(base + "/api/render?%s&client=zz&gen=-1&quality=draft&frame=0" % t, "POST", b"")[0] == 400,
              "gen=-1 is refused (400)")
        check(http(base + "/api/render?%s&client=zz&gen=5&quality=draft&frame=0" % t, "POST", b"")[0] == 200 and
              http(base + "/api/render?%s&client=zz&gen=3&quality=draft&frame=0" % t, "POST", b"")[0] == 400,
              "a stale counter is refused (400)")
        first_tab = driver.current_window_handle
        driver.switch_to.new_window("tab")
        driver.get(url)
        t0 = time.time()
        ready("the second tab's first frame")
        _, _, tab2 = canvas_rgb()
        check(lit(tab2) > 100, "a second tab draws at once (%.1f s)" % (time.time() - t0))
        drag(20, 0)
        driver.close()
        driver.switch_to.window(first_tab)
        before = js("return studio.gen")
        drag(-20, 0)
        check(js("return studio.drawnFull") > before, "the first tab still draws after the second one did")

        # ---- a timeline with a soundtrack, formula and audio tracks opens, is keyed, saves them ----
        for name in ("music.yaml", "music.flac"):
            shutil.copy(os.path.join(source, "timelines", name), folder)
        set_id("openName", "music.yaml")
        driver.find_element(By.ID, "open").click()
        wait("studio.state.file === 'music.yaml' && !studio.pumping", "music.yaml to open")
        settled()
        check(js("return document.getElementById('message').className") != "error" and
              js("return studio.state.tracks.filter((t) => t.driven).length") == 6,
              "a timeline with a soundtrack and formula and audio tracks opens (its 6 driven tracks listed)")
        goto(60)
        js("document.getElementById('keyingSet').value = 'camera'")
        driver.find_element(By.ID, "addKey").click()
        wait("studio.state.keyFrames.includes(60)", "the key at 60")
        check("camera.fov" in js("return document.getElementById('message').textContent"),
              "the key skips the audio-driven fov and says so")
        set_id("saveName", "music-keyed.yaml")
        driver.find_element(By.ID, "save").click()
        wait("document.body.dataset.saved === 'music-keyed.yaml'", "the save")
        saved = open(os.path.join(folder, "music-keyed.yaml")).read()
        original = open(os.path.join(folder, "music.yaml")).read()
        kept = [line for line in original.splitlines(True) if "expr:" in line or "audio" in line or "add:" in line]
        check(len(kept) >= 6 and all(line in saved for line in kept),
              "the save keeps the soundtrack and the formula and audio tracks as written (%d lines)" % len(kept))

        shot = os.environ.get("J4D_STUDIO_SCREENSHOT")
        if shot:
            # A timeline worth looking at, opened from the page, keyed and scrubbed.
            with open(os.path.join(folder, "flight.yaml"), "w") as f:
                f.write(SHOT_TIMELINE)
            set_id("openName", "flight.yaml")
            driver.find_element(By.ID, "open").click()
            wait("studio.state.file === 'flight.yaml'", "the screenshot's timeline")
            goto(20)
            drag(30, 10)
            js("message('')")
            driver.save_screenshot(shot)
            print("screenshot:", shot)
        print("PASS")
        return 0
    except Failure as e:
        print("FAIL:", e)
        return 1
    finally:
        harness.shut_down(driver, server, work)


if __name__ == "__main__":
    sys.exit(main())
