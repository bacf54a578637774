"""Ruckig's time-optimal jerk-limited rest-to-rest motions, for tests/motion/jerk.rs.

Reads JSON cases on stdin: [{"start": [...], "goal": [...], "v": [...], "a": [...], "j": [...]}].
Writes one JSON line per case: the duration (s) under Synchronization.Phase and under
Synchronization.Time, and whether the Phase result is a straight joint-space line (the largest
distance (rad) of 200 samples from the start-goal line).
"""
import json
import sys

from ruckig import InputParameter, Result, Ruckig, Synchronization, Trajectory


def solve(case, sync):
    n = len(case["start"])
    inp = InputParameter(n)
    inp.current_position = case["start"]
    inp.current_velocity = [0.0] * n
    inp.current_acceleration = [0.0] * n
    inp.target_position = case["goal"]
    inp.target_velocity = [0.0] * n
    inp.target_acceleration = [0.0] * n
    inp.max_velocity = case["v"]
    inp.max_acceleration = case["a"]
    inp.max_jerk = case["j"]
    inp.synchronization = sync
    traj = Trajectory(n)
    result = Ruckig(n).calculate(inp, traj)
    if result not in (Result.Working, Result.Finished):
        raise SystemExit(f"ruckig failed: {result}")
    return traj


def off_line(case, traj):
    start, goal = case["start"], case["goal"]
    delta = [g - s for s, g in zip(start, goal)]
    norm2 = sum(d * d for d in delta)
    worst = 0.0
    for k in range(201):
        pos, _, _ = traj.at_time(traj.duration * k / 200)
        rel = [p - s for p, s in zip(pos, start)]
        lam = sum(r * d for r, d in zip(rel, delta)) / norm2
        worst = max(worst, max(abs(r - lam * d) for r, d in zip(rel, delta)))
    return worst


def main():
    for case in json.load(sys.stdin):
        phase = solve(case, Synchronization.Phase)
        time = solve(case, Synchronization.Time)
        print(json.dumps({"phase": phase.duration, "time": time.duration, "off_line": off_line(case, phase)}))


if __name__ == "__main__":
    main()
