"""The independent checker of the side-by-side run, written from the model's definition (the
Python twin of `tests/robot_support/mbm.rs`, the Rust tests' checker): link poses from
Pinocchio's forward kinematics of the spheres URDF, each link's collision spheres read from the
URDF here, the exact distance of a sphere centre to a MoveIt box or cylinder (0 inside) less the
radius, and self-collision over every link pair except the SRDF's disabled pairs, links of one
rigid body (joined by joints that do not move) and bodies joined by one moving joint.

A margin is in m; negative means a sphere reaches into an obstacle or into another link's sphere.
"""

import math
import xml.etree.ElementTree as ET

import numpy as np
import pinocchio

from mbm_files import checked_pairs


def link_spheres(urdf):
    """Per link name, its collision spheres `(centre in the link frame (m), radius (m))`."""
    out = {}
    for link in ET.parse(urdf).getroot().findall("link"):
        spheres = []
        for collision in link.findall("collision"):
            sphere = collision.find("geometry/sphere")
            if sphere is None:
                continue
            origin = collision.find("origin")
            xyz = [float(v) for v in origin.get("xyz", "0 0 0").split()] if origin is not None else [0.0] * 3
            spheres.append((xyz, float(sphere.get("radius"))))
        out[link.get("name")] = spheres
    return out


def primitive_margins(centres, radii, primitive):
    """Margins (m) of spheres `centres` (..., 3) with `radii` against one box or cylinder."""
    rotation = np.asarray(primitive.rotation)
    local = (centres - np.asarray(primitive.position)) @ rotation
    if primitive.kind == "box":
        half = np.asarray(primitive.dims) / 2.0
        outside = np.maximum(np.abs(local) - half, 0.0)
        distance = np.linalg.norm(outside, axis=-1)
    elif primitive.kind == "cylinder":
        height, radius = primitive.dims
        radial = np.maximum(np.hypot(local[..., 0], local[..., 1]) - radius, 0.0)
        axial = np.maximum(np.abs(local[..., 2]) - height / 2.0, 0.0)
        distance = np.hypot(radial, axial)
    else:
        raise ValueError(f"unsupported primitive {primitive.kind!r}")
    return distance - radii


class DenseChecker:
    """Margins of configurations of a robot's planned chain against a scene and itself."""

    def __init__(self, robot):
        self.model = pinocchio.buildModelFromUrdf(str(robot.spheres_urdf))
        self.data = self.model.createData()
        self.q_index = []
        for name in robot.joints:
            joint = self.model.joints[self.model.getJointId(name)]
            if joint.nq != 1:
                raise ValueError(f"joint {name} has {joint.nq} coordinates; only 1-coordinate joints are checked")
            self.q_index.append(joint.idx_q)
        spheres = link_spheres(robot.spheres_urdf)
        self.frames, centres, radii, owner = [], [], [], []
        for link, link_spheres_ in spheres.items():
            if not link_spheres_:
                continue
            frame = self.model.getFrameId(link, pinocchio.BODY)
            for centre, radius in link_spheres_:
                self.frames.append(frame)
                centres.append(centre)
                radii.append(radius)
                owner.append(link)
        # Each sphere's centre in its link's parent-joint frame (the link frame's fixed placement).
        parents = [self.model.frames[f].parentJoint for f in self.frames]
        self.joint_ids = sorted(set(parents))
        self.sphere_joint = np.asarray([self.joint_ids.index(j) for j in parents], dtype=int)
        self.local = np.asarray([self.model.frames[f].placement.act(np.asarray(c, dtype=float))
                                 for f, c in zip(self.frames, centres)])
        self.radii = np.asarray(radii)
        pairs = checked_pairs(robot.spheres_urdf, robot.srdf, set(robot.joints))
        index_a, index_b = [], []
        for a, b in pairs:
            for i, la in enumerate(owner):
                if la != a:
                    continue
                for j, lb in enumerate(owner):
                    if lb == b:
                        index_a.append(i)
                        index_b.append(j)
        self.pair_a, self.pair_b = np.asarray(index_a, dtype=int), np.asarray(index_b, dtype=int)

    def centres(self, configurations):
        """World sphere centres (K, S, 3) for configurations (K, dof) of the chain (rad)."""
        rotations = np.empty((len(configurations), len(self.joint_ids), 3, 3))
        translations = np.empty((len(configurations), len(self.joint_ids), 3))
        q = pinocchio.neutral(self.model)
        for k, values in enumerate(configurations):
            q[self.q_index] = values
            pinocchio.forwardKinematics(self.model, self.data, q)
            for j, joint in enumerate(self.joint_ids):
                pose = self.data.oMi[joint]
                rotations[k, j] = pose.rotation
                translations[k, j] = pose.translation
        owner = self.sphere_joint
        return np.einsum("ksij,sj->ksi", rotations[:, owner], self.local) + translations[:, owner]

    def margins(self, configurations, primitives):
        """Smallest margin (m) of each configuration: spheres against primitives and pairs."""
        centres = self.centres(np.asarray(configurations, dtype=float))
        worst = np.full(len(centres), np.inf)
        for primitive in primitives:
            worst = np.minimum(worst, primitive_margins(centres, self.radii, primitive).min(axis=1))
        if len(self.pair_a):
            gaps = np.linalg.norm(centres[:, self.pair_a] - centres[:, self.pair_b], axis=-1)
            gaps -= self.radii[self.pair_a] + self.radii[self.pair_b]
            worst = np.minimum(worst, gaps.min(axis=1))
        return worst


def densify(path, step):
    """The straight joint motions between consecutive waypoints, sampled so that no joint moves
    more than `step` (rad) between samples, both ends included."""
    path = np.asarray(path, dtype=float)
    samples = [path[:1]]
    for a, b in zip(path, path[1:]):
        n = max(1, math.ceil(np.abs(b - a).max() / step))
        t = np.arange(1, n + 1)[:, None] / n
        samples.append(a + t * (b - a))
    return np.concatenate(samples)


def path_margin(checker, path, primitives, step):
    """Smallest margin (m) along the path's straight joint motions, sampled at `step` (rad)."""
    worst = np.inf
    dense = densify(path, step)
    for chunk in range(0, len(dense), 512):
        worst = min(worst, float(checker.margins(dense[chunk:chunk + 512], primitives).min()))
    return worst
