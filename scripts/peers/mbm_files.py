"""MotionBenchMaker files as the side-by-side run reads them: the robot's files, the planned chain,
and each problem's start, goal (rad, chain order) and scene primitives (m, MoveIt conventions).

Standard library and PyYAML only, so that every worker's virtual environment can import it.
"""

import math
import pathlib
import xml.etree.ElementTree as ET

import yaml

# How far (rad) a start or goal value may lie beyond a joint limit and be moved onto it, as
# `eyrie mbm` does (`LIMIT_ROUNDING` of `src/mbm/run.rs`): the files round π to 3.14159.
LIMIT_ROUNDING = 1e-4


class Robot:
    """A benchmark folder's robot: spheres URDF, mesh URDF, SRDF, group, chain joints, limits."""

    def __init__(self, folder):
        folder = pathlib.Path(folder)
        self.folder = folder
        self.spheres_urdf = next(folder.glob("*_spherized.urdf"))
        self.name = self.spheres_urdf.name.removesuffix("_spherized.urdf")
        self.mesh_urdf = folder / f"{self.name}.urdf"
        self.srdf = next(folder.glob("*.srdf"))
        srdf = ET.parse(self.srdf).getroot()
        group = srdf.find("group")
        chain = group.find("chain")
        self.group = group.get("name")
        self.base_link = chain.get("base_link")
        self.tip_link = chain.get("tip_link")
        self.joints, self.limits = chain_joints(self.spheres_urdf, self.base_link, self.tip_link)

    def fit(self, q):
        """`q` with values at most LIMIT_ROUNDING beyond a limit moved onto it."""
        out = []
        for v, (lo, hi) in zip(q, self.limits):
            if hi < v <= hi + LIMIT_ROUNDING:
                v = hi
            elif lo - LIMIT_ROUNDING <= v < lo:
                v = lo
            out.append(v)
        return out


def chain_joints(urdf, base_link, tip_link):
    """The moving joints from `base_link` to `tip_link` of a URDF, in order, and their limits."""
    root = ET.parse(urdf).getroot()
    by_child = {j.find("child").get("link"): j for j in root.findall("joint")}
    chain = []
    link = tip_link
    while link != base_link and link in by_child:
        joint = by_child[link]
        if joint.get("type") != "fixed":
            chain.append(joint)
        link = joint.find("parent").get("link")
    chain.reverse()
    names, limits = [], []
    for joint in chain:
        names.append(joint.get("name"))
        limit = joint.find("limit")
        if joint.get("type") == "continuous" or limit is None:
            limits.append((-math.pi, math.pi))
        else:
            limits.append((float(limit.get("lower")), float(limit.get("upper"))))
    return names, limits


class Primitive:
    """A box (full sides) or a cylinder (height, radius) of a scene, in m, with its world pose:
    `position` (3) and `rotation` (3×3 rows, body axes as columns)."""

    def __init__(self, kind, dims, position, rotation):
        self.kind, self.dims, self.position, self.rotation = kind, dims, position, rotation


def quaternion_matrix(x, y, z, w):
    """Rotation matrix (rows) of a unit quaternion (normalised here)."""
    n = math.sqrt(x * x + y * y + z * z + w * w)
    x, y, z, w = x / n, y / n, z / n, w / n
    return [
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ]


def compose(a, b):
    """Pose `a · b`; a pose is `(position, rotation)`."""
    (pa, ra), (pb, rb) = a, b
    rotation = [[sum(ra[i][k] * rb[k][j] for k in range(3)) for j in range(3)] for i in range(3)]
    position = [pa[i] + sum(ra[i][k] * pb[k] for k in range(3)) for i in range(3)]
    return position, rotation


def pose_of(node):
    if not isinstance(node, dict):
        return [0.0, 0.0, 0.0], quaternion_matrix(0, 0, 0, 1)
    return [float(v) for v in node["position"]], quaternion_matrix(*[float(v) for v in node["orientation"]])


def scene_primitives(scene):
    """The primitives of a MoveIt planning scene (object pose · primitive pose)."""
    out = []
    for obj in scene["world"]["collision_objects"]:
        base = pose_of(obj.get("pose"))
        for prim, pose in zip(obj["primitives"], obj["primitive_poses"]):
            position, rotation = compose(base, pose_of(pose))
            out.append(Primitive(prim["type"], [float(d) for d in prim["dimensions"]], position, rotation))
    return out


class Problem:
    """One problem: family, index, start and goal (rad, chain order), scene text and primitives."""

    def __init__(self, family, index, scene_file, start, goal):
        self.family, self.index, self.scene_file = family, index, scene_file
        self.start, self.goal = start, goal
        self.scene = yaml.safe_load(scene_file.read_text())
        self.primitives = scene_primitives(self.scene)


def endpoints(request, joints):
    """Start and goal of a request file's document, in the order of `joints`."""
    state = request["start_state"]["joint_state"]
    by_name = dict(zip(state["name"], state["position"]))
    goal = {c["joint_name"]: c["position"] for c in request["goal_constraints"][0]["joint_constraints"]}
    return [float(by_name[j]) for j in joints], [float(goal[j]) for j in joints]


def load_family(folder, robot, limit=None):
    """The first `limit` problems of a family folder (all without a limit), in file order."""
    folder = pathlib.Path(folder)
    out = []
    for request_file in sorted(folder.glob("request*.yaml"))[:limit]:
        index = int(request_file.stem.removeprefix("request"))
        start, goal = endpoints(yaml.safe_load(request_file.read_text()), robot.joints)
        scene_file = folder / request_file.name.replace("request", "scene")
        out.append(Problem(folder.name, index, scene_file, robot.fit(start), robot.fit(goal)))
    return out


def checked_pairs(urdf, srdf, moving):
    """Link pairs a self-collision check looks at (mirror of `UrdfCheck::checked_pairs_rigid`):
    `moving` are the planned joints' names; every other joint is rigid."""
    root = ET.parse(urdf).getroot()
    links = [link.get("name") for link in root.findall("link")]
    joints = [(j.get("name"), j.find("parent").get("link"), j.find("child").get("link")) for j in root.findall("joint")]
    body = {link: link for link in links}
    for _ in links:
        for name, parent, child in joints:
            if name not in moving:
                m = min(body[parent], body[child])
                body[parent] = body[child] = m
    adjacent = {frozenset((body[p], body[c])) for name, p, c in joints if name in moving}
    disabled = {
        frozenset((d.get("link1"), d.get("link2"))) for d in ET.parse(srdf).getroot().findall("disable_collisions")
    }
    pairs = []
    for i, a in enumerate(links):
        for b in links[i + 1:]:
            if body[a] == body[b] or frozenset((body[a], body[b])) in adjacent or frozenset((a, b)) in disabled:
                continue
            pairs.append((a, b))
    return pairs


def path_length(path):
    """Joint-space length (rad): the sum of the segments' Euclidean norms, as `eyrie mbm` sums."""
    return sum(math.dist(a, b) for a, b in zip(path, path[1:]))
