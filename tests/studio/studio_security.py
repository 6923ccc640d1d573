#!/usr/bin/env python3
"""julia4d studio as an attacker would try it: a local process on the same machine, or a web page
in the user's browser (its requests carry its own Origin, Sec-Fetch-Site and a rebound Host).

Usage: studio_security.py JULIA4D_BINARY

Each case is run against a real `julia4d studio` over real sockets (raw bytes, so malformed and
hostile requests are sent as written); every case is reported, and the run fails if any does:
  - a foreign Host (DNS rebinding) gets 421 even with the token;
  - a foreign Origin or a cross-site Sec-Fetch-Site on a write gets 403, and nothing is written;
  - the first load moves the token into an HttpOnly SameSite=Strict cookie the page then uses;
  - dotfiles, dot-folders and kinds the page never shows are not served;
  - a timeline's quoted `"scene":` to an outside file or an outside FIFO, and `audio:` outside,
    are refused on the parsed value with one message that does not tell whether the file exists;
    a FIFO inside the folder is refused at once, not waited on;
  - 16 slow connections (a header line every 0.3 s) do not delay a real request past 1 s, nor do
    12 kept-alive connections whose workers linger on them for their next request;
  - 4 connections of 32 MB headers get 431 and the server does not grow by their size;
  - Content-Length: 10^12 gets 413 within 1 s; more than 32 connections from one address: 503;
  - a second video job waits in the queue while the first runs, and both can be cancelled;
  - the editing routes (undo, redo, keys, graph edits, formulas) refuse a foreign Origin, the
    editor's reads a cross-site fetch, and the timeline's own soundtrack is served to the page.
"""

import json
import os
import re
import signal
import socket
import subprocess
import sys
import tempfile
import threading
import time

TIMELINE = """fps: 10
frames: 4
fractal: {mu: [-0.2, 0.8, 0, 0], max_iterations: 6}
image: {width: 64, height: 36}
"""

# Long enough to be running while a second job is queued (cancelled long before the end).
SLOW_TIMELINE = """fps: 30
frames: 600
fractal: {mu: [-0.2, 0.8, 0, 0], max_iterations: 8}
image: {width: 160, height: 90}
tracks:
  camera.rotate.xw:
    - {frame: 0, value: 0}
    - {frame: 599, value: 360}
"""


class Server:
    def __init__(self, exe, folder):
        # stderr to a file (a sanitizer's report is read from it at the end, and never fills a pipe)
        self.err = os.path.join(os.path.dirname(folder), "server.err")
        with open(self.err, "w") as err:
            self.proc = subprocess.Popen([exe, "studio", "start.yaml", "--port", "0", "--threads", "2"], cwd=folder,
                                         stdout=subprocess.PIPE, stderr=err, text=True)
        url = self.proc.stdout.readline().strip()
        m = re.match(r"^http://127\.0\.0\.1:(\d+)/\?token=([0-9a-f]{32})$", url)
        if not m:
            raise RuntimeError("no URL from the studio: %r %s" % (url, open(self.err).read()))
        self.port, self.token = int(m.group(1)), m.group(2)

    def connect(self):
        return socket.create_connection(("127.0.0.1", self.port), timeout=10)

    def raw(self, data, timeout=60):
        """Sends the bytes, returns (status, headers dict (lower-case names), body, seconds)."""
        t0 = time.monotonic()
        s = self.connect()
        s.settimeout(timeout)
        try:
            s.sendall(data)
            return read_response(s) + (time.monotonic() - t0,)
        finally:
            s.close()

    def request(self, method, target, headers=None, body=b"", host=None, token=True):
        if token:
            target += ("&" if "?" in target else "?") + "token=" + self.token
        h = {"Host": host or "127.0.0.1:%d" % self.port, "Connection": "close"}
        h.update(headers or {})
        if method == "POST" or body:
            h["Content-Length"] = str(len(body))
        head = "%s %s HTTP/1.1\r\n" % (method, target) + "".join("%s: %s\r\n" % kv for kv in h.items()) + "\r\n"
        return self.raw(head.encode() + body)

    def rss_kb(self):
        for line in open("/proc/%d/status" % self.proc.pid):
            if line.startswith("VmRSS:"):
                return int(line.split()[1])
        return 0

    def stop(self):
        """Stops the server as Ctrl-C does; returns what a sanitizer reported ("" if nothing)."""
        self.proc.send_signal(signal.SIGINT)
        try:
            self.proc.wait(timeout=60)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait()
            return "the server did not stop within 60 s of SIGINT"
        err = open(self.err, errors="replace").read()
        return err if "Sanitizer" in err or "runtime error:" in err else ""


