//! A trajectory in the formats cell controllers read: CSV (one row per sample) and a URScript
//! program that plays the samples with one `servoj` per sample.

use std::fmt::Write;

use crate::math::Real;
use crate::motion::Trajectory;

/// `servoj` look-ahead time (s): UR's range is 0.03-0.2; 0.1 smooths without lagging much.
pub const SERVOJ_LOOKAHEAD: Real = 0.1;
/// `servoj` proportional gain: UR's range is 100-2000; 300 is UR's default.
pub const SERVOJ_GAIN: u32 = 300;

/// The sample period (s): the spacing of the first two samples (every sample is on one grid).
pub fn sample_period(trajectory: &Trajectory) -> Real {
    match (trajectory.points.get(0), trajectory.points.get(1)) {
        (Some(a), Some(b)) => b.time_from_start - a.time_from_start,
        _ => 0.0,
    }
}

/// CSV: a header `time,<joint>_pos…,<joint>_vel…,<joint>_acc…`, then one row per sample
/// (s, rad, rad/s, rad/s²), numbers in Rust's shortest round-trip form.
pub fn to_csv(trajectory: &Trajectory) -> String {
    let names = &trajectory.joint_names;
    let mut out = String::from("time");
    for suffix in ["pos", "vel", "acc"] {
        for n in names {
            let _ = write!(out, ",{n}_{suffix}");
        }
    }
    out.push('\n');
    for p in &trajectory.points {
        let _ = write!(out, "{}", p.time_from_start);
        for v in p.positions.iter().chain(p.velocities).chain(p.accelerations) {
            let _ = write!(out, ",{v}");
        }
        out.push('\n');
    }
    out
}

fn list(values: &[Real]) -> String {
    let parts: Vec<String> = values.iter().map(|v| format!("{v:.9}")).collect();
    format!("[{}]", parts.join(", "))
}

/// A URScript program: `movej` to the first sample, then one
/// `servoj(q, 0, 0, dt, SERVOJ_LOOKAHEAD, SERVOJ_GAIN)` per further sample, `dt` the
/// trajectory's period (each call blocks for `dt`), then `stopj`. Six joints (a UR arm) only.
pub fn to_urscript(trajectory: &Trajectory, program: &str) -> Result<String, String> {
    let dof = trajectory.joint_names.len();
    if dof != 6 {
        return Err(format!("URScript drives 6-joint UR arms; this trajectory has {dof} joints"));
    }
    let Some(first) = trajectory.points.first() else {
        return Err("the trajectory has no samples".into());
    };
    let dt = sample_period(trajectory);
    let mut out = String::new();
    let _ = writeln!(out, "def {program}():");
    let _ = writeln!(
        out,
        "  # {} samples every {dt} s ({} s); servoj lookahead {SERVOJ_LOOKAHEAD} s, gain {SERVOJ_GAIN}",
        trajectory.points.len(),
        trajectory.duration
    );
    let _ = writeln!(out, "  movej({}, a=1.0, v=0.5)", list(first.positions));
    for p in trajectory.points.iter().skip(1) {
        let _ = writeln!(out, "  servoj({}, 0, 0, {dt}, {SERVOJ_LOOKAHEAD}, {SERVOJ_GAIN})", list(p.positions));
    }
    let _ = writeln!(out, "  stopj(2.0)");
    let _ = writeln!(out, "end");
    let _ = writeln!(out, "{program}()");
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::motion::TrajectoryPoint;
    use crate::motion::trajectory::Samples;

    fn two_samples(dof: usize) -> Trajectory {
        let point = |t: Real, q: Real| TrajectoryPoint {
            time_from_start: t,
            positions: vec![q; dof],
            velocities: vec![0.0; dof],
            accelerations: vec![0.0; dof],
        };
        Trajectory {
            joint_names: (1..=dof).map(|i| format!("j{i}")).collect(),
            points: Samples::from_points(&[point(0.0, 0.0), point(0.008, 0.25)]).expect("one joint count"),
            duration: 0.008,
            min_clearance: Some(1.0),
        }
    }

    #[test]
    fn csv_has_a_header_and_one_row_per_sample_that_reads_back() {
        let csv = to_csv(&two_samples(2));
        let lines: Vec<&str> = csv.lines().collect();
        assert_eq!(lines[0], "time,j1_pos,j2_pos,j1_vel,j2_vel,j1_acc,j2_acc");
        assert_eq!(lines.len(), 3);
        let row: Vec<Real> = lines[2].split(',').map(|x| x.parse().expect("number")).collect();
        assert_eq!(row, vec![0.008, 0.25, 0.25, 0.0, 0.0, 0.0, 0.0]);
    }

    #[test]
    fn urscript_has_one_servoj_per_sample_after_the_first() {
        let script = to_urscript(&two_samples(6), "eyrie").expect("six joints");
        assert_eq!(script.matches("servoj(").count(), 1);
        assert!(script.contains("servoj([0.250000000, 0.250000000, 0.250000000, 0.250000000, 0.250000000, 0.250000000], 0, 0, 0.008, 0.1, 300)"));
        assert!(to_urscript(&two_samples(2), "eyrie").is_err());
    }
}
