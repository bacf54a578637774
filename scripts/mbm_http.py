#!/usr/bin/env python3
"""Request-to-response times of `POST /v1/plan` on the MotionBenchMaker UR5 problems.

Starts `eyrie serve` on a free loopback port with one planning worker, posts every problem of
the given family folders one after the other (arm mode, the spheres URDF and its SRDF, seed 0,
as `eyrie mbm` plans them) and prints the problems, the solved count and the mean, median, p95
and max time (ms) from sending the request to having read the whole response, then stops the
server by its PID. The request body is encoded before the clock starts.

    scripts/mbm_http.py [--eyrie target/release/eyrie] [--limit N] DIR...
"""

import argparse
import http.client
import json
import math
import pathlib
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


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("dirs", nargs="+", type=pathlib.Path)
    parser.add_argument("--eyrie", default="target/release/eyrie")
    parser.add_argument("--limit", type=int)
    args = parser.parse_args()
    bench = args.dirs[0].parent
    arm = {
        "urdf": (bench / "ur5_spherized.urdf").read_text(),
        "srdf": (bench / "ur5.srdf").read_text(),
        "group": "manipulator",
    }
    bodies = []
    for folder in args.dirs:
        scenes = sorted(folder.glob("scene*.yaml"))[: args.limit]
        for scene_file in scenes:
            request_file = folder / scene_file.name.replace("scene", "request")
            start, goal = endpoints(yaml.safe_load(request_file.read_text()))
            scene = yaml.safe_load(scene_file.read_text())
            body = {"arm": arm, "mode": "arm", "start": {"joints": start}, "goal": {"joints": goal},
                    "planning_scene": scene, "seed": 0, "deadline_ms": 10000}
            bodies.append((folder.name, scene_file.name, json.dumps(body).encode()))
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
        times, served, solved, failed = [], [], 0, 0
        # One kept-alive connection, as a cell controller holds one.
        connection = http.client.HTTPConnection("127.0.0.1", port, timeout=60)
        for family, name, data in bodies:
            began = time.perf_counter()
            connection.request("POST", "/v1/plan", body=data, headers={"content-type": "application/json"})
            answer = connection.getresponse()
            text = answer.read()
            ok = answer.status == 200
            ms = (time.perf_counter() - began) * 1e3
            answer_json = json.loads(text) if ok else {}
            if answer_json.get("trajectory") is not None:
                solved += 1
                times.append(ms)
                served.append(answer_json.get("elapsed_ms", 0.0))
            else:
                failed += 1
        overheads = [t - e for t, e in zip(times, served)]
        times.sort()
        # Nearest rank, as `eyrie mbm` reports it.
        p95 = times[max(1, math.ceil(0.95 * len(times))) - 1]
        print(f"problems {len(bodies)}, solved {solved}, refused or failed {failed}")
        print(f"the server's own elapsed_ms over solved: median {statistics.median(served):.2f}; "
              f"request to response less elapsed_ms: median {statistics.median(overheads):.2f}")
        connection.close()
        print(f"request to response over solved (ms): mean {statistics.mean(times):.2f}, "
              f"median {statistics.median(times):.2f}, p95 {p95:.2f}, max {times[-1]:.2f}")
    finally:
        server.terminate()
        server.wait(timeout=10)


if __name__ == "__main__":
    sys.exit(main())
