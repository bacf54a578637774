#!/usr/bin/env python3
"""A peer planner in its own process, driven by `side_by_side.py` one problem at a time over
JSON lines (stdin: a problem, stdout: its answer). Runs in `.venv-mplib` (MPLib 0.2.1 needs
NumPy < 2, Pinocchio 4.1.0 NumPy ≥ 2).

- `mplib`: MPLib's `Planner.plan_qpos` (OMPL RRT-Connect, FCL, `rrt_range` 0.1 rad, its path
  simplification, then TOPP-RA at `time_step` 0.1 s), the scene's boxes and cylinders added to
  its planning world as FCL objects.
- `ompl`: OMPL's own Python bindings: `SimpleSetup` with RRT-Connect (default range), the
  default motion-validity resolution (1 % of the space's extent), a state-validity callback that
  asks MPLib's FCL planning world (same URDF, SRDF and objects) `is_state_colliding`, and
  `simplifySolution`.

    peer_worker.py {mplib|ompl} URDF SRDF TIP_LINK

A problem: `{"scene_file", "start", "goal", "seed", "timeout_s"}` (rad, chain order). An answer:
`{"solved", "ms", "path", "trajectory", "status"}`: `path` the planner's geometric waypoints,
`trajectory` what a user executes (MPLib: TOPP-RA's samples; OMPL: the path), `ms` the wall time
of the planning call (MPLib: `plan_qpos` with TOPP-RA; OMPL: solve and simplify).
"""

import json
import pathlib
import re
import sys
import tempfile
import time

import mplib
import numpy as np
import yaml
from mplib.pymp import Pose, set_global_seed
from mplib.pymp.collision_detection import fcl

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from mbm_files import checked_pairs, chain_joints, scene_primitives  # noqa: E402


def pose_matrix(primitive):
    matrix = np.eye(4)
    matrix[:3, :3] = np.asarray(primitive.rotation)
    matrix[:3, 3] = primitive.position
    return matrix


def fcl_geometry(primitive):
    if primitive.kind == "box":
        return fcl.Box(*primitive.dims)
    if primitive.kind == "cylinder":
        height, radius = primitive.dims
        return fcl.Cylinder(radius, height)
    raise ValueError(f"unsupported primitive {primitive.kind!r}")


def resolved_urdf(urdf, folder):
    """A copy of `urdf` in `folder` whose mesh file names are absolute paths (`package://` and
    relative names taken from the URDF's own folder), so MPLib writes nothing beside the
    benchmark's files (it would write `*_mplib.urdf` there)."""
    base = pathlib.Path(urdf).resolve().parent
    text = pathlib.Path(urdf).read_text()
    text = re.sub(r'filename="(?:package://)?(?!/)([^"]+)"', lambda m: f'filename="{base / m.group(1)}"', text)
    copy = pathlib.Path(folder) / pathlib.Path(urdf).name
    copy.write_text(text)
    return copy


class World:
    """MPLib's planner and planning world for one robot, with one scene's objects at a time."""

    def __init__(self, urdf, srdf, tip_link):
        self.scratch = tempfile.TemporaryDirectory(prefix="peer-worker-")
        self.planner = mplib.Planner(resolved_urdf(urdf, self.scratch.name), tip_link, srdf=srdf)
        self.objects = []
        self.allow_unchecked_pairs(urdf, srdf, tip_link)

    def allow_unchecked_pairs(self, urdf, srdf, tip_link):
        """Self-collision on the pairs the Rust tests' checker looks at: MPLib's matrix has the
        SRDF's pairs and parent-child links; links joined by fixed joints (one rigid body) and
        bodies joined by one moving joint are allowed here too, as MoveIt and Eyrie skip them."""
        root = self.planner.robot.get_pinocchio_model().get_link_names()[0]
        moving, _ = chain_joints(urdf, root, tip_link)
        checked = {frozenset(p) for p in checked_pairs(urdf, srdf, set(moving))}
        links = self.planner.user_link_names
        for i, a in enumerate(links):
            for b in links[i + 1:]:
                if frozenset((a, b)) not in checked:
                    self.planner.acm.set_entry(a, b, True)

    def load_scene(self, scene_file):
        world = self.planner.planning_world
        for name in self.objects:
            world.remove_object(name)
        self.objects = []
        for k, primitive in enumerate(scene_primitives(yaml.safe_load(pathlib.Path(scene_file).read_text()))):
            name = f"obstacle_{k}"
            world.add_object(name, fcl.CollisionObject(fcl_geometry(primitive), Pose(pose_matrix(primitive))))
            self.objects.append(name)

    def full(self, q):
        """Full qpos (MPLib's joint order) with the move group's joints at `q`."""
        return self.planner.pad_move_group_qpos(np.asarray(q, dtype=float))