def read_response(s):
    data = b""
    while b"\r\n\r\n" not in data:
        chunk = s.recv(65536)
        if not chunk:
            break
        data += chunk
    head, _, body = data.partition(b"\r\n\r\n")
    lines = head.decode("latin-1").split("\r\n")
    if not lines or not lines[0].startswith("HTTP/"):
        raise RuntimeError("no HTTP response (got %r)" % data[:80])
    status = int(lines[0].split()[1])
    headers = {}
    for line in lines[1:]:
        k, _, v = line.partition(":")
        headers.setdefault(k.strip().lower(), []).append(v.strip())
    n = int(headers.get("content-length", ["-1"])[0])
    while n >= 0 and len(body) < n:
        chunk = s.recv(65536)
        if not chunk:
            break
        body += chunk
    return status, headers, body


def case_foreign_host(srv, folder):
    for host in ["evil.example", "evil.example:%d" % srv.port, "127.0.0.1.evil.example", "localhost.evil:80"]:
        status, _, body, _ = srv.request("GET", "/api/state", host=host)
        assert status in (421, 403), "Host %s with the token: %d %r" % (host, status, body[:60])
    for host in ["127.0.0.1:%d" % srv.port, "localhost:%d" % srv.port, "[::1]:%d" % srv.port]:
        status, _, _, _ = srv.request("GET", "/api/state", host=host)
        assert status == 200, "Host %s: %d" % (host, status)


def case_foreign_origin(srv, folder):
    writes = [
        {"Origin": "http://evil.example"},
        {"Origin": "http://127.0.0.1:1"},  # another local server's page: same site, other origin
        {"Origin": "null"},
        {"Sec-Fetch-Site": "cross-site"},
        {"Sec-Fetch-Site": "same-site"},
    ]
    for i, h in enumerate(writes):
        name = "x%d.yaml" % i
        status, _, body, _ = srv.request("POST", "/api/save?path=" + name, headers=h)
        assert status == 403, "save with %s: %d %r" % (h, status, body[:80])
        assert not os.path.exists(os.path.join(folder, name)), "save with %s wrote the file" % h
    own = {"Origin": "http://127.0.0.1:%d" % srv.port, "Sec-Fetch-Site": "same-origin"}
    status, _, body, _ = srv.request("POST", "/api/save?path=own.yaml", headers=own)
    assert status == 200 and os.path.exists(os.path.join(folder, "own.yaml")), "the page's own save: %d %r" % (
        status, body[:80])
    status, _, _, _ = srv.request("GET", "/api/state", headers={"Sec-Fetch-Site": "cross-site"})
    assert status == 403, "a cross-site read of the API: %d" % status


def case_cookie(srv, folder):
    status, headers, body, _ = srv.request("GET", "/")
    assert status == 200, "the page: %d" % status
    cookies = headers.get("set-cookie", [])
    assert cookies, "the first load sets no cookie"
    c = cookies[0]
    assert "HttpOnly" in c and "SameSite=Strict" in c and srv.token in c, "the cookie: %s" % c
    assert srv.token.encode() not in body, "the page's HTML holds the token"
    pair = c.split(";")[0]
    status, _, _, _ = srv.request("GET", "/api/state", headers={"Cookie": pair}, token=False)
    assert status == 200, "the API with the cookie alone: %d" % status
    wrong = pair[:-1] + ("1" if pair[-1] == "0" else "0")  # the token with its last digit changed
    status, _, _, _ = srv.request("GET", "/api/state", headers={"Cookie": wrong}, token=False)
    assert status == 403, "a wrong cookie: %d" % status


