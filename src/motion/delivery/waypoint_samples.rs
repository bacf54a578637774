//! The samples of a trajectory nearest the waypoints of the joint path it times: the compact
//! answer (`"trajectory": "waypoints"`) keeps only these.
//!
//! Waypoint `i` of the path lies at the fraction `s_i` of the path's joint-space length; the
//! trajectory's sample `k` at the fraction `σ_k` of the length its samples trace. The sample
//! kept for waypoint `i` is the one nearest to it (Euclidean, rad) among the samples whose
//! `σ_k` lies between the midpoints `(s_{i-1} + s_i)/2` and `(s_i + s_{i+1})/2`: on a timing
//! that stops at the waypoints it is the stop (exactly, when the stop is on the `dt` grid); on
//! a blended one the sample closest to the corner the blend cuts.

use crate::math::Real;
use crate::motion::trajectory::Samples;

fn distance(a: &[Real], b: &[Real]) -> Real {
    a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum::<Real>().sqrt()
}

/// Fractions (0 to 1) of the cumulative length along `points` (rad); all 0 for no length.
fn length_fractions<'a>(points: impl Iterator<Item = &'a [Real]>) -> Vec<Real> {
    let mut cumulative = Vec::new();
    let mut previous: Option<&[Real]> = None;
    let mut total = 0.0;
    for q in points {
        total += previous.map_or(0.0, |p| distance(p, q));
        cumulative.push(total);
        previous = Some(q);
    }
    if total > 0.0 {
        cumulative.iter_mut().for_each(|s| *s /= total);
    }
    cumulative
}

/// Indices (ascending, distinct) of the samples of `points` kept for the waypoints `joints`
/// (rad): the first and last sample always, and per inner waypoint the nearest sample in its
/// stretch (see the module doc).
pub fn waypoint_samples(points: &Samples, joints: &[Vec<Real>]) -> Vec<usize> {
    let Some(last) = points.len().checked_sub(1) else { return Vec::new() };
    let sigma = length_fractions(points.iter().map(|p| p.positions));
    let s = length_fractions(joints.iter().map(Vec::as_slice));
    let mut kept = vec![0];
    for i in 1..joints.len().saturating_sub(1) {
        let (lo, hi) = ((s[i - 1] + s[i]) / 2.0, (s[i] + s[i + 1]) / 2.0);
        let nearest = points
            .iter()
            .enumerate()
            .filter(|(k, _)| (lo..=hi).contains(&sigma[*k]))
            .map(|(k, p)| (k, distance(p.positions, &joints[i])))
            .min_by(|a, b| a.1.total_cmp(&b.1));
        if let Some((k, _)) = nearest {
            kept.push(k);
        }
    }
    kept.push(last);
    kept.sort_unstable();
    kept.dedup();
    kept
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::motion::TrajectoryPoint;

    #[test]
    fn a_polyline_sampled_through_its_corner_keeps_the_corner() {
        let corner = [1.0, 0.0];
        let joints = vec![vec![0.0, 0.0], corner.to_vec(), vec![1.0, 2.0]];
        let along = |u: Real| if u <= 1.0 { [u, 0.0] } else { [1.0, 2.0 * (u - 1.0)] };
        let points: Vec<TrajectoryPoint> =
            (0..=20).map(|k| TrajectoryPoint::at_rest(k as Real, &along(k as Real / 10.0))).collect();
        let samples = Samples::from_points(&points).expect("one joint count");
        assert_eq!(waypoint_samples(&samples, &joints), vec![0, 10, 20]);
    }
}
