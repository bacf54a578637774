"""Eyrie as the side-by-side run drives it, one problem at a time:

- in process: `eyrie mbm DIR --format json` on a folder holding just that problem's two files
  (links), so its row's `ms` is the plan alone (`crate::pipeline::execute`, one planning
  thread), without the process start or the URDF's parsing;
- over HTTP: `POST /v1/plan` (arm mode, the spheres URDF and SRDF, as `eyrie mbm` plans) on one
  kept-open connection to `eyrie serve --workers 1`; its answer gives the path and trajectory
  that the dense checker re-checks, its time runs from sending to having read the response.
"""

import http.client
import json
import pathlib
import socket
import subprocess
import tempfile
import time
import urllib.request


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class InProcess:
    """`eyrie mbm` on one problem at a time."""

    def __init__(self, eyrie, robot, seed, deadline_ms):
        self.eyrie, self.robot, self.seed, self.deadline_ms = eyrie, robot, seed, deadline_ms
        self.scratch = tempfile.TemporaryDirectory(prefix="eyrie-peers-")

    def plan(self, problem):
        folder = pathlib.Path(self.scratch.name) / problem.family
        folder.mkdir(exist_ok=True)
        for old in folder.iterdir():
            old.unlink()
        for kind in ("scene", "request"):
            name = f"{kind}{problem.index:04d}.yaml"
            (folder / name).symlink_to(problem.scene_file.with_name(name).resolve())
        command = [self.eyrie, "mbm", str(folder), "--urdf", str(self.robot.spheres_urdf), "--srdf",
                   str(self.robot.srdf), "--group", self.robot.group, "--format", "json", "--seed",
                   str(self.seed), "--deadline-ms", str(self.deadline_ms)]
        done = subprocess.run(command, capture_output=True, text=True, check=False)
        try:
            row = json.loads(done.stdout)["rows"][0]
        except (ValueError, KeyError, IndexError):
            return {"solved": False, "ms": None, "status": f"eyrie mbm: {done.stderr.strip()[:200]}"}
        return {"solved": row["solved"], "ms": row["ms"], "length": row["path_length"], "status": row["error"]}

    def close(self):
        self.scratch.cleanup()


class Server:
    """`eyrie serve` on a free loopback port with one planning worker."""

    def __init__(self, eyrie):
        self.port = free_port()
        self.process = subprocess.Popen([eyrie, "serve", "--bind", f"127.0.0.1:{self.port}", "--workers", "1"],
                                        stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        base = f"http://127.0.0.1:{self.port}"
        for _ in range(400):
            try:
                urllib.request.urlopen(base + "/healthz", timeout=1).read()
                break
            except OSError:
                time.sleep(0.05)
        else:
            self.close()
            raise RuntimeError("eyrie serve did not answer /healthz within 20 s")

    def close(self):
        self.process.terminate()
        self.process.wait(timeout=10)


class OverHttp:
    """`POST /v1/plan` for one robot on one kept-open connection."""

    def __init__(self, server, robot, seed, deadline_ms):
        self.port = server.port
        self.connection = http.client.HTTPConnection("127.0.0.1", self.port, timeout=120)
        self.reconnects = 0
        self.arm = {"urdf": robot.spheres_urdf.read_text(), "srdf": robot.srdf.read_text(), "group": robot.group}
        self.seed, self.deadline_ms = seed, deadline_ms

    def plan(self, problem):
        body = json.dumps({"arm": self.arm, "mode": "arm", "start": {"joints": problem.start},
                           "goal": {"joints": problem.goal}, "planning_scene": problem.scene, "seed": self.seed,
                           "deadline_ms": self.deadline_ms}).encode()
        try:
            began = time.perf_counter()
            response, text = self.post(body)
        except (BrokenPipeError, ConnectionResetError, http.client.RemoteDisconnected):
            # The server closed the idle connection: open a new one, count it, time the retry.
            self.reconnects += 1
            self.connection.close()
            self.connection = http.client.HTTPConnection("127.0.0.1", self.port, timeout=120)
            began = time.perf_counter()
            response, text = self.post(body)
        ms = (time.perf_counter() - began) * 1e3
        answer = json.loads(text)
        trajectory = answer.get("trajectory") if response.status == 200 else None
        if trajectory is None:
            return {"solved": False, "ms": ms, "status": answer.get("code", response.status)}
        return {"solved": True, "ms": ms, "served_ms": answer["elapsed_ms"], "status": "ok",
                "path": answer["path"]["joints"], "trajectory": [p["positions"] for p in trajectory["points"]]}

    def post(self, body):
        self.connection.request("POST", "/v1/plan", body=body, headers={"content-type": "application/json"})
        response = self.connection.getresponse()
        return response, response.read()

    def close(self):
        self.connection.close()
