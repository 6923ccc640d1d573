#!/usr/bin/env python3
"""The studio's latency, two builds side by side: each build's page in its own headless Chromium,
the same drag in one and then the other, so that both see the machine's load alike (on this
shared machine, figures from runs minutes apart differ more than the builds do).

Usage: studio_latency_ab.py A_JULIA4D B_JULIA4D [DRAGS]

Prints, for each build, the median over DRAGS drags (12; two more warm up first) of
performance.now() from the drag event to the draft, the one-sample and the antialiased image
drawn, at 640x360 (studio_browser.py's timeline), with the server's render time and the page's
stages, and the load average while it ran. A measurement, not a test (it asserts nothing).
"""
import os, shutil, statistics, subprocess, sys, tempfile, time
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import studio_browser as sb
if len(sys.argv) < 3:
    print(__doc__)
    sys.exit(2)
binaries = sb.browser_binaries()
if binaries is None:
    sys.exit(77)
from selenium.webdriver.common.action_chains import ActionChains
from selenium.webdriver.common.by import By
exes = {"A": os.path.abspath(sys.argv[1]), "B": os.path.abspath(sys.argv[2])}
n = int(sys.argv[3]) if len(sys.argv) > 3 else 12
work = tempfile.mkdtemp(prefix="j4d-abdrag-")
sides = {}
for who, exe in exes.items():
    folder = os.path.join(work, who); os.makedirs(folder)
    open(os.path.join(folder, "orbit.yaml"), "w").write(sb.TIMELINE)
    srv = subprocess.Popen([exe, "studio", "orbit.yaml", "--port", "0"], cwd=folder, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
    url = srv.stdout.readline().strip()
    d = sb.start_chrome(binaries, (1400, 900))
    d.get(url)
    sides[who] = (srv, d)
def wait(d, js, timeout=60):
    end = time.time() + timeout
    while time.time() < end:
        if d.execute_script("return !!(" + js + ")"): return
        time.sleep(0.02)
    raise RuntimeError("timeout " + js)
try:
    for who, (srv, d) in sides.items():
        wait(d, "document.body.dataset.ready === '1' && studio.drawnFull > 0")
        d.execute_script("studio.latency = {draft: [], first: [], full: []}; studio.stages = {draft: [], first: [], full: []}; studio.serverMs = {draft: [], first: [], full: []};")
    loads = []
    for i in range(n + 2):
        for who, (srv, d) in (list(sides.items()) if i % 2 else list(sides.items())[::-1]):  # each goes first half the time
            canvas = d.find_element(By.ID, "canvas")
            before = d.execute_script("return studio.gen")
            dx, dy = (6 if i % 2 else -6), (3 if i % 3 else -3)
            ActionChains(d, duration=0).move_to_element(canvas).click_and_hold().move_by_offset(dx, dy).release().perform()
            wait(d, "studio.gen > %d && studio.drawnFull === studio.gen && !studio.pumping" % before)
            if i == 1:  # the first two drags warm up
                d.execute_script("studio.latency = {draft: [], first: [], full: []}; studio.stages = {draft: [], first: [], full: []}; studio.serverMs = {draft: [], first: [], full: []};")
        loads.append(os.getloadavg()[0])
    for who, (srv, d) in sides.items():
        lat = d.execute_script("return studio.latency"); st = d.execute_script("return studio.stages"); sm = d.execute_script("return studio.serverMs")
        med = lambda a: statistics.median(a) if a else float("nan")
        print("%s " % who + ", ".join("%s %.1f ms (server %.1f; to request %.1f, http %.1f, draw %.1f)" % (q, med(lat[q]), med(sm[q]),
              med([x["toRequest"] for x in st[q]]), med([x["http"] for x in st[q]]), med([x["draw"] for x in st[q]])) for q in ("draft", "first", "full")) + " [%d drags]" % len(lat["draft"]))
    print("load during: min %.2f median %.2f max %.2f; now %s" % (min(loads), statistics.median(loads), max(loads), os.getloadavg()))
finally:
    for who, (srv, d) in sides.items():
        try: d.quit()
        except Exception: pass
        srv.kill(); srv.wait()
    shutil.rmtree(work, ignore_errors=True)