def case_dotfiles(srv, folder):
    os.makedirs(os.path.join(folder, ".ssh"), exist_ok=True)
    open(os.path.join(folder, ".ssh", "id_rsa"), "w").write("PRIVATE KEY\n")
    os.makedirs(os.path.join(folder, ".hidden"), exist_ok=True)
    open(os.path.join(folder, ".hidden", "clip.mp4"), "w").write("x")
    open(os.path.join(folder, ".env.mp4"), "w").write("x")
    open(os.path.join(folder, "notes.txt"), "w").write("notes\n")
    os.symlink(".ssh/id_rsa", os.path.join(folder, "key.png"))
    open(os.path.join(folder, "still.png"), "wb").write(b"\x89PNG\r\n\x1a\n")
    for path in [".ssh/id_rsa", ".hidden/clip.mp4", ".env.mp4", "./.ssh/id_rsa", "notes.txt", "start.yaml",
                 "key.png"]:
        status, _, body, _ = srv.request("GET", "/files?path=" + path)
        assert status in (403, 404) and b"PRIVATE" not in body, "/files?path=%s: %d %r" % (path, status, body[:40])
    status, _, _, _ = srv.request("GET", "/files?path=still.png")
    assert status == 200, "a still inside the folder: %d" % status


def open_file(srv, name):
    status, _, body, dt = srv.request("POST", "/api/open?path=" + name)
    return status, body.decode("utf-8", "replace").strip(), dt


def case_quoted_scene(srv, folder):
    outside = os.path.dirname(folder)
    open(os.path.join(outside, "outside.yaml"), "w").write("camera: {fov: 33}\n")
    open(os.path.join(folder, "q1.yaml"), "w").write('"scene": ../outside.yaml\nfps: 10\nframes: 2\n')
    open(os.path.join(folder, "q2.yaml"), "w").write('"scene": ../missing.yaml\nfps: 10\nframes: 2\n')
    open(os.path.join(folder, "q3.yaml"), "w").write("{scene: '%s', fps: 10, frames: 2}\n" %
                                                     os.path.join(outside, "outside.yaml"))
    a, b, c = open_file(srv, "q1.yaml"), open_file(srv, "q2.yaml"), open_file(srv, "q3.yaml")
    assert a[0] == 403 and b[0] == 403 and c[0] == 403, "quoted scene: outside: %s / missing: %s / flow: %s" % (a, b, c)
    assert a[1].replace("q1", "q") == b[1].replace("q2", "q"), \
        "the messages tell an existing outside file from a missing one: %r vs %r" % (a[1], b[1])


def case_fifo_scene(srv, folder):
    outside = os.path.dirname(folder)
    os.mkfifo(os.path.join(outside, "fifo.yaml"))
    os.mkfifo(os.path.join(folder, "inner.yaml"))
    open(os.path.join(folder, "f1.yaml"), "w").write('"scene": ../fifo.yaml\nfps: 10\nframes: 2\n')
    open(os.path.join(folder, "f2.yaml"), "w").write('"scene": ../missing.yaml\nfps: 10\nframes: 2\n')
    open(os.path.join(folder, "f3.yaml"), "w").write("scene: inner.yaml\nfps: 10\nframes: 2\n")
    a, b, c = open_file(srv, "f1.yaml"), open_file(srv, "f2.yaml"), open_file(srv, "f3.yaml")
    assert a[0] == 403 and a[2] < 1, "an outside FIFO: %s" % (a,)
    assert a[1].replace("/f1.yaml:", "/f.yaml:") == b[1].replace("/f2.yaml:", "/f.yaml:"), "the FIFO is told apart: %r vs %r" % (a[1], b[1])
    assert c[0] in (400, 403) and c[2] < 1 and "pipe" in c[1], "a FIFO inside the folder: %s" % (c,)


