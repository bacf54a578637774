//! The arm's reach from its shoulder, computed without sampling, and the cheap verdict "point P
//! is out of reach: distance d from the shoulder, reach r" that planning and motion call.
//!
//! - The **shoulder** is the point of joint 1's axis nearest joint 2's axis: `(0, 0, d1)` for
//!   the paper's arm (joint 2's origin). It does not move as joint 1 turns.
//! - **UR-type arms** (see `ur_geometry`) get the exact reach of the tool point: with joints 2-4
//!   parallel, joint 4's origin sweeps an annulus of radius up to `R = |a2| + |a3|` in the arm
//!   plane, and the wrist adds an offset `v(θ5, θ6)` whose in-plane part can point anywhere, so
//!   the reach is `max over θ5, θ6 of √((R + |v_in|)² + (d4 + v_out)²)` (a 2-D maximisation:
//!   grid, then pattern search). Exact for joint ranges of at least 2π, an upper bound otherwise.
//!   For the paper's arm it is 643.8 mm; a 30,000-sample Monte Carlo sweep gets within a few
//!   tenths of a millimetre of it from below (see the README).
//! - **Any other arm** gets an upper bound: the distance from the shoulder to joint 2's frame
//!   origin plus the sum of `|a| + |d|` of the later rows plus the tool offset. It is sound
//!   (a point beyond it is surely unreachable) but loose: 788 mm for the paper's arm.

use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

use crate::kinematics::ik::ur_geometry::UrGeometry;
use crate::kinematics::robot::arm::{ArmSpec, DhConvention};
use crate::kinematics::robot::fk::DhChain;
use crate::kinematics::robot::frame::Frame;
use crate::math::{Real, TAU, Vec3};

/// How the reach was obtained.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, ToSchema)]
#[serde(rename_all = "snake_case")]
pub enum ReachKind {
    /// The exact maximum distance of the tool point from the shoulder (UR-type arms).
    Exact,
    /// An upper bound: the sum of the link lengths beyond the shoulder (other arms).
    LinkSumBound,
}

/// Whether a point lies within the arm's reach sphere around the shoulder.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct ReachVerdict {
    /// The point (mm).
    pub point: [Real; 3],
    /// The shoulder (mm).
    pub shoulder: [Real; 3],
    /// Distance from the shoulder to the point (mm).
    pub distance_mm: Real,
    /// The reach from the shoulder (mm).
    pub reach_mm: Real,
    /// How `reach_mm` was obtained.
    pub reach_kind: ReachKind,
    /// `distance_mm ≤ reach_mm`. `false` means surely unreachable; `true` only means the reach
    /// sphere does not rule the point out (orientation or the inner workspace still may).
    pub within_reach: bool,
    /// One sentence with the numbers.
    pub message: String,
}

/// An arm's shoulder and reach, computed once; [`ReachModel::check`] then costs nanoseconds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReachModel {
    shoulder: Vec3,
    reach: Real,
    kind: ReachKind,
}

impl ReachModel {
    /// The model of a validated arm (tool point included).
    pub fn new(arm: &ArmSpec) -> Self {
        let (shoulder, axis2_origin, first_free_row) = shoulder_of(arm);
        let tool = arm.tool.map_or_else(Vec3::zeros, |t| Vec3::from(t.position));
        match UrGeometry::detect(arm) {
            Ok(g) => Self { shoulder, reach: ur_reach(&g, &tool), kind: ReachKind::Exact },
            Err(_) => {
                let links: Real = arm.dh.iter().skip(first_free_row).map(|r| r.a.abs() + r.d.abs()).sum();
                let reach = (axis2_origin - shoulder).norm() + links + tool.norm();
                Self { shoulder, reach, kind: ReachKind::LinkSumBound }
            }
        }
    }

    /// The shoulder (mm).
    pub fn shoulder(&self) -> [Real; 3] {
        self.shoulder.into()
    }

    /// The reach from the shoulder (mm).
    pub fn reach(&self) -> Real {
        self.reach
    }

    /// How the reach was obtained.
    pub fn kind(&self) -> ReachKind {
        self.kind
    }

    /// Distance of `point` (mm) from the shoulder.
    pub fn distance(&self, point: [Real; 3]) -> Real {
        (Vec3::from(point) - self.shoulder).norm()
    }

    /// The verdict for `point` (mm).
    pub fn check(&self, point: [Real; 3]) -> ReachVerdict {
        let distance = self.distance(point);
        let within = distance <= self.reach;
        let [x, y, z] = point;
        let [sx, sy, sz] = self.shoulder();
        let message = if within {
            format!(
                "point ({x:.1}, {y:.1}, {z:.1}) is {distance:.1} mm from the shoulder ({sx:.1}, {sy:.1}, {sz:.1}), \
                 within the reach {:.1} mm",
                self.reach
            )
        } else {
            format!(
                "point ({x:.1}, {y:.1}, {z:.1}) is out of reach: {distance:.1} mm from the shoulder \
                 ({sx:.1}, {sy:.1}, {sz:.1}), reach {:.1} mm",
                self.reach
            )
        };
        ReachVerdict {
            point,
            shoulder: self.shoulder(),
            distance_mm: distance,
            reach_mm: self.reach,
            reach_kind: self.kind,
            within_reach: within,
            message,
        }
    }
}

/// The verdict for `point` (mm) on `arm`; builds a [`ReachModel`] (about 10 µs for a UR-type
/// arm without tool, 0.2 ms with one): keep the model when checking many points.
pub fn reach_check(arm: &ArmSpec, point: [Real; 3]) -> ReachVerdict {
    ReachModel::new(arm).check(point)
}

