#!/usr/bin/env python3
"""The studio's server time per render request, two builds side by side, without a browser: each
build's `julia4d studio` in turn answers N requests of one kept-alive client (the page's
`POST /api/render?quality=steps&format=rgba`, its body every key of the timeline's frame 0), the
builds alternating over ROUNDS rounds so that both see the machine's load alike.

Usage: studio_requests.py A_JULIA4D [B_JULIA4D] [ROUNDS] [N]

Prints per round and build the medians of the server's own figures (the first step's renderMs, the
antialiased frame's renderMs, which counts the whole render but not the hand-over, and each
step's encodeMs), the client's wall time from request to last byte, and what the server process
spent a request (/proc: minor page faults and CPU time, user + system), at 640x360 on
studio_browser.py's timeline (the default scene). A measurement, not a test (it asserts nothing).
"""
import http.client, json, os, select, shutil, statistics, subprocess, sys, tempfile, time, urllib.parse

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import studio_browser as sb


def proc_stat(pid):
    f = open("/proc/%d/stat" % pid).read().rsplit(")", 1)[1].split()
    return int(f[7]), (int(f[11]) + int(f[12])) * 1000.0 / os.sysconf("SC_CLK_TCK")


def value_text(v):  # as the page writes a value (studio.js valueText)
    return "[" + ", ".join(str(x) for x in v) + "]" if isinstance(v, list) else str(v)


def measure(exe, folder, n):
    err = tempfile.TemporaryFile(mode="w+")
    srv = subprocess.Popen([exe, "studio", "orbit.yaml", "--port", "0"], cwd=folder, stdout=subprocess.PIPE,
                           stderr=err, text=True)
    try:
        # The server's first line is its page's address; a server that dies or says nothing in
        # 30 s is reported with what it wrote, never waited on for ever.
        line = srv.stdout.readline() if select.select([srv.stdout], [], [], 30)[0] else ""
        token = urllib.parse.parse_qs(urllib.parse.urlparse(line.strip()).query).get("token")
        if not token:
            err.seek(0)
            raise RuntimeError("%s studio gave no address: %s" % (exe, err.read().strip()[-500:] or "(no output)"))
        url = urllib.parse.urlparse(line.strip())
        token = token[0]
        c = http.client.HTTPConnection(url.hostname, url.port, timeout=120)
        head = {"X-Studio-Token": token, "Host": "127.0.0.1:%d" % url.port, "Content-Type": "text/plain"}
        c.request("GET", "/api/scene?frame=0", headers=head)
        values = json.loads(c.getresponse().read())["values"]
        body = "".join("%s=%s\n" % (k, value_text(v)) for k, v in values.items())
        rows = {"first": [], "full": [], "encode": [], "wall": []}
        for gen in range(1, n + 3):  # two requests warm up
            if gen == 3:
                before = proc_stat(srv.pid)
            t = time.perf_counter()
            c.request("POST", "/api/render?client=m&gen=%d&quality=steps&format=rgba" % gen, body=body, headers=head)
            r = c.getresponse()
            data = r.read()
            wall = (time.perf_counter() - t) * 1000
            if r.status != 200:
                raise RuntimeError("%d: %s" % (r.status, data[:200]))
            parts, i = [], 0
            while i < len(data):
                j = data.index(b"\n", i)
                parts.append(json.loads(data[i:j]))
                i = j + 1 + parts[-1]["bytes"]
            if gen > 2:
                rows["first"].append(parts[0]["renderMs"])
                rows["full"].append(parts[1]["renderMs"])
                rows["encode"] += [parts[0]["encodeMs"], parts[1]["encodeMs"]]
                rows["wall"].append(wall)
        after = proc_stat(srv.pid)
    finally:
        srv.kill()
        srv.wait()
    m = {k: statistics.median(v) for k, v in rows.items()}
    return m, (after[0] - before[0]) / n, (after[1] - before[1]) / n


def main():
    if len(sys.argv) < 2:
        print(__doc__)
        sys.exit(2)
    exes = [os.path.abspath(a) for a in sys.argv[1:3] if not a.isdigit()]
    nums = [int(a) for a in sys.argv[2:] if a.isdigit()]
    rounds, n = (nums + [3, 30][len(nums):])[:2]  # defaults: 3 rounds of 30 requests
    work = tempfile.mkdtemp(prefix="j4d-requests-")
    try:
        open(os.path.join(work, "orbit.yaml"), "w").write(sb.TIMELINE)
        for r in range(rounds):
            for exe in exes if r % 2 == 0 else exes[::-1]:  # each goes first half the time
                m, faults, cpu = measure(exe, work, n)
                print("%-40s first %.2f ms, antialiased %.2f ms, encode %.2f ms a step, wall %.2f ms; "
                      "process: %.0f minor faults, %.1f ms CPU a request; load %.2f"
                      % (exe[-40:], m["first"], m["full"], m["encode"], m["wall"], faults, cpu, os.getloadavg()[0]))
    finally:
        shutil.rmtree(work, ignore_errors=True)


main()
