//! Jerk-limited motions through inner waypoints without stopping, checked independently: an FK
//! of the tests' own (tests/dh_support, the standard D-H product) and finite differences of the
//! returned positions. For a LIN motion (a dense IK subdivision of the line) and for a
//! multi-waypoint joint path: samples at exactly `k·dt`; velocity, acceleration and jerk limits
//! by the first, second and third differences of the positions; the acceleration continuous
//! (the reported accelerations change by at most `J dt` per sample); rest at both ends; no stop
//! in between (the finite-difference speed, once above 1e-3 of its peak, stays above it until
//! the end) for a LIN move and a gentle curve, fewer stops than inner waypoints with sharp
//! corners; LIN samples within 0.1 mm / 0.1 mrad of the line. Each duration is printed beside
//! the stop-at-every-waypoint timing's (`-- --nocapture`).

use eyrie::collision::model::CollisionModel;
use eyrie::kinematics::ArmSpec;
use eyrie::kinematics::JointBounds;
use eyrie::motion::Trajectory;
use eyrie::motion::delivery::deliver::deliver;
use eyrie::motion::timing::{TimingMethod, time_path_jerk};
use eyrie::optimize::RunControl;
use eyrie::pipeline::{Endpoint, JointRateLimits, Motion, PlanRequest, execute};
use nalgebra::{UnitQuaternion, Vector3};

use crate::dh_support;
use dh_support::fk;

const START: [f64; 6] = [0.3, -1.2, 1.4, -0.6, 1.1, 0.4];
const DT: f64 = 0.004;

/// The checks of the module doc on `traj` under limits `v`, `a`, `j` (rad/s, rad/s², rad/s³),
/// but the stops: how many times it stops between its ends.
fn assert_blended(
    name: &str,
    traj: &Trajectory,
    (v, a, j): (&[f64], &[f64], &[f64]),
    (start, goal): (&[f64], &[f64]),
) -> usize {
    let p = &traj.points.to_points();
    let n = p.len();
    assert!(n > 10, "{name}: {n} samples");
    let tol = |x: f64| x * (1.0 + 1e-6) + 1e-9;
    for (k, s) in p.iter().enumerate() {
        assert_eq!(s.time_from_start, k as f64 * DT, "{name}: sample {k} off the grid");
    }
    assert_eq!(traj.duration, (n - 1) as f64 * DT, "{name}: the last sample ends the duration");
    let q = |k: usize, i: usize| p[k].positions[i];
    for i in 0..v.len() {
        for k in 0..n - 1 {
            let d1 = (q(k + 1, i) - q(k, i)) / DT;
            assert!(d1.abs() <= tol(v[i]), "{name}: joint {i} velocity {d1} at sample {k}");
            let da = (p[k + 1].accelerations[i] - p[k].accelerations[i]).abs();
            assert!(da <= tol(j[i]) * DT, "{name}: joint {i} acceleration jumps by {da} at sample {k}");
        }
        for k in 0..n - 2 {
            let d2 = (q(k + 2, i) - 2.0 * q(k + 1, i) + q(k, i)) / (DT * DT);
            assert!(d2.abs() <= tol(a[i]), "{name}: joint {i} acceleration {d2} at sample {k}");
        }
        for k in 0..n - 3 {
            let d3 = (q(k + 3, i) - 3.0 * q(k + 2, i) + 3.0 * q(k + 1, i) - q(k, i)) / DT.powi(3);
            assert!(d3.abs() <= tol(j[i]), "{name}: joint {i} jerk {d3} at sample {k}");
        }
    }
    for (s, at) in [(&p[0], start), (&p[n - 1], goal)] {
        assert!(s.velocities.iter().chain(&s.accelerations).all(|x| *x == 0.0), "{name}: not at rest at an end");
        assert!(s.positions.iter().zip(at).all(|(x, y)| (x - y).abs() < 1e-9), "{name}: wrong end");
    }
    let speed: Vec<f64> =
        (0..n - 1).map(|k| (0..v.len()).map(|i| (q(k + 1, i) - q(k, i)).powi(2)).sum::<f64>().sqrt() / DT).collect();
    let floor = 1e-3 * speed.iter().copied().fold(0.0, f64::max);
    let first = speed.iter().position(|&s| s > floor).expect("moves");
    let last = speed.iter().rposition(|&s| s > floor).expect("moves");
    // Stops: maximal runs of samples at most `floor` between the first and last above it.
    (first..last).filter(|&k| speed[k] <= floor && speed[k - 1] > floor).count()
}

/// The duration (s) of the stop-at-every-waypoint timing of `joints` on the same clock.
fn stopping_duration(arm: &ArmSpec, joints: &[Vec<f64>], jerk: &[f64]) -> f64 {
    let timed =
        time_path_jerk(joints, &arm.max_velocity, &arm.max_acceleration, jerk, 1.0, 1.0, DT, 100_000).expect("timed");
    timed.sampled(arm.joint_names(), DT, 100_000).0.duration
}

