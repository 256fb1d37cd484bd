#!/usr/bin/env python3
"""HTTP-level checks of a running `aftc-supervisor dashboard` (tests/dds/test_dashboard_http.sh).

  dashboard_http.py live URL TOKEN BODY_LIMIT       stream, controls, 401/400/413 paths
  dashboard_http.py read-only URL                   no controls (403)
  dashboard_http.py replay URL CASE                 report and a case, zoom, unknown case
Prints one line per check; exits 1 on the first failure."""
import http.client
import json
import sys
import threading
import time
import urllib.parse


def fail(msg):
    print(f"FAIL: {msg}", file=sys.stderr)
    sys.exit(1)


def request(url, method="GET", path="/", body=None, token=None, headers=None):
    u = urllib.parse.urlparse(url)
    c = http.client.HTTPConnection(u.hostname, u.port, timeout=20)
    h = dict(headers or {})
    if token:
        h["Authorization"] = f"Bearer {token}"
    if body is not None and "Content-Type" not in h:
        h["Content-Type"] = "application/json"
    c.request(method, path, body=body, headers=h)
    r = c.getresponse()
    data = r.read()
    c.close()
    return r.status, data


def post(url, path, obj_or_text, token=None):
    body = obj_or_text if isinstance(obj_or_text, (str, bytes)) else json.dumps(obj_or_text)
    status, data = request(url, "POST", path, body, token)
    try:
        return status, json.loads(data)
    except ValueError:
        return status, {"raw": data.decode(errors="replace")}


def expect(cond, msg):
    if not cond:
        fail(msg)
    print(f"ok: {msg}")


def read_stream(url, token, seconds, window="10"):
    """Events of /api/stream for `seconds`: list of (event, data, arrival time)."""
    u = urllib.parse.urlparse(url)
    c = http.client.HTTPConnection(u.hostname, u.port, timeout=10)
    c.request("GET", f"/api/stream?window={window}&token={urllib.parse.quote(token or '')}")
    r = c.getresponse()
    if r.status != 200:
        fail(f"stream answered {r.status}: {r.read()[:200]}")
    if not r.getheader("Content-Type", "").startswith("text/event-stream"):
        fail(f"stream content type {r.getheader('Content-Type')}")
    events, event, end = [], None, time.monotonic() + seconds
    while time.monotonic() < end:
        line = r.fp.readline()
        if not line:
            break
        line = line.decode().rstrip("\n")
        if line.startswith("event: "):
            event = line[7:]
        elif line.startswith("data: "):
            events.append((event, json.loads(line[6:]), time.monotonic()))
    c.close()
    return events


def check_rows(events):
    rows = [row for e, d, _ in events if e == "buckets" for row in d["rows"]]
    expect(len(rows) > 0, f"the stream carries plot buckets ({len(rows)} rows)")
    times = [r[0] for r in rows]
    expect(all(b > a for a, b in zip(times, times[1:])), "bucket times rise")
    widths = {d["bucket_s"] for e, d, _ in events if e == "buckets"}
    for r in rows:
        if len(r) != 3 + 3 * 15:
            fail(f"row of {len(r)} entries")
        for c in range(15):
            lo, mean, hi = r[3 + 3 * c: 6 + 3 * c]
            if lo is not None and not lo <= mean + 1e-9 <= hi + 2e-9:
                fail(f"channel {c}: min {lo} mean {mean} max {hi} out of order")
    expect(True, f"every row holds min <= mean <= max of 15 channels (bucket widths {sorted(widths)})")
    return rows