def plan_mplib(world, problem):
    planner = world.planner
    captured = {}
    topp = planner.TOPP

    def keep_path(path, step=0.1, verbose=False):
        captured["path"] = np.asarray(path)
        began = time.perf_counter()
        try:
            return topp(path, step, verbose)
        finally:
            captured["topp_ms"] = (time.perf_counter() - began) * 1e3

    planner.TOPP = keep_path
    set_global_seed(problem["seed"])
    began = time.perf_counter()
    result = planner.plan_qpos([world.full(problem["goal"])], world.full(problem["start"]),
                               planning_time=problem["timeout_s"])
    ms = (time.perf_counter() - began) * 1e3
    planner.TOPP = topp
    if result["status"] != "Success":
        return {"solved": False, "ms": ms, "status": result["status"]}
    n = len(problem["start"])
    return {"solved": True, "ms": ms, "topp_ms": captured["topp_ms"], "status": "Success",
            "path": captured["path"][:, :n].tolist(),
            "trajectory": np.asarray(result["position"])[:, :n].tolist()}


class OmplPlanner:
    """OMPL RRT-Connect over the move group's joints, validity from MPLib's FCL world."""

    def __init__(self, world):
        from ompl import base as ob
        from ompl import geometric as og
        from ompl import util as ou

        ou.setLogLevel(ou.LogLevel.LOG_WARN)
        ou.RNG.setSeed(0)
        self.ob, self.og = ob, og
        self.world = world
        planner = world.planner
        limits = planner.joint_limits[planner.move_group_joint_indices]
        self.dof = len(limits)
        self.space = ob.RealVectorStateSpace(self.dof)
        bounds = ob.RealVectorBounds(self.dof)
        for i, (lo, hi) in enumerate(limits):
            bounds.setLow(i, float(lo))
            bounds.setHigh(i, float(hi))
        self.space.setBounds(bounds)
        self.limits = limits
        self.start, self.goal = self.space.allocState(), self.space.allocState()

    def valid(self, state):
        q = state[0:self.dof]
        self.world.planner.robot.set_qpos(self.world.full(q), True)
        return not self.world.planner.planning_world.is_state_colliding()

    def plan(self, problem):
        ob, og = self.ob, self.og
        setup = og.SimpleSetup(self.space)
        setup.setStateValidityChecker(self.valid)
        setup.setPlanner(og.RRTConnect(setup.getSpaceInformation()))
        start, goal = self.start, self.goal
        for i in range(self.dof):
            start[i] = float(np.clip(problem["start"][i], *self.limits[i]))
            goal[i] = float(np.clip(problem["goal"][i], *self.limits[i]))
        setup.setStartAndGoalStates(start, goal)
        began = time.perf_counter()
        status = setup.solve(problem["timeout_s"])
        solved = bool(status) and setup.haveExactSolutionPath()
        if solved:
            setup.simplifySolution()
        ms = (time.perf_counter() - began) * 1e3
        if not solved:
            return {"solved": False, "ms": ms, "status": str(status)}
        path = setup.getSolutionPath()
        waypoints = [path.getState(k)[0:self.dof] for k in range(path.getStateCount())]
        return {"solved": True, "ms": ms, "status": str(status), "path": waypoints, "trajectory": waypoints}


def main():
    kind, urdf, srdf, tip_link = sys.argv[1:5]
    world = World(urdf, srdf, tip_link)
    plan = (lambda p: plan_mplib(world, p)) if kind == "mplib" else OmplPlanner(world).plan
    print(json.dumps({"ready": kind, "mplib": mplib.__version__}), flush=True)
    for line in sys.stdin:
        problem = json.loads(line)
        world.load_scene(problem["scene_file"])
        try:
            answer = plan(problem)
        except (RuntimeError, ValueError) as error:
            answer = {"solved": False, "ms": None, "status": f"error: {error}"}
        print(json.dumps(answer), flush=True)


if __name__ == "__main__":
    main()
