#!/usr/bin/env python3
"""Eyrie, MPLib and OMPL side by side on MotionBenchMaker families, in one run.

Problem by problem (the planners' order rotating from one problem to the next), every problem
whose start and goal the independent checker finds free is planned by
- Eyrie in process (`eyrie mbm` on that problem) and over HTTP (one kept-open connection);
- MPLib 0.2.1 `plan_qpos` and OMPL's Python bindings (RRT-Connect, FCL validity), each in a
  worker process of `.venv-mplib` (`peer_worker.py`),
and every returned motion is re-checked densely (`--step`, 0.25° by default) by the
checker of `dense_check.py`. `.venv` needs Pinocchio 4.1.0; `.venv-mplib` MPLib 0.2.1 and OMPL 2.0.1. Prints a Markdown table per robot and writes every row as JSON.

    .venv/bin/python scripts/peers/side_by_side.py [--limit N] [--eyrie target/release/eyrie]
        [--peers-python .venv-mplib/bin/python] [--json rows.json] FAMILY_DIR...
"""

import argparse
import collections
import json
import math
import pathlib
import signal
import statistics
import subprocess
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from dense_check import DenseChecker, path_margin  # noqa: E402
from eyrie_runs import InProcess, OverHttp, Server  # noqa: E402
from mbm_files import Robot, load_family, path_length  # noqa: E402

HERE = pathlib.Path(__file__).resolve().parent
PLANNERS = ["eyrie", "eyrie-http", "mplib", "ompl"]
# Rows of the table: the planners, and MPLib's planning alone (its time less TOPP-RA's).
ROWS = PLANNERS + ["mplib-plan"]


class PeerWorker:
    """A `peer_worker.py` process for one planner and robot."""

    def __init__(self, python, kind, robot, log):
        self.process = subprocess.Popen(
            [python, str(HERE / "peer_worker.py"), kind, str(robot.spheres_urdf), str(robot.srdf), robot.tip_link],
            stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=log, text=True)
        self.ready = json.loads(self.process.stdout.readline())

    def plan(self, problem, seed, timeout_s):
        message = {"scene_file": str(problem.scene_file), "start": problem.start, "goal": problem.goal, "seed": seed,
                   "timeout_s": timeout_s}
        self.process.stdin.write(json.dumps(message) + "\n")
        self.process.stdin.flush()
        line = self.process.stdout.readline()
        if not line:
            return {"solved": False, "ms": None, "status": "worker exited"}
        return json.loads(line)

    def close(self):
        self.process.stdin.close()
        self.process.wait(timeout=30)


def nearest_rank(sorted_values, fraction):
    """Nearest-rank percentile, as `eyrie mbm` reports p95."""
    return sorted_values[max(1, math.ceil(fraction * len(sorted_values))) - 1]


def summary(rows):
    """Per planner: valid, solved, median and p95 ms, mean path length, colliding, worst depth."""
    out = {}
    valid = [r for r in rows if r["valid"]]
    for planner in ROWS:
        answers = [r["answers"][planner] for r in valid if planner in r["answers"]]
        solved = [a for a in answers if a["solved"]]
        times = sorted(a["ms"] for a in solved)
        lengths = [a["length"] for a in solved if a.get("length") is not None]
        checked = [a for a in solved if "margin" in a]
        colliding = [a for a in checked if a["margin"] < 0]
        path_colliding = [a for a in checked if a["path_margin"] < 0]
        out[planner] = {
            "valid": len(valid), "solved": len(solved),
            "median_ms": statistics.median(times) if times else None,
            "p95_ms": nearest_rank(times, 0.95) if times else None,
            "mean_length": statistics.mean(lengths) if lengths else None,
            "checked": len(checked), "colliding": len(colliding), "path_colliding": len(path_colliding),
            "worst_depth_mm": -1e3 * min(a["margin"] for a in colliding) if colliding else 0.0,
        }
    return out


def markdown(name, table):
    base = table["eyrie"]
    lines = [f"| {name} | valid | solved | median (ms) | p95 (ms) | × Eyrie's median | mean path (rad) | "
             "× Eyrie's path | colliding (checked) | colliding waypoint paths | worst depth (mm) |",
             "| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |"]

    def fmt(v, digits):
        return "–" if v is None else f"{v:.{digits}f}"

    def ratio(a, b):
        return None if a is None or not b else a / b

    for planner, s in table.items():
        checked = f"{s['colliding']} ({s['checked']})" if s["checked"] else "–"
        path_checked = str(s["path_colliding"]) if s["checked"] else "–"
        depth = fmt(s["worst_depth_mm"], 1) if s["checked"] else "–"
        lines.append(f"| {planner} | {s['valid']} | {s['solved']} | {fmt(s['median_ms'], 2)} | {fmt(s['p95_ms'], 2)} | "
                     f"{fmt(ratio(s['median_ms'], base['median_ms']), 1)} | {fmt(s['mean_length'], 2)} | "
                     f"{fmt(ratio(s['mean_length'], base['mean_length']), 3)} | {checked} | {path_checked} | "
                     f"{depth} |")
    return "\n".join(lines)