def live(url, token, limit):
    status, _ = request(url, path="/")
    expect(status == 401, f"the page without the token: 401 (got {status})")
    status, _ = request(url, path="/api/stream?window=10&token=wrong-token-000000")
    expect(status == 401, f"the stream with a wrong token: 401 (got {status})")
    status, page = request(url, path="/", token=token)
    expect(status == 200 and b"/lib/dygraph.min.js" in page, "the page with the token")
    status, lib = request(url, path="/lib/dygraph.min.js", token=token)
    with open("/usr/share/javascript/dygraphs/dygraph.min.js", "rb") as f:
        expect(status == 200 and lib == f.read(), "the chart library is Debian's installed file")
    status, cfg = request(url, path=f"/api/config?token={token}")
    cfg = json.loads(cfg)
    expect(cfg["mode"] == "live" and not cfg["read_only"] and cfg["round_trip"], "config: live, controls on, round trip")

    # Two clients at once: both get the stream.
    results = {}
    threads = [threading.Thread(target=lambda k=k: results.__setitem__(k, read_stream(url, token, 3.0))) for k in (1, 2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for k in (1, 2):
        ev = results[k]
        buckets = [x for x in ev if x[0] == "buckets"]
        health = [x for x in ev if x[0] == "health"]
        expect(len(buckets) >= 10, f"client {k}: {len(buckets)} bucket events in 3 s (push rate 25/s)")
        expect(len(health) >= 4, f"client {k}: {len(health)} health events in 3 s (4/s)")
        comps = health[-1][1]["components"]
        expect(all(comps.get(n, {}).get("alive") for n in ("plant", "observer", "controller")), f"client {k}: all three alive")
        rows = check_rows(ev)
        span = rows[-1][0] - rows[0][0]
        expect(span > 1.0, f"client {k}: the plots advance ({span:.2f} s of simulated time in 3 s)")
        # The loop's round trip (plant's sample stamp -> command at the plant): a positive
        # duration in most buckets, well under a second on loopback.
        c = 3 + 3 * cfg["channels"].index("round_trip_us")
        trips = [(r[c], r[c + 2]) for r in rows if r[c] is not None]
        expect(len(trips) > len(rows) / 2 and all(0 < lo <= hi < 1e6 for lo, hi in trips),
               f"client {k}: round trip in {len(trips)} of {len(rows)} buckets, "
               f"{min(lo for lo, _ in trips):.0f}..{max(hi for _, hi in trips):.0f} us")
        per_bucket = max(r[1] for r in rows)
        expect(per_bucket <= 11, f"client {k}: 10 ms buckets of at most 10-11 samples at 1 kHz (max {per_bucket})")
    ev60 = read_stream(url, token, 1.0, window="60")
    expect(any(e == "buckets" and d["bucket_s"] == 0.05 for e, d, _ in ev60), "the 60 s window streams 50 ms buckets")
    status, _ = request(url, path=f"/api/stream?window=30&token={token}")
    expect(status == 400, f"an unknown window: 400 (got {status})")

    # The controls: refusals with their reason.
    status, body = post(url, "/api/inject", {"kind": "offset", "value": 300})
    expect(status == 401, f"inject without the token: 401 (got {status})")
    status, body = post(url, "/api/inject", '{"kind": "offset", "value": ', token)
    expect(status == 400 and "malformed JSON" in body.get("error", ""), f"malformed JSON: 400 with the reason ({body})")
    status, body = post(url, "/api/inject", {"kind": "offset", "value": "abc"}, token)
    expect(status == 400 and "'value' must be a finite number" in body.get("error", ""), f"a value that is no number: 400 ({body})")
    status, body = post(url, "/api/inject", {"kind": "loss", "value": 1.5}, token)
    expect(status == 400 and "effectiveness" in body.get("error", ""), f"effectiveness 1.5: 400 with the CLI's reason ({body})")
    status, body = post(url, "/api/inject", {"kind": "offset", "actuator": "middle"}, token)
    expect(status == 400 and "actuator 'middle'" in body.get("error", ""), f"an unknown actuator: 400 ({body})")
    status, body = post(url, "/api/mode", {"controller": "III"}, token)
    expect(status == 400 and "controller 'III'" in body.get("error", ""), f"an unknown controller: 400 ({body})")
    big = json.dumps({"kind": "offset", "id": "x" * (limit + 10)})
    status, body = post(url, "/api/inject", big, token)
    expect(status == 413, f"a body over {limit} bytes: 413 (got {status}, {body})")

    # An accepted fault: acknowledged by the plant, and in the plotted truth.
    status, body = post(url, "/api/inject", {"actuator": "front", "kind": "offset", "value": 300, "id": "http-offset"}, token)
    expect(status == 200 and body.get("accepted") and "http-offset' accepted by the plant" in body.get("message", ""),
           f"inject offset 300 N front: acknowledged ({body})")
    ev = read_stream(url, token, 2.0)
    rows = [row for e, d, _ in ev if e == "buckets" for row in d["rows"]]
    f_front = [r[3 + 1] for r in rows if r[3 + 1] is not None]
    expect(f_front and abs(f_front[-1] - 300) < 1e-6, f"the plant's truth shows the front fault at 300 N ({f_front[-1:]})")
    status, body = post(url, "/api/mode", {"compensation": "off"}, token)
    expect(status == 200 and "compensation off" in body.get("message", ""), f"mode compensation off: confirmed ({body})")
    status, body = post(url, "/api/mode", {"compensation": "auto"}, token)
    expect(status == 200, f"mode compensation auto: confirmed ({body})")
    status, body = post(url, "/api/clear", {"actuator": "both", "id": "http-clear"}, token)
    expect(status == 200 and body.get("accepted"), f"clear: acknowledged ({body})")


def read_only(url):
    status, cfg = request(url, path="/api/config")
    expect(status == 200 and json.loads(cfg)["read_only"], "read-only: the config says so (the page hides the controls)")
    status, body = post(url, "/api/inject", {"kind": "offset", "value": 10})
    expect(status == 403 and "read-only" in body.get("error", ""), f"read-only: inject refused with 403 ({body})")
    status, body = post(url, "/api/mode", {"compensation": "off"})
    expect(status == 403, f"read-only: mode refused with 403 (got {status})")
    ev = read_stream(url, None, 1.5)
    expect(any(e == "buckets" for e, _, _ in ev), "read-only: the plots still stream")


def replay(url, case):
    status, cfg = request(url, path="/api/config")
    cfg = json.loads(cfg)
    expect(status == 200 and cfg["mode"] == "replay" and cfg["read_only"], "replay: config mode replay, no controls")
    expect(cfg["round_trip"] is False, "replay of an aftc-sim run: no round trip (it has no stamps)")
    status, rep = request(url, path="/api/report")
    rep = json.loads(rep)
    expect(status == 200 and any(c["name"] == case for c in rep["cases"]), f"replay: the report lists case {case}")
    status, whole = request(url, path=f"/api/case?name={case}&points=500")
    whole = json.loads(whole)
    expect(status == 200 and 400 <= len(whole["rows"]) <= 510, f"replay: the whole case in ~500 buckets ({len(whole['rows'])})")
    status, zoom = request(url, path=f"/api/case?name={case}&t0=1.0&t1=1.5&points=500")
    zoom = json.loads(zoom)
    expect(status == 200 and zoom["width_s"] < whole["width_s"] and zoom["rows"][0][0] >= 0.99,
           f"replay: a zoom gives finer buckets ({zoom['width_s']} s against {whole['width_s']} s)")
    status, body = request(url, path="/api/case?name=no-such-case")
    expect(status == 404 and b"no-such-case" in body, f"replay: an unknown case: 404 naming it (got {status})")
    status, body = request(url, path=f"/api/case?name={case}&t0=abc")
    expect(status == 400, f"replay: a bad t0: 400 (got {status})")
    status, body = post(url, "/api/inject", {"kind": "offset", "value": 10})
    expect(status == 404, f"replay: no controls (got {status})")


def secured(url):
    """A dashboard started with --security on a secured live system: it hears the secured
    components (health, plots) and its inject reaches the plant."""
    ev = []
    for _ in range(10):  # secure matching takes up to seconds
        ev = read_stream(url, None, 2.0)
        health = [d for e, d, _ in ev if e == "health"]
        comps = health[-1]["components"] if health else {}
        if all(comps.get(n, {}).get("alive") for n in ("plant", "observer", "controller")) and \
                any(e == "buckets" and d["rows"] for e, d, _ in ev):
            break
    else:
        fail(f"secured: the dashboard does not hear all three components: {sorted(comps)}")
    subjects = {n: comps[n]["security_subject"] for n in ("plant", "observer", "controller")}
    expect(all(s.startswith(f"CN={n},") for n, s in subjects.items()), f"secured: health of the secured components ({subjects})")
    expect(any(e == "buckets" and d["rows"] for e, d, _ in ev), "secured: the plots stream the plant's truth")
    status, body = post(url, "/api/inject", {"actuator": "rear", "kind": "offset", "value": 120})
    expect(status == 200 and "accepted by the plant" in body.get("message", ""), f"secured: an inject reaches the plant ({status} {body})")


if __name__ == "__main__":
    mode = sys.argv[1]
    if mode == "live":
        live(sys.argv[2], sys.argv[3], int(sys.argv[4]))
    elif mode == "read-only":
        read_only(sys.argv[2])
    elif mode == "replay":
        replay(sys.argv[2], sys.argv[3])
    elif mode == "secured":
        secured(sys.argv[2])
    else:
        fail(f"unknown mode {mode}")
