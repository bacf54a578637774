#!/usr/bin/env python3
"""Request-to-response times of `POST /v1/plan` on the MotionBenchMaker UR5 problems, against
the in-process `eyrie mbm` time of the same problems in the same run.

First runs `eyrie mbm --format json` on the folders (one thread, request to result without
HTTP). Then starts `eyrie serve` on a free loopback port with one planning worker and posts
every problem once per answer form (`--forms`, default `samples,waypoints,none`: the request's
`"trajectory"`), the forms interleaved problem by problem, all on one kept-open connection
(arm mode, the spheres URDF and its SRDF, seed 0, as `eyrie mbm` plans them). Per form it
prints the solved count, the median and p95 time (ms) from sending the request to having read
the whole response, the time added over the in-process time of the same problem (median, p95),
the server's own `elapsed_ms`, the request-to-response time less that `elapsed_ms` (paired
per request: what the HTTP path adds around the plan, however loaded the machine) and the
answer's body size. The request body is encoded before
the clock starts; the answer is parsed after it stops. Stops the server by its PID.

    scripts/mbm_http.py [--eyrie target/release/eyrie] [--limit N] [--forms F,...] [--registered] DIR...
"""

import argparse
import http.client
import json
import math
import pathlib
import re
import socket
import statistics
import subprocess
import sys
import time
import urllib.error
import urllib.request

import yaml

JOINTS = ["shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint", "wrist_1_joint", "wrist_2_joint",
          "wrist_3_joint"]


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def endpoints(request):
    """Start and goal (rad) in the chain's joint order."""
    state = request["start_state"]["joint_state"]
    by_name = dict(zip(state["name"], state["position"]))
    start = [float(by_name[j]) for j in JOINTS]
    goal_by_name = {c["joint_name"]: c["position"] for c in request["goal_constraints"][0]["joint_constraints"]}
    goal = [float(goal_by_name[j]) for j in JOINTS]
    return start, goal


def nearest_rank(values, q):
    """The nearest-rank quantile `q` of `values`, as `eyrie mbm` reports its p95."""
    ordered = sorted(values)
    return ordered[max(1, math.ceil(q * len(ordered))) - 1]


def in_process_ms(eyrie, dirs, limit):
    """`eyrie mbm`'s time (ms) per solved problem, by (family, index)."""
    command = [eyrie, "mbm", "--format", "json", *map(str, dirs)]
    if limit is not None:
        command += ["--limit", str(limit)]
    report = json.loads(subprocess.run(command, check=True, capture_output=True, text=True).stdout)
    return {(r["family"], r["index"]): r["ms"] for r in report["rows"] if r.get("solved")}


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("dirs", nargs="+", type=pathlib.Path)
    parser.add_argument("--eyrie", default="target/release/eyrie")
    parser.add_argument("--limit", type=int)
    parser.add_argument("--forms", default="samples,waypoints,none")
    parser.add_argument("--registered", action="store_true",
                        help="register the URDF once (PUT /v1/arms/mbm-ur5) and name it in each plan")
    args = parser.parse_args()
    forms = args.forms.split(",")
    bench = args.dirs[0].parent
    arm = {
        "urdf": (bench / "ur5_spherized.urdf").read_text(),
        "srdf": (bench / "ur5.srdf").read_text(),
        "group": "manipulator",
    }
    problems = []
    for folder in args.dirs:
        scenes = sorted(folder.glob("scene*.yaml"))[: args.limit]
        for scene_file in scenes:
            request_file = folder / scene_file.name.replace("scene", "request")
            start, goal = endpoints(yaml.safe_load(request_file.read_text()))
            scene = yaml.safe_load(scene_file.read_text())
            body = {"arm": "mbm-ur5" if args.registered else arm, "mode": "arm", "start": {"joints": start}, "goal": {"joints": goal},
                    "planning_scene": scene, "seed": 0, "deadline_ms": 10000}
            bodies = {}
            for form in forms:
                with_form = dict(body, trajectory=form) if form != "samples" else body
                bodies[form] = json.dumps(with_form).encode()
            index = int(re.search(r"(\d+)", scene_file.stem).group(1))
            problems.append(((folder.name, index), bodies))
    reference = in_process_ms(args.eyrie, args.dirs, args.limit)
    port = free_port()
    server = subprocess.Popen([args.eyrie, "serve", "--bind", f"127.0.0.1:{port}", "--workers", "1"],
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        base = f"http://127.0.0.1:{port}"
        for _ in range(200):
            try:
                urllib.request.urlopen(base + "/healthz", timeout=1).read()
                break
            except OSError:
                time.sleep(0.05)
        if args.registered:
            put = urllib.request.Request(base + "/v1/arms/mbm-ur5", data=json.dumps(arm).encode(), method="PUT",
                                         headers={"content-type": "application/json"})
            urllib.request.urlopen(put, timeout=60).read()
        stats = {form: {"times": [], "added": [], "served": [], "transport": [], "bytes": [], "failed": 0}
                 for form in forms}
        # One kept-alive connection, as a cell controller holds one.
        connection = http.client.HTTPConnection("127.0.0.1", port, timeout=60)
        for n, (key, bodies) in enumerate(problems):
            # The forms in a rotating order, so that none always runs first.
            for form in forms[n % len(forms):] + forms[: n % len(forms)]:
                began = time.perf_counter()
                connection.request("POST", "/v1/plan", body=bodies[form], headers={"content-type": "application/json"})
                answer = connection.getresponse()
                text = answer.read()
                ms = (time.perf_counter() - began) * 1e3
                answer_json = json.loads(text) if answer.status == 200 else {}
                row = stats[form]
                planned = answer_json.get("path", {}).get("joints") is not None
                if planned and key in reference:
                    row["times"].append(ms)
                    row["added"].append(ms - reference[key])
                    row["served"].append(answer_json.get("elapsed_ms", 0.0))
                    row["transport"].append(ms - answer_json.get("elapsed_ms", 0.0))
                    row["bytes"].append(len(text))
                else:
                    row["failed"] += 1
        connection.close()
        in_process = [reference[key] for key, _ in problems if key in reference]
        print(f"problems {len(problems)}; in process (eyrie mbm): solved {len(in_process)}, "
              f"median {statistics.median(in_process):.2f} ms, p95 {nearest_rank(in_process, 0.95):.2f} ms")
        print("| answer | solved | request to response: median | p95 | added over in process: median | p95 "
              "| server's elapsed_ms: median | request to response less elapsed_ms: median | p95 | body: median | max |")
        print("| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |")
        for form in forms:
            row = stats[form]
            if not row["times"]:
                print(f"| `{form}` | 0 (failed {row['failed']}) | | | | | | | | | |")
                continue
            print(f"| `{form}` | {len(row['times'])} | {statistics.median(row['times']):.2f} ms "
                  f"| {nearest_rank(row['times'], 0.95):.2f} ms | {statistics.median(row['added']):.2f} ms "
                  f"| {nearest_rank(row['added'], 0.95):.2f} ms | {statistics.median(row['served']):.2f} ms "
                  f"| {statistics.median(row['transport']):.2f} ms | {nearest_rank(row['transport'], 0.95):.2f} ms "
                  f"| {statistics.median(row['bytes']) / 1e3:.1f} kB | {max(row['bytes']) / 1e3:.1f} kB |")
    finally:
        server.terminate()
        server.wait(timeout=10)


if __name__ == "__main__":
    sys.exit(main())
