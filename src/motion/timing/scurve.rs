//! The time-optimal rest-to-rest motion of one coordinate under velocity, acceleration and jerk
//! bounds: the symmetric seven-phase "S-curve" (jerk `+J, 0, −J, 0, −J, 0, +J`).
//!
//! For a distance `D` with bounds `V`, `A`, `J`, the acceleration phase lasts `T_a = 2 t_j + t_a`
//! (jerk time `t_j`, constant-acceleration time `t_a`) and covers `v_p T_a / 2` at peak speed
//! `v_p`; the deceleration mirrors it and the cruise covers the rest:
//! - `V` reached (`V T_a(V) ≤ D`): `t_j = A/J`, `t_a = V/A − A/J` when `V J ≥ A²`, else
//!   `t_j = √(V/J)`, `t_a = 0`; cruise `t_v = D/V − T_a`.
//! - `V` not reached, `A` reached: `v_p² + v_p A²/J − A D = 0`, `t_j = A/J`, `t_a = v_p/A − A/J`.
//! - neither: `v_p = (D √J / 2)^{2/3}`, `t_j = √(v_p/J)`, `t_a = 0`.
//!
//! Each phase is bang-bang in the highest bounded derivative, which is the minimum-time
//! rest-to-rest solution for a double/triple integrator with symmetric box bounds.

use crate::math::Real;

/// A rest-to-rest S-curve over `distance`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SCurve {
    /// Distance travelled (path units).
    pub distance: Real,
    /// Jerk bound used (units/s³).
    pub jerk: Real,
    /// Jerk phase length `t_j` (s).
    pub tj: Real,
    /// Constant-acceleration phase length `t_a` (s).
    pub ta: Real,
    /// Cruise length `t_v` (s).
    pub tv: Real,
    /// Peak speed `v_p` (units/s).
    pub peak_velocity: Real,
}

impl SCurve {
    /// The time-optimal rest-to-rest profile over `distance ≥ 0` under `vmax`, `amax`, `jmax`
    /// (all positive and finite).
    pub fn rest_to_rest(distance: Real, vmax: Real, amax: Real, jmax: Real) -> Self {
        let zero = Self { distance, jerk: jmax, tj: 0.0, ta: 0.0, tv: 0.0, peak_velocity: 0.0 };
        if distance <= 0.0 {
            return zero;
        }
        // Reaching `V`.
        let (tj, ta) = if vmax * jmax >= amax * amax {
            (amax / jmax, vmax / amax - amax / jmax)
        } else {
            ((vmax / jmax).sqrt(), 0.0)
        };
        let accel = 2.0 * tj + ta;
        if vmax * accel <= distance {
            return Self { tj, ta, tv: distance / vmax - accel, peak_velocity: vmax, ..zero };
        }
        // `V` not reached; with a constant-acceleration phase when `v_p ≥ A²/J`.
        let c = amax * amax / jmax;
        let vp = 0.5 * (-c + (c * c + 4.0 * amax * distance).sqrt());
        if vp >= c {
            return Self { tj: amax / jmax, ta: (vp / amax - amax / jmax).max(0.0), peak_velocity: vp, ..zero };
        }
        let vp = (0.5 * distance * jmax.sqrt()).powf(2.0 / 3.0);
        Self { tj: (vp / jmax).sqrt(), peak_velocity: vp, ..zero }
    }

    /// Length of the acceleration phase `T_a = 2 t_j + t_a` (s).
    fn accel_time(&self) -> Real {
        2.0 * self.tj + self.ta
    }

    /// Total duration `2 T_a + t_v` (s).
    pub fn duration(&self) -> Real {
        2.0 * self.accel_time() + self.tv
    }

    /// Peak acceleration `J t_j` (units/s²).
    pub fn peak_acceleration(&self) -> Real {
        self.jerk * self.tj
    }

    /// `(s, ṡ, s̈)` at `t ∈ [0, T/2]`, integrating the phases in closed form.
    fn first_half(&self, t: Real) -> (Real, Real, Real) {
        let (j, tj, ta, ap) = (self.jerk, self.tj, self.ta, self.peak_acceleration());
        let (v1, s1) = (0.5 * j * tj * tj, j * tj.powi(3) / 6.0);
        if t <= tj {
            return (j * t.powi(3) / 6.0, 0.5 * j * t * t, j * t);
        }
        if t <= tj + ta {
            let tau = t - tj;
            return (s1 + v1 * tau + 0.5 * ap * tau * tau, v1 + ap * tau, ap);
        }
        let accel = self.accel_time();
        if t <= accel {
            let (v2, s2) = (v1 + ap * ta, s1 + v1 * ta + 0.5 * ap * ta * ta);
            let tau = t - tj - ta;
            let s = s2 + v2 * tau + 0.5 * ap * tau * tau - j * tau.powi(3) / 6.0;
            return (s, v2 + ap * tau - 0.5 * j * tau * tau, ap - j * tau);
        }
        let vp = self.peak_velocity;
        (0.5 * vp * accel + vp * (t - accel), vp, 0.0)
    }