def case_outside_audio(srv, folder):
    outside = os.path.dirname(folder)
    open(os.path.join(outside, "secret.txt"), "w").write("SECRET\n")
    open(os.path.join(folder, "a1.yaml"), "w").write("audio: ../secret.txt\nfps: 10\nframes: 2\n")
    open(os.path.join(folder, "a2.yaml"), "w").write("audio: ../nothing.txt\nfps: 10\nframes: 2\n")
    open(os.path.join(folder, "a3.yaml"), "w").write('"audio": "%s"\nfps: 10\nframes: 2\n' %
                                                     os.path.join(outside, "secret.txt"))
    a, b, c = open_file(srv, "a1.yaml"), open_file(srv, "a2.yaml"), open_file(srv, "a3.yaml")
    assert a[0] == 403 and b[0] == 403 and c[0] == 403, "audio outside: %s / %s / %s" % (a, b, c)
    assert a[1].replace("/a1.yaml:", "/a.yaml:") == b[1].replace("/a2.yaml:", "/a.yaml:"), "audio: %r vs %r" % (a[1], b[1])


def case_slow_clients(srv, folder):
    stop = threading.Event()
    socks = []
    for _ in range(16):
        s = srv.connect()
        s.sendall(b"GET /api/state HTTP/1.1\r\nHost: 127.0.0.1\r\n")
        socks.append(s)

    def trickle():
        i = 0
        while not stop.wait(0.3):
            for s in socks:
                try:
                    s.sendall(b"X-Slow-%d: 1\r\n" % i)
                except OSError:
                    pass
            i += 1

    t = threading.Thread(target=trickle)
    t.start()
    try:
        time.sleep(0.7)  # every slow client has begun and trickled
        worst = 0
        for _ in range(3):
            status, _, _, dt = srv.request("GET", "/api/state")
            assert status == 200, "a real request among slow clients: %d" % status
            worst = max(worst, dt)
        assert worst < 1.0, "a real request among 16 slow clients took %.2f s" % worst
        print("  a real request among 16 slow clients: %.0f ms at worst" % (worst * 1000))
    finally:
        stop.set()
        t.join()
        for s in socks:
            s.close()


def case_lingering_workers(srv, folder):
    # The worker that answered a kept-alive connection waits on it for its next request (2 s);
    # 12 such connections (more than the 8 workers) must not keep a new one waiting for a worker.
    socks = []
    try:
        worst = 0
        for _ in range(12):
            t0 = time.monotonic()
            s = srv.connect()
            s.sendall(("GET /api/state?token=%s HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n" % srv.token).encode())
            assert read_response(s)[0] == 200, "a kept-alive request"
            worst = max(worst, time.monotonic() - t0)
            socks.append(s)
        for _ in range(3):
            status, _, _, dt = srv.request("GET", "/api/state")
            assert status == 200, "a request beside 12 lingering connections: %d" % status
            worst = max(worst, dt)
        assert worst < 1.0, "a request beside 12 lingering connections took %.2f s" % worst
        # and a lingering connection still answers its own next request
        socks[-1].sendall(("GET /api/state?token=%s HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n" % srv.token).encode())
        assert read_response(socks[-1])[0] == 200, "the next request on a lingering connection"
        print("  a request beside 12 lingering connections: %.0f ms at worst" % (worst * 1000))
    finally:
        for s in socks:
            s.close()


def case_huge_headers(srv, folder):
    before = srv.rss_kb()
    line = b"X-Pad: " + b"a" * 8000 + b"\r\n"
    results = []

    def flood():
        s = srv.connect()
        s.settimeout(10)
        try:
            s.sendall(b"GET /api/state?token=" + srv.token.encode() + b" HTTP/1.1\r\nHost: 127.0.0.1\r\n")
            sent = 0
            try:
                while sent < 32 << 20:
                    s.sendall(line * 64)
                    sent += len(line) * 64
            except OSError:
                pass  # the server answered and stopped reading
            results.append(read_response(s)[0])
        except OSError as e:
            results.append(str(e))
        finally:
            s.close()

    threads = [threading.Thread(target=flood) for _ in range(4)]
    for t in threads:
        t.start()
    peak = before
    while any(t.is_alive() for t in threads):
        peak = max(peak, srv.rss_kb())
        time.sleep(0.01)
    for t in threads:
        t.join()
    assert results == [431] * 4, "32 MB of headers: %s" % results
    grew = (peak - before) / 1024
    assert grew < 16, "4 x 32 MB of headers grew the server by %.0f MB" % grew


