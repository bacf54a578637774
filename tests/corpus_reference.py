"""The reference of tests/kinematics/corpus.rs: every URDF and SRDF of example-robot-data.

Reads no Eyrie code. For each URDF (sorted by path): the chain from the root link to the leaf
with the most movable joints (revolute, continuous, prismatic; the first such leaf in document
order on a tie), its planned joints (the movable non-mimic joints on the path, root first), the
collision mesh files it names (package:// resolved inside the package folder, None when absent)
and, at 50 random configurations (numpy, seed 23), the tip link's pose from Pinocchio (pin),
4x4 row-major, metres. Mimic joints take multiplier * master + offset (their master at 0 when
it is not planned); every other joint sits at 0.

For each SRDF: the URDF of the same package and robot name, and per group the joints MoveIt
gives it (chains base to tip, joints, parent joints of links, subgroups), and whether they are
one serial chain of at least three movable non-mimic joints (then the expected planned joints,
root first, and the deepest link).

Prints one JSON object on stdout.
"""

import glob
import json
import math
import os
import sys
import xml.etree.ElementTree as ET

import numpy as np
import pinocchio as pin

MOVABLE = ("revolute", "continuous", "prismatic")


def robots_root():
    prefix = os.path.join(sys.prefix, "lib", "python%d.%d" % sys.version_info[:2], "site-packages", "cmeel.prefix")
    return os.path.join(prefix, "share", "example-robot-data", "robots")


class Tree:
    def __init__(self, path):
        self.root_el = ET.parse(path).getroot()
        self.name = self.root_el.get("name")
        self.links = [l.get("name") for l in self.root_el.findall("link")]
        self.joints = {}
        self.order = []
        for j in self.root_el.findall("joint"):
            mimic = j.find("mimic")
            limit = j.find("limit")
            self.joints[j.get("name")] = {
                "type": j.get("type"),
                "parent": j.find("parent").get("link"),
                "child": j.find("child").get("link"),
                "mimic": None
                if mimic is None
                else (mimic.get("joint"), float(mimic.get("multiplier", "1")), float(mimic.get("offset", "0"))),
                "lower": None if limit is None or limit.get("lower") is None else float(limit.get("lower")),
                "upper": None if limit is None or limit.get("upper") is None else float(limit.get("upper")),
            }
            self.order.append(j.get("name"))
        # MoveIt moves a joint that mimics an unknown joint on its own.
        for v in self.joints.values():
            if v["mimic"] is not None and v["mimic"][0] not in self.joints:
                v["mimic"] = None
        self.parent_joint = {v["child"]: k for k, v in self.joints.items()}
        children = {v["parent"] for v in self.joints.values()}
        self.root = next((l for l in self.links if l not in self.parent_joint), None)
        self.leaves = [l for l in self.links if l not in children]

    def path(self, link):
        out = []
        while link in self.parent_joint:
            j = self.parent_joint[link]
            out.append(j)
            link = self.joints[j]["parent"]
        return out[::-1]

    def movable(self, j):
        return self.joints[j]["type"] in MOVABLE

    def planned(self, path):
        return [j for j in path if self.movable(j) and self.joints[j]["mimic"] is None]


def resolve_mesh(filename, urdf_path, root):
    if filename.startswith("package://"):
        # package://<package>/<path>: the package is example-robot-data (robots/ is inside
        # it) or one of its robots/<name> folders.
        rel = filename[len("package://") :].lstrip("/")
        for base in (os.path.dirname(os.path.dirname(root)), root):
            candidate = os.path.join(base, rel)
            if os.path.isfile(candidate):
                return candidate
        return None
    elif filename.startswith("file://"):
        candidate = filename[len("file://") :]
    else:
        candidate = os.path.join(os.path.dirname(urdf_path), filename)
    return candidate if os.path.isfile(candidate) else None


def meshes_of(tree, urdf_path, root):
    out = {}
    for link in tree.root_el.findall("link"):
        for c in link.findall("collision"):
            for m in c.iter("mesh"):
                f = m.get("filename")
                if f is not None and f not in out:
                    out[f] = resolve_mesh(f, urdf_path, root)
    return out


def value_ranges(tree, planned):
    out = []
    for j in planned:
        info = tree.joints[j]
        lo, hi = info["lower"], info["upper"]
        if info["type"] == "continuous" or lo is None or hi is None or lo >= hi:
            lo, hi = -math.pi, math.pi
        if info["type"] != "prismatic":
            lo, hi = max(lo, -2 * math.pi), min(hi, 2 * math.pi)
        out.append((lo, hi))
    return out


def pin_config(model, tree, values):
    q = pin.neutral(model)
    for jid in range(1, model.njoints):
        name = model.names[jid]
        info = tree.joints.get(name)
        if info is None:
            continue
        if name in values:
            v = values[name]
        elif info["mimic"] is not None:
            master, mult, off = info["mimic"]
            v = mult * values.get(master, 0.0) + off
        else:
            v = 0.0
        i, nq = model.joints[jid].idx_q, model.joints[jid].nq
        if nq == 1:
            q[i] = v
        elif nq == 2:
            q[i], q[i + 1] = math.cos(v), math.sin(v)
    return q


