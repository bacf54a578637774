//! Dense checks of joint motions that skip the configurations a Lipschitz bound already
//! proves: written from the URDF's definition (joint origins, axes, the bodies' extents), not
//! from Eyrie's code.
//!
//! A revolute joint turning by `dθ` moves a point at distance `r` from its axis by at most
//! `r · |dθ|`; a prismatic joint moving by `dx` (m) moves every point downstream by `1000 · |dx|`
//! mm. A point of link `l` lies within `reach(j, l)` of joint `j`'s origin (the joint origins
//! between them, the prismatic travel, the body's extent in its frame), so along the straight
//! joint motion between two configurations `q0` and `q` no point moves more than
//! `Σ rate_j · |q_j − q0_j|`. A distance from a point to a fixed solid changes by at most that
//! much; a distance between two moving links by at most twice as much. So a margin `m0` measured
//! at `q0` proves a margin of at least `m0 − 2 Σ rate_j |q_j − q0_j|` at `q`.

use super::UrdfCheck;

/// Per joint of `joints` (in order), how fast it can move any point of the robot's bodies:
/// mm per rad for a revolute joint, mm per m for a prismatic one. `extension` bounds each
/// prismatic joint's travel (m, absolute, per joint of `joints`); `extent` is, per link of
/// `check`, the largest distance (mm) of its bodies' points from the link frame's origin.
pub fn joint_rates(check: &UrdfCheck, joints: &[&str], extension: &[f64], extent: &[f64]) -> Vec<f64> {
    let parent_joint: Vec<Option<usize>> =
        (0..check.links.len()).map(|l| check.joints.iter().position(|j| j.3 == l)).collect();
    let planned = |k: usize| joints.iter().position(|n| *n == check.joints[k].0);
    let mut rates = vec![0.0_f64; joints.len()];
    for (l, &own) in extent.iter().enumerate() {
        // Points of `l` lie within `reach` of the child frame of the joint `at` hangs from.
        let mut reach = own;
        let mut at = l;
        while let Some(k) = parent_joint[at] {
            let (_, kind, parent, _, origin, _) = &check.joints[k];
            if let Some(i) = planned(k) {
                if kind == "prismatic" {
                    rates[i] = rates[i].max(1000.0);
                    reach += 1000.0 * extension[i].abs();
                } else {
                    rates[i] = rates[i].max(reach);
                }
            }
            reach += origin.translation.vector.norm();
            at = *parent;
        }
    }
    rates
}

/// Per link of `check`, the largest distance (mm) of its spheres' surfaces from its frame.
pub fn sphere_extents(check: &UrdfCheck) -> Vec<f64> {
    check.spheres.iter().map(|s| s.iter().map(|(c, r)| c.norm() + r).fold(0.0, f64::max)).collect()
}

/// The largest absolute value (m) each prismatic joint of `joints` takes in `points`; 0 for
/// the revolute ones.
pub fn extensions(check: &UrdfCheck, joints: &[&str], points: &[&[f64]]) -> Vec<f64> {
    joints
        .iter()
        .enumerate()
        .map(|(i, name)| {
            let prismatic = check.joints.iter().any(|j| j.0 == *name && j.1 == "prismatic");
            if prismatic { points.iter().map(|q| q[i].abs()).fold(0.0, f64::max) } else { 0.0 }
        })
        .collect()
}

/// The last configuration measured and its margin, and what that proves elsewhere.
pub struct Proof {
    rates: Vec<f64>,
    last: Option<(Vec<f64>, f64)>,
    /// Configurations measured.
    pub measured: usize,
    /// Configurations proven without measuring.
    pub proven: usize,
}

impl Proof {
    /// A proof with the joint rates of [`joint_rates`].
    pub fn new(rates: Vec<f64>) -> Self {
        Self { rates, last: None, measured: 0, proven: 0 }
    }

    /// The margin at `q`, at least, from the last measured configuration (along the straight
    /// joint motion between them; `None` before any measurement).
    fn lower_bound(&self, q: &[f64]) -> Option<f64> {
        let (q0, m0) = self.last.as_ref()?;
        let moved: f64 = q.iter().zip(q0).zip(&self.rates).map(|((a, b), r)| r * (a - b).abs()).sum();
        Some(m0 - 2.0 * moved)
    }

    /// The margin at `q` (measured by `margin`), or `None` when the last measurement proves it
    /// at least `floor`. Every configuration must lie within the prismatic travel the rates
    /// were made for.
    pub fn margin_unless_above(&mut self, q: &[f64], floor: f64, margin: impl FnOnce(&[f64]) -> f64) -> Option<f64> {
        if self.lower_bound(q).is_some_and(|b| b >= floor) {
            self.proven += 1;
            return None;
        }
        let m = margin(q);
        self.measured += 1;
        self.last = Some((q.to_vec(), m));
        Some(m)
    }
}
