//! Joint angles modulo 2π: the `±2π` variants of a solution that fit the joint limits, and the
//! distance used to rank solutions against a seed.

use crate::kinematics::robot::arm::JointLimit;
use crate::math::{Real, TAU};

/// The variant `q + 2πk` within `limit` nearest to `reference` (rad), or `None` when no
/// variant fits. A tolerance of 1e-12 rad absorbs round-off at the limits.
#[inline]
pub fn nearest_variant(q: Real, limit: &JointLimit, reference: Real) -> Option<Real> {
    const EPS: Real = 1e-12;
    const INV_TAU: Real = 1.0 / TAU;
    if q >= limit.min && q <= limit.max && (q - reference).abs() <= crate::math::PI {
        return Some(q);
    }
    let k_lo = ((limit.min - EPS - q) * INV_TAU).ceil();
    let k_hi = ((limit.max + EPS - q) * INV_TAU).floor();
    if k_lo > k_hi {
        return None;
    }
    let k = ((reference - q) * INV_TAU).round().clamp(k_lo, k_hi);
    Some((q + TAU * k).clamp(limit.min, limit.max))
}

/// Shifts every joint of `q` by multiples of 2π to the in-limit variant nearest `reference`
/// (rad). Returns `false`, leaving `q` partly shifted, when some joint has no such variant.
pub fn fit_to_limits(q: &mut [Real], limits: &[JointLimit], reference: &[Real]) -> bool {
    for ((qi, limit), &r) in q.iter_mut().zip(limits).zip(reference) {
        match nearest_variant(*qi, limit, r) {
            Some(v) => *qi = v,
            None => return false,
        }
    }
    true
}

/// The middle of every joint range (rad): the reference when no seed is given; 0 for an
/// unbounded range.
pub fn mid_range(limits: &[JointLimit]) -> Vec<Real> {
    limits
        .iter()
        .map(|l| {
            let mid = 0.5 * (l.min + l.max);
            if mid.is_finite() { mid } else { 0.0_f64.clamp(l.min, l.max) }
        })
        .collect()
}

/// Squared Euclidean distance between two joint vectors (rad²).
#[inline]
pub fn distance_squared(a: &[Real], b: &[Real]) -> Real {
    a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum()
}

/// Every variant `q + 2πk` of each joint that fits its limit (rad), combined over the joints:
/// the full set of equivalent configurations, in no particular order. Stops at `max` entries.
pub fn all_variants(q: &[Real], limits: &[JointLimit], max: usize) -> Vec<Vec<Real>> {
    const EPS: Real = 1e-12;
    let per_joint: Vec<Vec<Real>> = q
        .iter()
        .zip(limits)
        .map(|(&qi, l)| {
            let k_lo = ((l.min - EPS - qi) / TAU).ceil() as i64;
            let k_hi = ((l.max + EPS - qi) / TAU).floor() as i64;
            (k_lo..=k_hi).map(|k| (qi + TAU * k as Real).clamp(l.min, l.max)).collect()
        })
        .collect();
    let mut out: Vec<Vec<Real>> = vec![Vec::with_capacity(q.len())];
    for options in &per_joint {
        let mut next = Vec::with_capacity((out.len() * options.len()).min(max));
        'grow: for prefix in &out {
            for &v in options {
                if next.len() == max {
                    break 'grow;
                }
                let mut row = prefix.clone();
                row.push(v);
                next.push(row);
            }
        }
        out = next;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn all_variants_enumerates_every_in_limit_combination() {
        let limits = [FULL, JointLimit { min: -0.5, max: 0.5 }];
        let v = all_variants(&[1.0, 0.2], &limits, 100);
        assert_eq!(v.len(), 2, "{v:?}");
        assert!(v.iter().any(|q| (q[0] - (1.0 - TAU)).abs() < 1e-12 && (q[1] - 0.2).abs() < 1e-12));
        assert_eq!(all_variants(&[1.0, 2.0], &[FULL, FULL], 3).len(), 3);
    }

    const FULL: JointLimit = JointLimit { min: -TAU, max: TAU };

    #[test]
    fn picks_the_variant_nearest_the_reference() {
        let v = nearest_variant(3.0, &FULL, -3.0).expect("fits");
        assert!((v - (3.0 - TAU)).abs() < 1e-12);
        assert_eq!(nearest_variant(3.0, &FULL, 3.5), Some(3.0));
    }

    #[test]
    fn drops_angles_no_variant_of_which_fits() {
        let narrow = JointLimit { min: -0.5, max: 0.5 };
        assert_eq!(nearest_variant(1.0, &narrow, 0.0), None);
        let v = nearest_variant(TAU + 0.2, &narrow, 0.0).expect("0.2 fits");
        assert!((v - 0.2).abs() < 1e-12);
    }

    #[test]
    fn reference_beyond_the_limits_clamps_to_the_nearest_fitting_variant() {
        let v = nearest_variant(0.0, &FULL, 100.0).expect("fits");
        assert!((v - TAU).abs() < 1e-12);
    }
}