def case_content_length(srv, folder):
    s = srv.connect()
    s.settimeout(5)
    t0 = time.monotonic()
    s.sendall(("POST /api/key?frame=0&interp=linear&token=%s HTTP/1.1\r\nHost: 127.0.0.1\r\n"
               "Content-Length: 1000000000000\r\n\r\n" % srv.token).encode())
    status = read_response(s)[0]
    dt = time.monotonic() - t0
    s.close()
    assert status == 413 and dt < 1.0, "Content-Length 10^12: %d after %.2f s" % (status, dt)


def case_connection_cap(srv, folder):
    socks = [srv.connect() for _ in range(40)]
    try:
        time.sleep(0.2)
        refused = 0
        for s in socks:
            s.settimeout(0.05)
            try:
                if s.recv(4096).startswith(b"HTTP/1.1 503"):
                    refused += 1
            except (socket.timeout, OSError):
                pass
        assert refused >= 8, "40 idle connections from one address: %d answered 503" % refused
    finally:
        for s in socks:
            s.close()
    time.sleep(0.2)
    status, _, _, _ = srv.request("GET", "/api/state")
    assert status == 200, "after the idle connections closed: %d" % status


def case_video_queue(srv, folder):
    open(os.path.join(folder, "slow.yaml"), "w").write(SLOW_TIMELINE)
    status, _, body, _ = srv.request("POST", "/api/open?path=slow.yaml")
    assert status == 200, "open slow.yaml: %d %r" % (status, body[:80])
    ids = []
    for name in ["one.mp4", "two.mp4"]:
        status, _, body, _ = srv.request("POST", "/api/video?save=slow.yaml&output=" + name)
        assert status == 200, "video %s: %d %r" % (name, status, body[:120])
        ids.append(json.loads(body)["job"])

    def jobs():
        return json.loads(srv.request("GET", "/api/jobs")[2])

    end = time.monotonic() + 90  # a first frame under the sanitizers
    while time.monotonic() < end and jobs()[-2].get("done", 0) < 1:
        time.sleep(0.05)
    js = jobs()[-2:]
    assert [j.get("state") for j in js] == ["running", "queued"], "two jobs: %s" % js
    assert js[0]["done"] >= 1 and js[1]["done"] == 0, "progress: %s" % js
    status, _, body, _ = srv.request("POST", "/api/video/cancel?job=%d" % ids[0])
    assert status == 200, "cancel the first: %d %r" % (status, body[:80])
    end = time.monotonic() + 90
    while time.monotonic() < end and jobs()[-1].get("state") != "running":
        time.sleep(0.05)
    js = jobs()[-2:]
    assert js[0]["state"] == "cancelled" and js[1]["state"] == "running", "after cancel: %s" % js
    assert os.path.getsize(os.path.join(folder, "one.mp4")) > 0, "the cancelled video was not closed"
    srv.request("POST", "/api/video/cancel?job=%d" % ids[1])
    end = time.monotonic() + 90
    while time.monotonic() < end and jobs()[-1].get("state") == "running":
        time.sleep(0.05)
    assert jobs()[-1]["state"] == "cancelled", "the second job: %s" % jobs()[-1]


