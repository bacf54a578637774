//! Time parameterisation: the blended (TOTG-style) timing against hand-computed trapezoids, the
//! stop-at-corners timing, and an independent TOPP-RA solver (the `copp` crate) on the same
//! blended path; every returned sample checked against the limits by finite differences of the
//! positions as well as through the reported velocities and accelerations.
//!
//! The duration table of the README: `cargo test --release --test motion timing:: -- --nocapture`.

use copp::robot::Robot;
use copp::solver::topp2_ra::{ReachSet2OptionsBuilder, Topp2ProblemBuilder, s_to_t_topp2, topp2_ra};
use eyrie::kinematics::ArmSpec;
use eyrie::motion::Trajectory;
use eyrie::motion::timing::blend::{BlendedPath, DEFAULT_MAX_DEVIATION};
use eyrie::motion::timing::phase::Profile;
use eyrie::motion::timing::{TimingMethod, time_path, time_path_blended};
use eyrie::optimize::RunControl;
use eyrie::pipeline::{Endpoint, PlanRequest, execute};
use eyrie::scenarios;
use nalgebra::DMatrix;

const V: f64 = 3.0;
const A: f64 = 10.0;

/// TOPP-RA by `copp` on `path` sampled at `n` uniform stations plus every piece junction, under
/// `|q̇_j| ≤ v_j`, `|q̈_j| ≤ a_j`, rest to rest: the traversal time (s).
fn copp_reference(path: &BlendedPath, v: &[f64], a: &[f64], n: usize) -> f64 {
    let len = path.length();
    let mut s: Vec<f64> = (0..=n).map(|k| len * k as f64 / n as f64).collect();
    s.extend(path.pieces().iter().map(|p| p.s0));
    s.sort_by(f64::total_cmp);
    s.dedup_by(|b, a| (*b - *a).abs() < 1e-9 * len);
    let dim = v.len();
    let m = s.len();
    let (mut q, mut dq, mut ddq) = (DMatrix::zeros(dim, m), DMatrix::zeros(dim, m), DMatrix::zeros(dim, m));
    for (k, &sk) in s.iter().enumerate() {
        let jet = path.eval(sk).expect("non-empty path");
        for j in 0..dim {
            (q[(j, k)], dq[(j, k)], ddq[(j, k)]) = (jet.q[j], jet.dq[j], jet.ddq[j]);
        }
    }
    let (vmin, amin): (Vec<f64>, Vec<f64>) = (v.iter().map(|x| -x).collect(), a.iter().map(|x| -x).collect());
    let mut robot = Robot::with_capacity(dim, m);
    robot
        .with_s(s.as_slice())
        .expect("stations")
        .with_q(&q.as_view(), &dq.as_view(), &ddq.as_view(), None, 0)
        .expect("path data")
        .with_axial_velocity((v, m), (vmin.as_slice(), m), 0)
        .expect("velocity")
        .with_axial_acceleration((a, m), (amin.as_slice(), m), 0)
        .expect("acceleration");
    let problem = Topp2ProblemBuilder::new(&robot, (0, m - 1), (0.0, 0.0)).build().expect("problem");
    let options = ReachSet2OptionsBuilder::new().build().expect("options");
    let profile = topp2_ra(&problem, &options).expect("TOPP-RA");
    s_to_t_topp2(&s, &profile, 0.0).expect("times").0
}

/// Every sample within `v`, `a` (1e-9 relative): the reported values, the finite differences of
/// the positions (mean velocity over a step, central second difference) and of the reported
/// velocities; at rest at both ends, the endpoints within 1e-9 rad.
fn assert_within_limits(name: &str, traj: &Trajectory, v: &[f64], a: &[f64], start: &[f64], goal: &[f64]) {
    let p = &traj.points.to_points();
    let tol = |lim: f64| lim * (1.0 + 1e-9) + 1e-9;
    for (k, pt) in p.iter().enumerate() {
        for j in 0..v.len() {
            assert!(pt.velocities[j].abs() <= tol(v[j]), "{name} sample {k} joint {j}: v {}", pt.velocities[j]);
            assert!(pt.accelerations[j].abs() <= tol(a[j]), "{name} sample {k} joint {j}: a {}", pt.accelerations[j]);
        }
    }
    for (k, w) in p.windows(2).enumerate() {
        let dt = w[1].time_from_start - w[0].time_from_start;
        assert!(dt > 0.0, "{name}: times not increasing at {k}");
        for j in 0..v.len() {
            let mean_v = (w[1].positions[j] - w[0].positions[j]) / dt;
            assert!(mean_v.abs() <= tol(v[j]), "{name} step {k} joint {j}: finite-difference v {mean_v}");
            // The reported velocities integrate to the positions (trapezoid rule, |error| ≤ a·dt/4).
            let trapezoid = 0.5 * (w[0].velocities[j] + w[1].velocities[j]);
            assert!((mean_v - trapezoid).abs() <= a[j] * dt / 4.0 + 1e-9, "{name} step {k} joint {j}: v inconsistent");
            let mean_a = (w[1].velocities[j] - w[0].velocities[j]) / dt;
            assert!(mean_a.abs() <= tol(a[j]), "{name} step {k} joint {j}: finite-difference a {mean_a}");
        }
    }
    for (k, w) in p.windows(3).enumerate() {
        let (h0, h1) = (w[1].time_from_start - w[0].time_from_start, w[2].time_from_start - w[1].time_from_start);
        for (j, &aj) in a.iter().enumerate() {
            let second = 2.0
                * ((w[2].positions[j] - w[1].positions[j]) / h1 - (w[1].positions[j] - w[0].positions[j]) / h0)
                / (h0 + h1);
            assert!(second.abs() <= tol(aj), "{name} around sample {} joint {j}: second difference {second}", k + 1);
        }
    }
    let (first, last) = (&p[0], p.last().expect("points"));
    let off = |x: &[f64], y: &[f64]| x.iter().zip(y).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
    assert!(off(&first.positions, start) <= 1e-9 && off(&last.positions, goal) <= 1e-9, "{name}: endpoints");
    assert!(first.velocities.iter().chain(&last.velocities).all(|x| x.abs() <= 1e-12), "{name}: not at rest");
    assert!((last.time_from_start - traj.duration).abs() <= 1e-12, "{name}: duration");
}