def check(checker, problem, answer, step):
    """Adds the path length and the dense margins (m) of the answer's trajectory and path."""
    if not answer["solved"] or "path" not in answer:
        return
    answer["length"] = path_length(answer["path"])
    answer["path_margin"] = path_margin(checker, answer["path"], problem.primitives, step)
    same = answer["trajectory"] == answer["path"]
    answer["margin"] = answer["path_margin"] if same else path_margin(checker, answer["trajectory"], problem.primitives, step)
    del answer["trajectory"]


def run_robot(args, folder, families, server, log):
    robot = Robot(folder)
    checker = DenseChecker(robot)
    problems = [p for family in families for p in load_family(family, robot, args.limit)]
    seed_deadline = (args.seed, int(args.timeout_s * 1e3))
    planners = {
        "eyrie": InProcess(args.eyrie, robot, *seed_deadline),
        "eyrie-http": OverHttp(server, robot, *seed_deadline),
        "mplib": PeerWorker(args.peers_python, "mplib", robot, log),
        "ompl": PeerWorker(args.peers_python, "ompl", robot, log),
    }
    rows = []
    try:
        for k, problem in enumerate(problems):
            ends = checker.margins([problem.start, problem.goal], problem.primitives)
            row = {"robot": robot.name, "family": problem.family, "index": problem.index,
                   "valid": bool(ends.min() >= 0), "answers": {}}
            if row["valid"]:
                order = PLANNERS[k % len(PLANNERS):] + PLANNERS[:k % len(PLANNERS)]
                for name in order:
                    planner = planners[name]
                    if isinstance(planner, PeerWorker):
                        answer = planner.plan(problem, args.peer_seed, args.timeout_s)
                    else:
                        answer = planner.plan(problem)
                    check(checker, problem, answer, args.step)
                    row["answers"][name] = answer
            rows.append(row)
            if args.rows:
                with open(args.rows, "a") as out:
                    out.write(json.dumps(row) + "\n")
            brief = " ".join(f"{n}={a['ms']:.1f}" if a.get("ms") is not None else f"{n}=–"
                             for n, a in row["answers"].items())
            print(f"{robot.name} {problem.family} {problem.index}: {brief}", file=sys.stderr, flush=True)
    finally:
        for planner in planners.values():
            planner.close()
    for row in rows:
        mplib = row["answers"].get("mplib")
        if mplib and mplib["solved"]:
            row["answers"]["mplib-plan"] = dict(mplib, ms=mplib["ms"] - mplib["topp_ms"])
    # The in-process path is the HTTP one (same pipeline, request and seed): its checks are those.
    for row in rows:
        inproc, http = row["answers"].get("eyrie"), row["answers"].get("eyrie-http")
        if inproc and http and "margin" in http:
            inproc.update({"margin": http["margin"], "path_margin": http["path_margin"],
                           "same_length_as_http": math.isclose(inproc["length"], http["length"], rel_tol=1e-9)})
    return robot, rows


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("dirs", nargs="+", type=pathlib.Path, help="MotionBenchMaker family folders")
    parser.add_argument("--limit", type=int, help="only the first N problems of each family")
    parser.add_argument("--eyrie", default="target/release/eyrie")
    parser.add_argument("--peers-python", default=".venv-mplib/bin/python")
    parser.add_argument("--seed", type=int, default=0, help="Eyrie's seed")
    parser.add_argument("--peer-seed", type=int, default=1, help="MPLib's global seed (it turns 0 into 1)")
    parser.add_argument("--timeout-s", type=float, default=10.0, help="each planner's time limit per problem (s)")
    parser.add_argument("--step", type=float, default=math.radians(0.25),
                        help="largest joint step of the dense check (rad; default 0.25°)")
    parser.add_argument("--json", type=pathlib.Path, help="write the tables and every row here at the end")
    parser.add_argument("--rows", type=pathlib.Path, help="append each problem's row here as it is done (JSON lines)")
    parser.add_argument("--log", type=pathlib.Path, default=pathlib.Path("/dev/null"), help="the workers' stderr")
    args = parser.parse_args()
    # A SIGTERM unwinds like Ctrl-C, so the server and the workers are stopped.
    signal.signal(signal.SIGTERM, lambda *_: sys.exit(143))
    by_robot = collections.defaultdict(list)
    for family in args.dirs:
        by_robot[family.resolve().parent].append(family)
    server = Server(args.eyrie)
    all_rows, tables = [], {}
    try:
        with open(args.log, "w") as log:
            for folder, families in by_robot.items():
                robot, rows = run_robot(args, folder, families, server, log)
                all_rows += rows
                tables[robot.name] = summary(rows)
    finally:
        server.close()
    for name, table in tables.items():
        print(markdown(name, table))
        print()
    mismatched = [r for r in all_rows if r["answers"].get("eyrie", {}).get("same_length_as_http") is False]
    print(f"Eyrie's in-process and HTTP paths differ in length on {len(mismatched)} problems")
    if args.json:
        args.json.write_text(json.dumps({"tables": tables, "rows": all_rows}, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