    /// `(s, ṡ, s̈)` at time `t` (s), clamped to `[0, T]`; the second half mirrors the first,
    /// `s(T − τ) = D − s(τ)`.
    pub fn state(&self, t: Real) -> (Real, Real, Real) {
        let total = self.duration();
        let t = t.clamp(0.0, total);
        if t <= 0.5 * total {
            self.first_half(t)
        } else {
            let (s, v, a) = self.first_half(total - t);
            (self.distance - s, v, -a)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Integrates the seven jerk phases `+J, 0, −J, 0, −J, 0, +J` step by step (constant jerk
    /// per step), as an independent check of the closed forms; returns `(s, ṡ, s̈)` at the end
    /// of every phase.
    fn integrate(c: &SCurve, steps: usize) -> Vec<(Real, Real, Real)> {
        let phases = [c.tj, c.ta, c.tj, c.tv, c.tj, c.ta, c.tj];
        let jerks = [c.jerk, 0.0, -c.jerk, 0.0, -c.jerk, 0.0, c.jerk];
        let (mut s, mut v, mut a) = (0.0, 0.0, 0.0);
        let mut ends = Vec::new();
        for (&len, &j) in phases.iter().zip(&jerks) {
            let h = len / steps as Real;
            for _ in 0..steps {
                s += v * h + 0.5 * a * h * h + j * h * h * h / 6.0;
                v += a * h + 0.5 * j * h * h;
                a += j * h;
            }
            ends.push((s, v, a));
        }
        ends
    }

    #[test]
    fn each_case_covers_the_distance_within_its_bounds() {
        // (distance, V, A, J): cruise with full A, cruise without full A, full A only, jerk only.
        for (d, v, a, j) in
            [(10.0, 2.0, 4.0, 20.0), (10.0, 1.0, 4.0, 4.0), (1.0, 5.0, 2.0, 40.0), (0.01, 5.0, 20.0, 10.0)]
        {
            let c = SCurve::rest_to_rest(d, v, a, j);
            assert!(c.peak_velocity <= v * (1.0 + 1e-12) && c.peak_acceleration() <= a * (1.0 + 1e-12));
            let (s, ds, dds) = c.state(c.duration());
            assert!((s - d).abs() < 1e-12 && ds.abs() < 1e-12 && dds.abs() < 1e-12, "{d}: {s} {ds} {dds}");
            let (mid, _, _) = c.state(0.5 * c.duration());
            assert!((mid - 0.5 * d).abs() < 1e-9 * d, "{d}: middle {mid}");
            let mut t = 0.0;
            let phases = [c.tj, c.ta, c.tj, c.tv, c.tj, c.ta, c.tj];
            for ((s, ds, dds), len) in integrate(&c, 1000).into_iter().zip(phases) {
                t += len;
                let (s2, ds2, dds2) = c.state(t);
                let close = (s - s2).abs() < 1e-9 * d && (ds - ds2).abs() < 1e-9 * v && (dds - dds2).abs() < 1e-9 * a;
                assert!(close, "{d} at {t}: integrated {s} {ds} {dds}, closed form {s2} {ds2} {dds2}");
            }
        }
    }

    #[test]
    fn hand_values() {
        // D = 10, V = 2, A = 4, J = 20: t_j = 0.2, t_a = 0.3, T_a = 0.7, t_v = 5 − 0.7, T = 5.7 s.
        let c = SCurve::rest_to_rest(10.0, 2.0, 4.0, 20.0);
        assert!((c.duration() - 5.7).abs() < 1e-12, "{}", c.duration());
        // Jerk only: v_p = J t_j², D = v_p · 2 t_j = 2 J t_j³ → with J = 1, D = 2: t_j = 1, T = 4 s.
        let c = SCurve::rest_to_rest(2.0, 100.0, 100.0, 1.0);
        assert!((c.duration() - 4.0).abs() < 1e-12, "{}", c.duration());
    }
}