/// The shoulder, the origin of the frame on joint 2's axis (both mm, at q = 0) and the first
/// D-H row beyond that frame.
fn shoulder_of(arm: &ArmSpec) -> (Vec3, Vec3, usize) {
    let chain = DhChain::new(arm);
    let n = chain.dof();
    let mut frames = vec![Frame::identity(); n + 1];
    chain.frames_into(&vec![0.0; n], &mut frames);
    let (first, second) = match arm.convention {
        DhConvention::Standard => (0, 1),
        DhConvention::Modified => (1.min(n), 2.min(n)),
    };
    let (p1, d1) = (frames[first].origin, Vec3::from(frames[first].rotation.column(2)));
    if n < 2 {
        return (p1, frames[second].origin, second);
    }
    let (p2, d2) = (frames[second].origin, Vec3::from(frames[second].rotation.column(2)));
    let (b, w) = (d1.dot(&d2), p2 - p1);
    let denom = 1.0 - b * b;
    let t = if denom < 1e-12 { w.dot(&d1) } else { (w.dot(&d1) - b * w.dot(&d2)) / denom };
    (p1 + d1 * t, p2, second)
}

/// The exact reach of the tool point `tool` (mm, flange frame) from the shoulder of a UR arm.
fn ur_reach(g: &UrGeometry, tool: &Vec3) -> Real {
    let r = g.elbow_reach();
    let f = |t5: Real, t6: Real| {
        let (s5, c5) = t5.sin_cos();
        let (s6, c6) = t6.sin_cos();
        let (wx, wy, wz) = (c6 * tool.x - s6 * tool.y, s6 * tool.x + c6 * tool.y, g.d6 + tool.z);
        let v_out = s5 * wx + c5 * wz;
        let v_in = (c5 * wx - s5 * wz).hypot(g.d5 - wy);
        (r + v_in).powi(2) + (g.d4 + v_out).powi(2)
    };
    let free_wrist3 = tool.x.hypot(tool.y) > 1e-12;
    let (n5, n6) = if free_wrist3 { (120, 120) } else { (360, 1) };
    let (h5, h6) = (TAU / n5 as Real, TAU / n6 as Real);
    let mut grid: Vec<(Real, Real, Real)> = Vec::with_capacity(n5 * n6);
    for i in 0..n5 {
        for j in 0..n6 {
            let (a, b) = (i as Real * h5, j as Real * h6);
            grid.push((f(a, b), a, b));
        }
    }
    grid.sort_by(|x, y| y.0.total_cmp(&x.0));
    let mut best = 0.0_f64;
    for &(mut v, mut a, mut b) in grid.iter().take(4) {
        let mut h = h5;
        while h > 1e-12 {
            let moves = [(h, 0.0), (-h, 0.0), (0.0, h), (0.0, -h)];
            let step = moves
                .iter()
                .filter(|m| free_wrist3 || m.1 == 0.0)
                .map(|&(da, db)| (f(a + da, b + db), da, db))
                .max_by(|x, y| x.0.total_cmp(&y.0));
            match step {
                Some((fv, da, db)) if fv > v => (v, a, b) = (fv, a + da, b + db),
                _ => h *= 0.5,
            }
        }
        best = best.max(v);
    }
    best.sqrt() + 1e-9
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_shoulder_is_joint_two_origin() {
        let m = ReachModel::new(&ArmSpec::paper());
        let s = m.shoulder();
        assert!((s[0]).abs() < 1e-12 && (s[1]).abs() < 1e-12 && (s[2] - 144.0).abs() < 1e-12, "{s:?}");
        assert_eq!(m.kind(), ReachKind::Exact);
    }

    /// The UR reach, checked by hand: with no tool the wrist offset is `v_out = d6 cos θ5`,
    /// `v_in = √(d5² + d6² sin² θ5)`; a fine 1-D scan of that formula gives the same maximum.
    #[test]
    fn exact_reach_matches_a_fine_scan_of_the_wrist_formula() {
        let reach = ReachModel::new(&ArmSpec::paper()).reach();
        let scan = (0..200_000)
            .map(|i| {
                let t = i as Real * TAU / 200_000.0;
                let v_in = (114.0_f64.powi(2) + (68.0 * t.sin()).powi(2)).sqrt();
                ((500.0 + v_in).powi(2) + (106.0 + 68.0 * t.cos()).powi(2)).sqrt()
            })
            .fold(0.0, Real::max);
        assert!((reach - scan).abs() < 1e-6, "{reach} vs {scan}");
        assert!((reach - 643.8).abs() < 0.1, "{reach}");
    }

    #[test]
    fn paper_goal_is_out_of_reach_and_start_within() {
        let m = ReachModel::new(&ArmSpec::paper());
        let goal = m.check([350.0, 360.0, 630.0]);
        assert!(!goal.within_reach);
        assert!((goal.distance_mm - 698.8).abs() < 0.05, "{}", goal.distance_mm);
        assert!(goal.message.contains("out of reach"));
        assert!(m.check([-400.0, 300.0, 300.0]).within_reach);
    }

    #[test]
    fn non_ur_arm_gets_the_link_sum_bound() {
        let mut arm = ArmSpec::paper();
        arm.dh[3].a = 10.0;
        let m = ReachModel::new(&arm);
        assert_eq!(m.kind(), ReachKind::LinkSumBound);
        assert!((m.reach() - (264.0 + 236.0 + 10.0 + 106.0 + 114.0 + 68.0)).abs() < 1e-9, "{}", m.reach());
    }
}
