#!/usr/bin/env bash
# Soak test: mixed load on a release Eyrie for SOAK_SECONDS (default 300) on loopback: plans,
# jobs followed over Server-Sent Events, collision batches, arm registrations, FK/IK and
# /metrics scrapes, with /healthz probed every 50 ms and the server's RSS read from /proc every
# second. Fails on any 5xx answer, on a /healthz p99 above SOAK_HEALTHZ_P99_MS (default 50 ms),
# or when the RSS after warm-up grows by more than SOAK_RSS_GROWTH_MB (default 32 MiB): the mean
# of the last 10 s against the mean of the 10 s after warm-up (the first 20 % of the run, at
# most 60 s).
#
#   bash tests/soak.sh                      # builds target/release/eyrie if missing
#   SOAK_SECONDS=60 EYRIE_BIN=target/release/eyrie bash tests/soak.sh
#
# The server is started here and stopped by its PID. Needs curl and python3 (standard library).
set -euo pipefail
cd "$(dirname "$0")/.."

SOAK_SECONDS=${SOAK_SECONDS:-300}
BIN=${EYRIE_BIN:-target/release/eyrie}
WORK=$(mktemp -d)
SERVER_PID=""

cleanup() {
    if [[ -n "$SERVER_PID" ]]; then
        kill -TERM "$SERVER_PID" 2>/dev/null || true
        wait "$SERVER_PID" 2>/dev/null || true
    fi
    rm -rf "$WORK"
}
trap cleanup EXIT

for tool in curl python3; do
    command -v "$tool" >/dev/null || { echo "soak: $tool is required" >&2; exit 2; }
done
if [[ ! -x "$BIN" ]]; then
    echo "soak: building $BIN" >&2
    cargo build --release --bin eyrie >&2
fi