#[test]
fn a_single_segment_takes_the_hand_computed_trapezoid_or_triangle_time() {
    // Joint 0 moves 1 rad (the others less): v²/a = 0.9 < 1 → trapezoid, T = 1/3 + 3/10.
    let (q0, q1) = (vec![0.0, 0.0, 0.0], vec![1.0, -0.5, 0.25]);
    let trapezoid = 1.0 / 3.0 + 0.3;
    let t = time_path_blended(&[q0.clone(), q1.clone()], &[V; 3], &[A; 3], 1.0, 1.0, 0.05).expect("timed");
    assert!((t.duration() - trapezoid).abs() < 1e-12, "{}", t.duration());
    // 0.4 rad: v²/a > 0.4 → triangle, T = 2·sqrt(0.4 / 10) = 0.4 s.
    let t = time_path_blended(&[vec![0.0], vec![0.4]], &[V], &[A], 1.0, 1.0, 0.05).expect("timed");
    assert!((t.duration() - 0.4).abs() < 1e-12, "{}", t.duration());
    // The phase-plane solver itself (no shortcut) on the same segments, to its grid resolution.
    let profile = Profile::solve(&BlendedPath::new(&[q0, q1], 0.05), &[V; 3], &[A; 3]).expect("solved");
    assert!((profile.duration() / trapezoid - 1.0).abs() < 1e-3, "{}", profile.duration());
    let profile = Profile::solve(&BlendedPath::new(&[vec![0.0], vec![0.4]], 0.05), &[V], &[A]).expect("solved");
    assert!((profile.duration() / 0.4 - 1.0).abs() < 1e-3, "{}", profile.duration());
    // Half the acceleration scaling: 1 rad at 3 rad/s, 5 rad/s²: v²/a = 1.8 > 1 → triangle,
    // T = 2·sqrt(1 / 5); half the velocity scaling instead: 1.5 rad/s, T = 1/1.5 + 1.5/10.
    let t = time_path_blended(&[vec![0.0], vec![1.0]], &[V], &[A], 1.0, 0.5, 0.05).expect("timed");
    assert!((t.duration() - 2.0 * 0.2_f64.sqrt()).abs() < 1e-12, "{}", t.duration());
    let t = time_path_blended(&[vec![0.0], vec![1.0]], &[V], &[A], 0.5, 1.0, 0.05).expect("timed");
    assert!((t.duration() - (1.0 / 1.5 + 0.15)).abs() < 1e-12, "{}", t.duration());
}

#[test]
fn a_straight_path_with_an_intermediate_waypoint_does_not_stop_there() {
    // 0 → 0.5 → 1 rad on one joint: the blended timing is the single 1 rad trapezoid (1/3 + 0.3 s);
    // stopping at 0.5 takes two 0.5 rad triangles, 2·2·sqrt(0.5 / 10) s.
    let path = [vec![0.0, 0.0], vec![0.5, 0.0], vec![1.0, 0.0]];
    let blended = time_path_blended(&path, &[V; 2], &[A; 2], 1.0, 1.0, 0.05).expect("timed");
    let stop = time_path(&path, &[V; 2], &[A; 2], 1.0, 1.0).expect("timed");
    assert!((stop.duration() - 4.0 * 0.05_f64.sqrt()).abs() < 1e-12);
    assert!((blended.duration() / (1.0 / 3.0 + 0.3) - 1.0).abs() < 1e-3, "{}", blended.duration());
    let (traj, _) = blended.sampled(vec!["a".into(), "b".into()], 0.01, 100_000);
    assert_within_limits("straight", &traj, &[V; 2], &[A; 2], &path[0], &path[2]);
}

