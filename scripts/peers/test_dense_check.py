"""Checks of the side-by-side run's independent checker (`dense_check.py`), with the standard
library's unittest (Pinocchio and NumPy from `.venv`):

    .venv/bin/python -m unittest discover -s scripts/peers -p 'test_*.py'

- sphere-to-box and sphere-to-cylinder margins against distances worked out by hand;
- the dense sampling's step bound and end points;
- the start/goal verdicts of the public UR5 families against VAMP's valid counts (96 of 100 in
  `bookshelf_small_ur5`, 100 of 100 in `table_pick_ur5`: VAMP 0.6.4's own checker, in the
  MotionBenchMaker table of VAMP's evaluation).
"""

import math
import pathlib
import sys
import unittest

import numpy as np

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from dense_check import DenseChecker, densify, primitive_margins  # noqa: E402
from mbm_files import Primitive, Robot, load_family, quaternion_matrix  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[2]
UR5 = ROOT / "benchmarks" / "mbm-ur5"
# Valid problems (free start and goal) per family, as VAMP 0.6.4 counts them.
VAMP_VALID = {"bookshelf_small_ur5": 96, "table_pick_ur5": 100}


class PrimitiveMargins(unittest.TestCase):
    def test_a_turned_box(self):
        # 0.2 × 0.4 × 0.6 m at (1, 0, 0), turned 90° about z: its local y runs along world -x.
        turn = quaternion_matrix(0, 0, math.sin(math.pi / 4), math.cos(math.pi / 4))
        box = Primitive("box", [0.2, 0.4, 0.6], [1.0, 0.0, 0.0], turn)
        centres = np.array([[1.0, 0.0, 0.4], [1.25, 0.0, 0.0], [1.0, 0.15, 0.0], [1.0, 0.0, 0.0]])
        # Above the top face by 0.1; beside the 0.4 side (half 0.2) by 0.05; beside the 0.2 side
        # (half 0.1) by 0.05; at the centre (distance 0).
        want = np.array([0.1, 0.05, 0.05, 0.0]) - 0.05
        np.testing.assert_allclose(primitive_margins(centres, np.full(4, 0.05), box), want, atol=1e-12)

    def test_a_cylinder(self):
        cylinder = Primitive("cylinder", [0.6, 0.1], [0.0, 0.0, 0.0], quaternion_matrix(0, 0, 0, 1))
        centres = np.array([[0.3, 0.4, 0.0], [0.0, 0.0, 0.5], [0.4, 0.0, 0.4], [0.05, 0.0, 0.1]])
        want = np.array([0.4, 0.2, math.hypot(0.3, 0.1), 0.0]) - 0.02
        np.testing.assert_allclose(primitive_margins(centres, np.full(4, 0.02), cylinder), want, atol=1e-12)


class Densify(unittest.TestCase):
    def test_steps_are_bounded_and_ends_kept(self):
        path = [[0.0, 0.0], [0.1, -0.05], [0.1, 0.3]]
        dense = densify(path, 1e-3)
        np.testing.assert_array_equal(dense[0], path[0])
        np.testing.assert_array_equal(dense[-1], path[-1])
        self.assertLessEqual(np.abs(np.diff(dense, axis=0)).max(), 1e-3 + 1e-15)
        self.assertEqual(len(dense), 1 + 100 + 350)


class PublicFamilies(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.robot = Robot(UR5)
        cls.checker = DenseChecker(cls.robot)

    def verdicts(self, family):
        problems = load_family(UR5 / family, self.robot)
        return {p.index: bool(self.checker.margins([p.start, p.goal], p.primitives).min() >= 0) for p in problems}

    def test_valid_counts_are_vamps(self):
        for family, valid in VAMP_VALID.items():
            self.assertEqual(sum(self.verdicts(family).values()), valid, family)

if __name__ == "__main__":
    unittest.main()