PORT=$(python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
BASE_URL="http://127.0.0.1:$PORT"
EYRIE_BIND="127.0.0.1:$PORT" RUST_LOG=warn "$BIN" serve >"$WORK/server.log" 2>&1 &
SERVER_PID=$!
for _ in $(seq 1 150); do
    curl -fsS "$BASE_URL/healthz" >/dev/null 2>&1 && break
    kill -0 "$SERVER_PID" 2>/dev/null || { cat "$WORK/server.log" >&2; exit 2; }
    sleep 0.2
done
echo "soak: $BASE_URL (pid $SERVER_PID) for $SOAK_SECONDS s"

status=0
SOAK_BASE="$BASE_URL" SOAK_PID="$SERVER_PID" SOAK_SECONDS="$SOAK_SECONDS" python3 - <<'PY' || status=$?
import http.client, json, os, random, statistics, sys, threading, time

BASE = os.environ["SOAK_BASE"]
PID = int(os.environ["SOAK_PID"])
SECONDS = float(os.environ["SOAK_SECONDS"])
P99_MS = float(os.environ.get("SOAK_HEALTHZ_P99_MS", "50"))
GROWTH_MB = float(os.environ.get("SOAK_RSS_GROWTH_MB", "32"))
HOST, PORT = BASE.replace("http://", "").split(":")
END = time.monotonic() + SECONDS
lock = threading.Lock()
counts = {}          # (route, status) -> n
failures = []        # 5xx and transport errors
healthz_ms = []      # (t, ms)
rss = []             # (t, kB)
started = time.monotonic()


def record(route, status):
    with lock:
        counts[(route, status)] = counts.get((route, status), 0) + 1
        if status >= 500 or status == 0:
            failures.append((round(time.monotonic() - started, 1), route, status))


def call(method, path, body=None, route=None, timeout=120):
    conn = http.client.HTTPConnection(HOST, int(PORT), timeout=timeout)
    try:
        data = None if body is None else json.dumps(body).encode()
        headers = {"Content-Type": "application/json"} if data is not None else {}
        conn.request(method, path, body=data, headers=headers)
        r = conn.getresponse()
        text = r.read()
        record(route or path, r.status)
        return r.status, text
    except Exception as e:  # a reset or a timeout counts as a failure
        record(route or path, 0)
        print(f"soak: {method} {path}: {e}", file=sys.stderr)
        return 0, b""
    finally:
        conn.close()


def loop(work, pause):
    rng = random.Random(hash(work.__name__))
    while time.monotonic() < END:
        work(rng)
        time.sleep(pause)


def plans(rng):
    scenario = rng.choice(["paper/one", "paper/two", "paper/three", "paper/four"])
    call("POST", "/v1/plan", {"scenario": scenario, "seed": rng.randrange(1000), "population": 20, "iterations": 60},
         "/v1/plan")
    if rng.random() < 0.3:
        call("POST", "/v1/plan", {"scenario": "arm/a1", "seed": rng.randrange(1000)}, "/v1/plan (arm)")


def jobs(rng):
    status, text = call("POST", "/v1/jobs", {"scenario": "paper/three", "seed": rng.randrange(1000),
                                             "population": 20, "iterations": 80}, "/v1/jobs")
    if status != 202:
        return
    job = json.loads(text)["id"]
    conn = http.client.HTTPConnection(HOST, int(PORT), timeout=60)
    try:
        conn.request("GET", f"/v1/jobs/{job}/events")
        r = conn.getresponse()
        record("/v1/jobs/{id}/events", r.status)
        while True:
            line = r.readline()
            if not line or line.startswith(b"event: succeeded") or line.startswith(b"event: failed") \
                    or line.startswith(b"event: cancelled"):
                break
    except Exception as e:
        record("/v1/jobs/{id}/events", 0)
        print(f"soak: events: {e}", file=sys.stderr)
    finally:
        conn.close()
    call("GET", f"/v1/jobs/{job}", route="/v1/jobs/{id}")
    call("GET", f"/v1/jobs/{job}/trajectory.csv", route="/v1/jobs/{id}/trajectory.csv")


def collisions(rng):
    q = [[rng.uniform(-1, 1) for _ in range(6)] for _ in range(500)]
    obstacles = [{"id": f"ball-{k}", "center": [rng.uniform(-600, 600), rng.uniform(-600, 600), rng.uniform(0, 900)],
                  "radius": 60.0} for k in range(20)]
    call("POST", "/v1/collision", {"obstacles": obstacles, "configurations": q}, "/v1/collision")


def registrations(rng):
    status, text = call("GET", "/v1/arms/default", route="/v1/arms/default")
    if status != 200:
        return
    arm = json.loads(text)
    arm["max_velocity"] = [v * rng.uniform(0.5, 1.0) for v in arm["max_velocity"]]
    name = f"soak-{rng.randrange(8)}"
    call("PUT", f"/v1/arms/{name}", arm, "/v1/arms/{name} PUT")
    call("GET", "/v1/arms", route="/v1/arms")
    call("GET", f"/v1/arms/{name}", route="/v1/arms/{name}")
    if rng.random() < 0.5:
        call("DELETE", f"/v1/arms/{name}", route="/v1/arms/{name} DELETE")


def kinematics(rng):
    q = [rng.uniform(-1, 1) for _ in range(6)]
    status, text = call("POST", "/v1/kinematics/fk", {"joints": q}, "/v1/kinematics/fk")
    if status == 200:
        pose = json.loads(text)["pose"]
        call("POST", "/v1/kinematics/ik", {"pose": {"position": pose["position"], "quaternion": pose["quaternion"]},
                                           "seed": q}, "/v1/kinematics/ik")


def scrapes(rng):
    call("GET", "/metrics")


def healthz():
    while time.monotonic() < END:
        t = time.monotonic()
        call("GET", "/healthz", timeout=10)
        healthz_ms.append((t - started, (time.monotonic() - t) * 1e3))
        time.sleep(0.05)


def sample_rss():
    while time.monotonic() < END:
        with open(f"/proc/{PID}/status") as f:
            for line in f:
                if line.startswith("VmRSS:"):
                    rss.append((time.monotonic() - started, int(line.split()[1])))
        time.sleep(1.0)


threads = [threading.Thread(target=healthz), threading.Thread(target=sample_rss)]
for work, pause in [(plans, 0.2), (plans, 0.3), (jobs, 0.2), (collisions, 0.3), (registrations, 0.2),
                    (kinematics, 0.05), (scrapes, 1.0)]:
    threads.append(threading.Thread(target=loop, args=(work, pause)))
for t in threads:
    t.start()
for t in threads:
    t.join()

warmup = min(60.0, 0.2 * SECONDS)
after = [kb for t, kb in rss if warmup <= t < warmup + 10]
last = [kb for t, kb in rss if t >= SECONDS - 10]
rss_warm, rss_end = statistics.mean(after) / 1024, statistics.mean(last) / 1024
rss_max = max(kb for _, kb in rss) / 1024
lat = sorted(ms for _, ms in healthz_ms)
p50, p99 = lat[len(lat) // 2], lat[min(len(lat) - 1, int(0.99 * len(lat)))]
total = sum(counts.values())
print(f"soak: {total} requests in {SECONDS:.0f} s; by route and status:")
for (route, status), n in sorted(counts.items()):
    print(f"  {route:32} {status:3}  {n}")
print(f"soak: /healthz p50 {p50:.1f} ms, p99 {p99:.1f} ms, max {lat[-1]:.1f} ms over {len(lat)} probes")
print(f"soak: RSS after warm-up ({warmup:.0f} s) {rss_warm:.1f} MiB, at the end {rss_end:.1f} MiB, "
      f"growth {rss_end - rss_warm:+.1f} MiB (bound {GROWTH_MB:.0f}), peak {rss_max:.1f} MiB")
bad = []
if failures:
    bad.append(f"{len(failures)} answers 5xx or failed, first: {failures[:5]}")
if p99 > P99_MS:
    bad.append(f"/healthz p99 {p99:.1f} ms > {P99_MS:.0f} ms")
if rss_end - rss_warm > GROWTH_MB:
    bad.append(f"RSS grew {rss_end - rss_warm:.1f} MiB after warm-up (bound {GROWTH_MB:.0f} MiB)")
for b in bad:
    print(f"soak: FAIL {b}")
print("soak: " + ("FAILED" if bad else "passed"))
sys.exit(1 if bad else 0)
PY
if ((status != 0)); then
    echo "soak: server log (last 20 lines):" >&2
    tail -20 "$WORK/server.log" >&2
fi
exit "$status"
