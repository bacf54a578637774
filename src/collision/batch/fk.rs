//! Forward kinematics of every moving frame for `L` configurations at once, lane by lane, in
//! `f32`: `F_i = F_{i−1} · O_i · motion_i(v_i)`, the same product as
//! [`crate::kinematics::KinematicChain::frames_into`], with turns about ±x, ±y, ±z as column
//! mixes and a general axis by Rodrigues' formula.

use super::lanes::{Lanes, mix, mul_add, scale, sin_cos};
use super::layout::{LaneBall, LaneJoint, Turn};

/// A moving frame in lanes: rotation by `[row][column]`, origin (mm).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LaneFrame<const L: usize> {
    /// Rotation, `r[row][column]`.
    pub r: [[Lanes<L>; 3]; 3],
    /// Origin (mm).
    pub o: [Lanes<L>; 3],
}

impl<const L: usize> LaneFrame<L> {
    /// The world frame in every lane.
    pub fn identity() -> Self {
        let r = std::array::from_fn(|i| std::array::from_fn(|j| [if i == j { 1.0 } else { 0.0 }; L]));
        Self { r, o: [[0.0; L]; 3] }
    }

    /// World centre of `ball` carried by this frame (mm).
    #[inline(always)]
    pub fn place(&self, ball: &LaneBall) -> [Lanes<L>; 3] {
        let c = ball.center;
        // Plain loops: `std::array::from_fn` here is not inlined, and costs more than the sums.
        let mut out = [[0.0; L]; 3];
        for i in 0..3 {
            let r = &self.r[i];
            for k in 0..L {
                out[i][k] = r[0][k] * c[0] + r[1][k] * c[1] + r[2][k] * c[2] + self.o[i][k];
            }
        }
        out
    }
}

/// Column `j` of `r`.
#[inline(always)]
fn column<const L: usize>(r: &[[Lanes<L>; 3]; 3], j: usize) -> [Lanes<L>; 3] {
    [r[0][j], r[1][j], r[2][j]]
}

/// Writes column `j` of `r`.
#[inline(always)]
fn set_column<const L: usize>(r: &mut [[Lanes<L>; 3]; 3], j: usize, c: [Lanes<L>; 3]) {
    for (row, v) in r.iter_mut().zip(c) {
        row[j] = v;
    }
}

/// `a · s + b · c` per component of two columns.
#[inline(always)]
fn mix_columns<const L: usize>(a: &[Lanes<L>; 3], s: &Lanes<L>, b: &[Lanes<L>; 3], c: &Lanes<L>) -> [Lanes<L>; 3] {
    [mix(&a[0], s, &b[0], c), mix(&a[1], s, &b[1], c), mix(&a[2], s, &b[2], c)]
}

/// The frame after `joint` at positions `v` (rad or m), from the previous frame `p`.
#[inline(always)]
pub fn apply<const L: usize>(p: &LaneFrame<L>, joint: &LaneJoint, v: &Lanes<L>) -> LaneFrame<L> {
    let m = &joint.rotation;
    let t = &joint.translation;
    let mut r = [[[0.0; L]; 3]; 3];
    let mut o = [[0.0; L]; 3];
    for i in 0..3 {
        let pr = &p.r[i];
        for j in 0..3 {
            for k in 0..L {
                r[i][j][k] = pr[0][k] * m[0][j] + pr[1][k] * m[1][j] + pr[2][k] * m[2][j];
            }
        }
        for k in 0..L {
            o[i][k] = pr[0][k] * t[0] + pr[1][k] * t[1] + pr[2][k] * t[2] + p.o[i][k];
        }
    }
    match joint.turn {
        Turn::Slide(axis) => {
            for i in 0..3 {
                for k in 0..L {
                    let d = r[i][0][k] * axis[0] + r[i][1][k] * axis[1] + r[i][2][k] * axis[2];
                    o[i][k] += d * v[k];
                }
            }
        }
        Turn::X(sign) | Turn::Y(sign) | Turn::Z(sign) => {
            let (s, c) = sin_cos(v);
            let s = scale(&s, sign);
            let ns = scale(&s, -1.0);
            // The two columns the turn mixes: about z, x' = c x + s y and y' = c y − s x.
            let (a, b) = match joint.turn {
                Turn::X(_) => (1, 2),
                Turn::Y(_) => (2, 0),
                _ => (0, 1),
            };
            let (ca, cb) = (column(&r, a), column(&r, b));
            set_column(&mut r, a, mix_columns(&ca, &c, &cb, &s));
            set_column(&mut r, b, mix_columns(&cb, &c, &ca, &ns));
        }
        Turn::Axis(k) => {
            let (s, c) = sin_cos(v);
            // Rodrigues: M = c I + s [k]× + (1 − c) k kᵀ.
            let cross = [[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]];
            let mut mm = [[[0.0; L]; 3]; 3];
            for i in 0..3 {
                for j in 0..3 {
                    let diag = if i == j { 1.0 } else { 0.0 };
                    let kk = k[i] * k[j];
                    for l in 0..L {
                        mm[i][j][l] = c[l] * diag + s[l] * cross[i][j] + (1.0 - c[l]) * kk;
                    }
                }
            }
            let a = r;
            for i in 0..3 {
                for j in 0..3 {
                    for l in 0..L {
                        r[i][j][l] = a[i][0][l] * mm[0][j][l] + a[i][1][l] * mm[1][j][l] + a[i][2][l] * mm[2][j][l];
                    }
                }
            }
        }
    }
    LaneFrame { r, o }
}

/// Every moving frame (world first) for the configurations `q` (`q[var]` holds one lane per
/// configuration) into `out`, which holds one frame per chain joint plus one.
#[inline(always)]
pub fn frames_into<const L: usize>(joints: &[LaneJoint], q: &[Lanes<L>], out: &mut [LaneFrame<L>]) {
    out[0] = LaneFrame::identity();
    for (i, j) in joints.iter().enumerate() {
        let v = mul_add(&q[j.var], j.scale, &[j.offset; L]);
        out[i + 1] = apply(&out[i], j, &v);
    }
}