def chains(root, rng):
    out = []
    for path in sorted(glob.glob(os.path.join(root, "**", "*.urdf"), recursive=True)):
        rel = os.path.relpath(path, root)
        tree = Tree(path)
        best = None
        for leaf in tree.leaves:
            n = sum(1 for j in tree.path(leaf) if tree.movable(j))
            if n > 0 and (best is None or n > best[0]):
                best = (n, leaf)
        entry = {"urdf": rel, "robot": tree.name, "meshes": meshes_of(tree, path, root)}
        if not tree.links:
            entry["skip"] = "no link"
            out.append(entry)
            continue
        if best is None:
            entry["skip"] = "no movable joint"
            out.append(entry)
            continue
        tip = best[1]
        planned = tree.planned(tree.path(tip))
        entry.update({"tip": tip, "joints": planned, "moving": best[0]})
        try:
            model = pin.buildModelFromUrdf(path)
        except Exception as e:  # noqa: BLE001 - the reference must say why it has no poses
            entry["skip"] = "pinocchio: %s" % e
            out.append(entry)
            continue
        data = model.createData()
        fid = model.getFrameId(tip)
        ranges = value_ranges(tree, planned)
        configs, poses = [], []
        for _ in range(50):
            values = {j: float(rng.uniform(lo, hi)) for j, (lo, hi) in zip(planned, ranges)}
            q = pin_config(model, tree, values)
            pin.framesForwardKinematics(model, data, q)
            configs.append([values[j] for j in planned])
            poses.append([float(x) for x in data.oMf[fid].homogeneous.reshape(-1)])
        entry.update({"configs": configs, "poses": poses})
        out.append(entry)
    return out


def group_joints(tree, groups, name, stack):
    if name in stack or name not in groups:
        return None
    g = groups[name]
    joints, links = [], []
    for c in g.findall("chain"):
        base, tip = c.get("base_link"), c.get("tip_link")
        path = tree.path(tip)
        if base != tree.root:
            ks = [k for k, j in enumerate(path) if tree.joints[j]["child"] == base]
            if not ks:
                return None
            path = path[ks[0] + 1 :]
        joints += path
        links.append(tip)
    for j in g.findall("joint"):
        n = j.get("name")
        if n in tree.joints:
            joints.append(n)
            links.append(tree.joints[n]["child"])
    for l in g.findall("link"):
        n = l.get("name")
        if n in tree.parent_joint:
            joints.append(tree.parent_joint[n])
        links.append(n)
    for s in g.findall("group"):
        sub = group_joints(tree, groups, s.get("name"), stack + [name])
        if sub is None:
            return None
        joints += sub[0]
        links += sub[1]
    return joints, links


def srdf_groups(root):
    out = []
    for path in sorted(glob.glob(os.path.join(root, "**", "*.srdf"), recursive=True)):
        srdf = ET.parse(path).getroot()
        package = os.path.relpath(path, root).split(os.sep)[0]
        urdfs = sorted(glob.glob(os.path.join(root, package, "**", "*.urdf"), recursive=True))
        stem = os.path.splitext(os.path.basename(path))[0]
        same = [u for u in urdfs if os.path.splitext(os.path.basename(u))[0] == stem]
        named = [u for u in urdfs if ET.parse(u).getroot().get("name") == srdf.get("name")]
        pick = (same or named or [None])[0]
        if pick is None:
            continue
        tree = Tree(pick)
        groups = {g.get("name"): g for g in srdf.findall("group")}
        for name in groups:
            got = group_joints(tree, groups, name, [])
            if got is None:
                continue
            joints, links = got
            links = [l for l in links if l in tree.links]
            if not links:
                continue
            tip = max(links, key=lambda l: len(tree.path(l)))
            path = tree.path(tip)
            on_path = all(l == tree.root or tree.parent_joint[l] in path for l in links)
            planned = [j for j in path if j in joints and tree.movable(j) and tree.joints[j]["mimic"] is None]
            serial = on_path and len(planned) >= 3 and all(
                tree.joints[j]["type"] not in ("floating", "planar") for j in joints
            )
            out.append(
                {
                    "srdf": os.path.relpath(path if False else pick, root),
                    "srdf_file": os.path.relpath(
                        [p for p in glob.glob(os.path.join(root, package, "**", stem + ".srdf"), recursive=True)][0],
                        root,
                    ),
                    "urdf": os.path.relpath(pick, root),
                    "group": name,
                    "serial": serial,
                    "joints": planned,
                    "tip": tip,
                }
            )
    return out


def main():
    root = robots_root()
    rng = np.random.default_rng(23)
    print(json.dumps({"root": root, "pin": pin.__version__, "chains": chains(root, rng), "groups": srdf_groups(root)}))


if __name__ == "__main__":
    main()