#[test]
fn a_jerk_limited_lin_passes_its_subdivision_without_stopping_and_stays_on_the_line() {
    let arm = ArmSpec::paper();
    let jerk = vec![200.0; 6];
    let (p0, r0) = fk(&arm, &START);
    let turn = UnitQuaternion::from_axis_angle(&nalgebra::Unit::new_normalize(Vector3::new(1.0, 1.0, 0.0)), 0.2);
    let (p1, r1) = (p0 + Vector3::new(80.0, -60.0, 50.0), turn * r0);
    let c = r1.coords;
    let goal =
        Endpoint { position: Some([p1.x, p1.y, p1.z]), quaternion: Some([c.x, c.y, c.z, c.w]), ..Endpoint::default() };
    let request = PlanRequest {
        start: Some(Endpoint { joints: Some(START.to_vec()), ..Endpoint::default() }),
        goal: Some(goal),
        obstacles: Some(Vec::new()),
        motion: Motion::Lin,
        dt: DT,
        limits: Some(JointRateLimits { max_jerk: Some(jerk.clone()), ..JointRateLimits::default() }),
        ..PlanRequest::default()
    };
    let result = execute(&request, &mut RunControl::none()).expect("planned");
    let traj = result.trajectory.as_ref().expect("trajectory");
    let joints = result.path.joints.as_ref().expect("joints");
    assert!(joints.len() > 3, "a LIN has a subdivision: {} waypoints", joints.len());
    let goal_q = &traj.points.last().expect("a sample").positions.to_vec();
    let stops = assert_blended("lin", traj, (&arm.max_velocity, &arm.max_acceleration, &jerk), (&START, goal_q));
    assert_eq!(stops, 0, "a LIN move through its subdivision stops");
    let d = p1 - p0;
    for (k, s) in traj.points.iter().enumerate() {
        let (p, r) = fk(&arm, s.positions);
        let t = ((p - p0).dot(&d) / d.norm_squared()).clamp(0.0, 1.0);
        let dev = (p - (p0 + d * t)).norm();
        let ang = r0.slerp(&r1, t).angle_to(&r);
        assert!(dev <= 0.1 && ang <= 1e-4, "sample {k}: {dev} mm, {ang} rad off the line");
    }
    let (pe, re) = fk(&arm, goal_q);
    assert!((pe - p1).norm() < 1e-6 && re.angle_to(&r1) < 1e-6, "ends at the goal pose");
    let before = stopping_duration(&arm, joints, &jerk);
    eprintln!("LIN, {} waypoints: {:.3} s through them, {before:.3} s stopping at each", joints.len(), traj.duration);
    assert!(traj.duration < before, "no faster than stopping: {} s vs {before} s", traj.duration);
}

#[test]
fn a_jerk_limited_joint_path_passes_its_corners_without_stopping() {
    let mut arm = ArmSpec::paper();
    let jerk = vec![60.0; 6];
    arm.max_jerk = Some(jerk.clone());
    let model = CollisionModel::new(&arm, &[], 0.0);
    // Five waypoints on a gentle curve (corners of 10-20°, as a shortened search path has).
    let joints: Vec<Vec<f64>> = (0..5)
        .map(|k| {
            let s = k as f64 / 4.0;
            vec![1.2 * s, -1.0 + 0.3 * s * s, 1.2 - 0.2 * s, -0.6 + 0.2 * s * s, 1.1 - 0.1 * s, 0.4 * s]
        })
        .collect();
    let delivered = deliver(&JointBounds::of_arm(&arm), &model, &joints, 1.0, 1.0, DT).expect("delivered");
    assert_eq!(delivered.timing, TimingMethod::JerkBlended);
    let traj = &delivered.trajectory;
    let stops =
        assert_blended("ptp", traj, (&arm.max_velocity, &arm.max_acceleration, &jerk), (&joints[0], &joints[4]));
    assert_eq!(stops, 0, "a gentle curve stops");
    let before = stopping_duration(&arm, &joints, &jerk);
    eprintln!("joint path, 5 waypoints: {:.3} s through them, {before:.3} s stopping at each", traj.duration);
    assert!(traj.duration < before, "no faster than stopping: {} s vs {before} s", traj.duration);
}

#[test]
fn sharp_corners_stop_only_where_that_is_faster() {
    let mut arm = ArmSpec::paper();
    let jerk = vec![60.0; 6];
    arm.max_jerk = Some(jerk.clone());
    let model = CollisionModel::new(&arm, &[], 0.0);
    let joints = vec![
        vec![0.0, -1.0, 1.2, -0.6, 1.1, 0.0],
        vec![0.5, -0.8, 1.0, -0.4, 1.0, 0.3],
        vec![0.9, -1.1, 1.3, -0.7, 0.8, 0.5],
        vec![1.2, -0.9, 1.1, -0.5, 1.0, 0.2],
    ];
    let delivered = deliver(&JointBounds::of_arm(&arm), &model, &joints, 1.0, 1.0, DT).expect("delivered");
    let traj = &delivered.trajectory;
    let before = stopping_duration(&arm, &joints, &jerk);
    eprintln!(
        "joint path, 4 waypoints, sharp corners: {:.3} s ({:?}), {before:.3} s stopping",
        traj.duration, delivered.timing
    );
    assert!(traj.duration <= before, "slower than stopping: {} s vs {before} s", traj.duration);
    if delivered.timing == TimingMethod::JerkBlended {
        let stops =
            assert_blended("sharp", traj, (&arm.max_velocity, &arm.max_acceleration, &jerk), (&joints[0], &joints[3]));
        assert!(stops < joints.len() - 2, "stops at {stops} of {} inner waypoints", joints.len() - 2);
        eprintln!("  stops at {stops} of the {} inner waypoints", joints.len() - 2);
    }
}

#[test]
fn a_straight_joint_move_keeps_its_exact_s_curve() {
    let mut arm = ArmSpec::paper();
    let jerk = vec![60.0; 6];
    arm.max_jerk = Some(jerk.clone());
    let model = CollisionModel::new(&arm, &[], 0.0);
    let joints = vec![vec![0.0, -1.0, 1.2, -0.6, 1.1, 0.0], vec![1.2, -0.9, 1.1, -0.5, 1.0, 0.2]];
    let delivered = deliver(&JointBounds::of_arm(&arm), &model, &joints, 1.0, 1.0, DT).expect("delivered");
    assert_eq!(delivered.timing, TimingMethod::JerkLimited);
    assert_eq!(delivered.trajectory.duration, stopping_duration(&arm, &joints, &jerk));
}
