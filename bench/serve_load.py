#!/usr/bin/env python3
"""`handsplatter serve` under load, on loopback: N clients browsing the patients' pages (the list,
a patient's page with its trend plot and change table, a visit's page, its progress JSON) while
measurements run in the background, for a fixed time, then a latency summary of the pages that do
not measure. Bounded: it starts its own server on a fresh data folder and stops it at the end.

    bench/serve_load.py BIN CAPTURE_IMAGES [--clients 50] [--seconds 60] [--measurements 2]
                        [--think 0] [--json OUT.json]

First two visits of patient 1 are measured for real (so the patient page has a trend and a
change table), then --measurements more are uploaded and the clients start. --think: each
client's pause between pages, seconds (0: one request after another, the hardest case). Prints
p50, p90, p99 and max per page kind and overall, the count of requests, of failures (any status
but 200, or a socket error) and whether the measurements were running all the while.
"""
import argparse
import http.client
import json
import os
import random
import re
import signal
import subprocess
import sys
import tempfile
import threading
import time
import urllib.parse


def percentile(values, q):
    if not values:
        return None
    s = sorted(values)
    return s[min(len(s) - 1, int(round(q / 100 * (len(s) - 1))))]


class Client:
    def __init__(self, port, cookie=None):
        self.port, self.cookie = port, cookie
        self.conn = None

    def request(self, method, path, body=None, headers=None):
        headers = dict(headers or {})
        if self.cookie:
            headers["Cookie"] = self.cookie
        for attempt in range(2):  # the server closes a keep-alive connection after a few requests
            if self.conn is None:
                self.conn = http.client.HTTPConnection("127.0.0.1", self.port, timeout=30)
            try:
                self.conn.request(method, path, body=body, headers=headers)
                r = self.conn.getresponse()
                data = r.read()
                if r.getheader("Connection", "").lower() == "close":
                    self.conn.close()
                    self.conn = None
                return r, data
            except (http.client.RemoteDisconnected, BrokenPipeError, ConnectionResetError):
                self.conn.close()
                self.conn = None
                if attempt == 1:
                    raise