def case_editor_endpoints(srv, folder):
    """The editing routes (undo and redo, keys, graph edits, formulas, track removal) are writes:
    a foreign Origin changes nothing; the editor's reads refuse a cross-site fetch; the timeline's
    own soundtrack stays reachable for the page."""
    import struct
    import wave
    with wave.open(os.path.join(folder, "song.wav"), "wb") as w:
        w.setnchannels(1)
        w.setsampwidth(2)
        w.setframerate(8000)
        w.writeframes(b"".join(struct.pack("<h", (i * 37) % 2000 - 1000) for i in range(8000)))
    open(os.path.join(folder, "song.yaml"), "w").write(
        "audio: song.wav\nfps: 10\nframes: 8\nimage: {width: 32, height: 18}\ntracks:\n"
        "  camera.fov:\n    - {frame: 0, value: 40}\n    - {frame: 7, value: 50}\n")
    own = {"Origin": "http://127.0.0.1:%d" % srv.port, "Sec-Fetch-Site": "same-origin"}
    status, _, body, _ = srv.request("POST", "/api/open?path=song.yaml", headers=own)
    assert status == 200, "the page opens a timeline with a soundtrack: %d %r" % (status, body[:80])

    def version():
        return json.loads(srv.request("GET", "/api/state")[2])["version"]

    status, _, body, _ = srv.request("POST", "/api/key?frame=3&interp=linear", headers=own, body=b"camera.fov=45\n")
    assert status == 200, "the page's own key: %d %r" % (status, body[:80])
    before = version()
    writes = [("/api/undo", b""), ("/api/redo", b""), ("/api/key?frame=5&interp=linear", b"camera.fov=30\n"),
              ("/api/key/edit?path=camera.fov&frame=0", b"value=10\n"), ("/api/formula?path=camera.fov&form=expr", b"30\n"),
              ("/api/track/delete?path=camera.fov", b"")]
    for target, body in writes:
        for h in [{"Origin": "http://evil.example"}, {"Sec-Fetch-Site": "cross-site"}]:
            status, _, answer, _ = srv.request("POST", target, headers=h, body=body)
            assert status == 403, "%s with %s: %d %r" % (target, h, status, answer[:80])
    assert version() == before, "a refused write changed the timeline"
    status, _, body, _ = srv.request("POST", "/api/formula?path=camera.fov&form=expr", headers=own, body=b"30\n")
    assert status == 200 and version() != before, "the page's own formula edit: %d %r" % (status, body[:80])
    status, _, _, _ = srv.request("POST", "/api/undo", headers=own)
    assert status == 200 and version() == before, "the page's own undo: %d" % status
    for target in ["/api/curves", "/api/registry", "/api/tracks", "/api/audio", "/api/audio/file"]:
        status, _, _, _ = srv.request("GET", target, headers={"Sec-Fetch-Site": "cross-site"})
        assert status == 403, "a cross-site read of %s: %d" % (target, status)
    status, headers, body, _ = srv.request("GET", "/api/audio/file", headers={"Sec-Fetch-Site": "same-origin"})
    assert status == 200 and body == open(os.path.join(folder, "song.wav"), "rb").read(), \
        "the page's own soundtrack: %d, %d bytes" % (status, len(body))


CASES = [case_foreign_host, case_foreign_origin, case_cookie, case_dotfiles, case_quoted_scene, case_fifo_scene,
         case_outside_audio, case_slow_clients, case_lingering_workers, case_huge_headers, case_content_length, case_connection_cap,
         case_video_queue, case_editor_endpoints]


def main():
    if len(sys.argv) != 2:
        print(__doc__)
        return 2
    exe = os.path.abspath(sys.argv[1])
    failed = []
    with tempfile.TemporaryDirectory(prefix="julia4d-studio-security-") as work:
        for case in CASES:
            folder = os.path.join(work, case.__name__, "project")
            os.makedirs(folder)
            open(os.path.join(folder, "start.yaml"), "w").write(TIMELINE)
            srv = Server(exe, folder)
            t0 = time.monotonic()
            try:
                case(srv, folder)
                print("ok: %s (%.2f s)" % (case.__name__, time.monotonic() - t0))
            except Exception as e:  # every case is reported, then the run fails
                print("FAILED: %s: %s: %s" % (case.__name__, type(e).__name__, e))
                failed.append(case.__name__)
            finally:
                report = srv.stop()
                if report:
                    print("FAILED: %s: the server reported:\n%s" % (case.__name__, report[-4000:]))
                    if case.__name__ not in failed:
                        failed.append(case.__name__)
    if failed:
        print("%d of %d cases failed: %s" % (len(failed), len(CASES), " ".join(failed)))
        return 1
    print("all %d cases passed" % len(CASES))
    return 0


if __name__ == "__main__":
    sys.exit(main())