#[test]
fn a_right_angle_corner_is_blended_within_the_deviation_and_matches_copp() {
    let path = [vec![0.0, 0.0], vec![1.0, 0.0], vec![1.0, 1.0]];
    let (v, a) = ([V, 2.0], [A, 5.0]);
    let blended = BlendedPath::new(&path, 0.05);
    assert_eq!(blended.arcs(), 1);
    // The arc's midpoint is 0.05 rad from the corner (1, 1): r (√2 − 1) = δ.
    let arc = &blended.pieces()[1];
    let mid = blended.eval(arc.s0 + 0.5 * arc.length).expect("mid");
    let dist = ((mid.q[0] - 1.0).powi(2) + mid.q[1].powi(2)).sqrt();
    assert!((dist - 0.05).abs() < 1e-12, "{dist}");
    let timed = time_path_blended(&path, &v, &a, 1.0, 1.0, 0.05).expect("timed");
    assert_eq!(timed.method(), TimingMethod::Blended { max_deviation: 0.05 });
    let stop = time_path(&path, &v, &a, 1.0, 1.0).expect("timed");
    assert!(timed.duration() < stop.duration());
    let reference = copp_reference(&blended, &v, &a, 4000);
    assert!((timed.duration() / reference - 1.0).abs() < 0.02, "{} vs copp {reference}", timed.duration());
    let (traj, _) = timed.sampled(vec!["a".into(), "b".into()], 0.005, 100_000);
    assert_within_limits("corner", &traj, &v, &a, &path[0], &path[2]);
}

/// `(name, stop-at-corners, blended δ = default, copp on that blended path, returned)` (s).
fn durations(name: &str, request: &PlanRequest) -> [f64; 4] {
    let arm = ArmSpec::paper();
    let result = execute(request, &mut RunControl::none()).unwrap_or_else(|e| panic!("{name}: {e}"));
    assert!(result.warnings.is_empty(), "{name}: {:?}", result.warnings);
    let traj = result.trajectory.as_ref().unwrap_or_else(|| panic!("{name}: no trajectory"));
    let joints = result.path.joints.as_ref().unwrap_or_else(|| panic!("{name}: no joints"));
    let (v, a) = (&arm.max_velocity, &arm.max_acceleration);
    let (start, goal) = (&joints[0], joints.last().expect("joints"));
    assert_within_limits(name, traj, v, a, start, goal);
    let old = time_path(joints, v, a, 1.0, 1.0).expect("timed").duration();
    let new = time_path_blended(joints, v, a, 1.0, 1.0, DEFAULT_MAX_DEVIATION).expect("timed");
    let blended = BlendedPath::new(joints, DEFAULT_MAX_DEVIATION);
    let reference = if blended.arcs() > 0 { copp_reference(&blended, v, a, 4000) } else { old };
    // The returned duration is on the `dt` grid: rounded up to a whole number of periods.
    let on_grid = |t: f64| (t / request.dt - 1e-9).ceil() * request.dt;
    assert!(traj.duration <= on_grid(old) + 1e-12, "{name}: returned {} > stop-at-corners {old}", traj.duration);
    if blended.arcs() > 0 {
        assert!(new.duration() < old, "{name}: blending is no faster ({} vs {old})", new.duration());
        let ratio = new.duration() / reference;
        assert!((0.98..1.03).contains(&ratio), "{name}: {} vs copp {reference}", new.duration());
    }
    eprintln!(
        "| {name} | {} | {old:.3} | {:.3} | {reference:.3} | {:.3} |",
        joints.len(),
        new.duration(),
        traj.duration
    );
    [old, new.duration(), reference, traj.duration]
}

#[test]
fn arm_scenarios_and_a_point_path_beat_stopping_at_corners_and_match_copp() {
    eprintln!("| scenario | waypoints | stop at corners (s) | blended (s) | copp TOPP-RA (s) | returned (s) |");
    eprintln!("| --- | --- | --- | --- | --- | --- |");
    let mut faster = 0;
    for s in scenarios::with_prefix("arm/") {
        let request = PlanRequest { scenario: Some(s.name.clone()), ..PlanRequest::default() };
        let [old, _, _, returned] = durations(&s.name, &request);
        faster += usize::from(returned < old - 1e-9);
    }
    assert!(faster >= 4, "only {faster} of 8 arm scenarios got faster");
    // Point mode, reachable, around one sphere: the tool path bends, the joint path has corners.
    let (qa, qb) = (vec![0.2, -0.6, 1.0, -0.3, 1.2, 0.1], vec![0.8, -0.4, 0.7, -0.5, 1.0, 0.3]);
    let request = PlanRequest {
        start: Some(Endpoint { joints: Some(qa), ..Default::default() }),
        goal: Some(Endpoint { joints: Some(qb), ..Default::default() }),
        obstacles: Some(vec![]),
        ..PlanRequest::default()
    };
    durations("point (no obstacle)", &request);
}