def multipart(fields, files):
    boundary = "hsload" + str(random.getrandbits(64))
    out = []
    for k, v in fields.items():
        out.append(f'--{boundary}\r\nContent-Disposition: form-data; name="{k}"\r\n\r\n{v}\r\n'.encode())
    for name, path in files:
        with open(path, "rb") as f:
            data = f.read()
        out.append(f'--{boundary}\r\nContent-Disposition: form-data; name="{name}"; filename="{os.path.basename(path)}"\r\n'
                   f"Content-Type: application/octet-stream\r\n\r\n".encode() + data + b"\r\n")
    out.append(f"--{boundary}--\r\n".encode())
    return b"".join(out), f"multipart/form-data; boundary={boundary}"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("bin")
    ap.add_argument("images")
    ap.add_argument("--clients", type=int, default=50)
    ap.add_argument("--seconds", type=float, default=60)
    ap.add_argument("--measurements", type=int, default=2)
    ap.add_argument("--think", type=float, default=0)
    ap.add_argument("--json")
    ap.add_argument("--threads", type=int, help="the server's HTTP threads (serve --http-threads)")
    a = ap.parse_args()

    work = tempfile.mkdtemp(prefix="hs_serve_load.")
    data = os.path.join(work, "data")
    password = "load test password"
    subprocess.run([a.bin, "serve", "--data", data, "--add-user", "admin"], input=password + "\n", text=True, check=True,
                   stderr=subprocess.DEVNULL)
    log = open(os.path.join(work, "server.log"), "w+")
    server = subprocess.Popen([a.bin, "serve", "--data", data, "--listen", "127.0.0.1:0", "--workers", str(a.measurements)]
                              + (["--http-threads", str(a.threads)] if a.threads else []),
                              stdout=log, stderr=subprocess.STDOUT)
    port = None
    for _ in range(100):
        log.seek(0)
        m = re.search(r"listening on http://127.0.0.1:(\d+)/", log.read())
        if m:
            port = int(m.group(1))
            break
        time.sleep(0.1)
    if port is None:
        sys.exit("serve_load.py: the server did not start")
    try:
        anon = Client(port)
        r, _ = anon.request("POST", "/login", urllib.parse.urlencode({"user": "admin", "password": password}),
                            {"Content-Type": "application/x-www-form-urlencoded"})
        cookie = r.getheader("Set-Cookie").split(";")[0]
        admin = Client(port, cookie)
        _, page = admin.request("GET", "/")
        csrf = re.search(rb'name="csrf" value="([0-9a-f]{64})"', page).group(1).decode()
        form = {"Content-Type": "application/x-www-form-urlencoded"}
        for i in range(1, 21):
            admin.request("POST", "/patients", urllib.parse.urlencode({"csrf": csrf, "clinic_id": f"P-{i:03d}", "name": f"Patient {i}"}), form)
        photos = [("photos", os.path.join(a.images, f)) for f in sorted(os.listdir(a.images)) if f.endswith((".png", ".jpg"))]

        def upload(date):
            body, kind = multipart({"csrf": csrf, "date": date, "side": "left", "pose": "rest", "note": "load"}, photos)
            r, _ = admin.request("POST", "/patients/1/visits", body, {"Content-Type": kind})
            return int(r.getheader("Location").rsplit("/", 1)[1])

        def status(visit):
            return json.loads(admin.request("GET", f"/visits/{visit}/status")[1])["status"]

        seeded = [upload("2026-10-01"), upload("2026-11-01")]
        while any(status(v) not in ("done", "failed") for v in seeded):
            time.sleep(1)
        # Enough visits queued that --measurements of them run the whole time.
        background = [upload(f"2026-12-{d:02d}") for d in range(1, 6 * a.measurements + 1)]
        while sum(status(v) == "running" for v in background) < a.measurements:
            time.sleep(0.2)

        pages = [("patients", "/"), ("patient", "/patients/1"), ("patient", "/patients/7"), ("visit", f"/visits/{seeded[0]}"),
                 ("status", f"/visits/{background[0]}/status")]
        latencies = {}
        failures = []
        lock = threading.Lock()
        stop_at = time.monotonic() + a.seconds

        def browse(seed):
            rng = random.Random(seed)
            c = Client(port, cookie)
            while time.monotonic() < stop_at:
                kind, path = rng.choice(pages)
                t0 = time.perf_counter()
                try:
                    r, _ = c.request("GET", path)
                    ok = r.status == 200
                except Exception as e:  # a refused or dropped connection is a failure
                    ok, r = False, e
                dt = (time.perf_counter() - t0) * 1000
                with lock:
                    latencies.setdefault(kind, []).append(dt)
                    if not ok:
                        failures.append(f"{path}: {getattr(r, 'status', r)}")
                if a.think:
                    time.sleep(rng.uniform(0, 2 * a.think))

        threads = [threading.Thread(target=browse, args=(i,)) for i in range(a.clients)]
        for t in threads:
            t.start()
        for t in threads:
            t.join()
        still = [status(v) for v in background]
        summary = {"clients": a.clients, "seconds": a.seconds, "think_s": a.think, "measurements": a.measurements,
                   "measurements_running_at_end": sum(s == "running" for s in still),
                   "measurements_finished_meanwhile": sum(s == "done" for s in still),
                   "requests": sum(len(v) for v in latencies.values()), "failures": len(failures),
                   "failure_examples": failures[:5], "ms": {}}
        everything = [x for v in latencies.values() for x in v]
        for kind, values in sorted(latencies.items()) + [("all", everything)]:
            summary["ms"][kind] = {"n": len(values), "p50": round(percentile(values, 50), 1),
                                   "p90": round(percentile(values, 90), 1), "p99": round(percentile(values, 99), 1),
                                   "max": round(max(values), 1)}
        print(json.dumps(summary, indent=1))
        if a.json:
            with open(a.json, "w") as f:
                json.dump(summary, f, indent=1)
    finally:
        server.send_signal(signal.SIGTERM)
        server.wait(timeout=60)
        subprocess.run(["rm", "-rf", work])


if __name__ == "__main__":
    main()
