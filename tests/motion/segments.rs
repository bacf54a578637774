//! `segments`, checked independently: an FK written here (the standard D-H product of the paper
//! arm's rows) and finite differences over the returned samples. A pick-and-place sequence
//! (approach, LIN grasp, LIN retreat, transfer, LIN place) with blends: samples at exactly
//! `k·dt`; every velocity, acceleration and (when jerk-limited) jerk limit by finite
//! differences; rest at both ends and at every zero-radius goal, the goal pose reached there;
//! the tool within the blend radius of each blended goal while passing it, never stopping; LIN
//! segments within 0.1 mm / 0.1 mrad of their line outside the blends; segment times covering
//! the trajectory. Errors name their segment (an endpoint in collision, a cancel), and a
//! sequence past its deadline answers `TIMED_OUT`, the composer included.

use crate::dh_support;

use std::sync::atomic::AtomicBool;
use std::time::Instant;

use dh_support::fk;
use eyrie::collision::model::CollisionModel;
use eyrie::error_code::ErrorCode;
use eyrie::kinematics::ArmSpec;
use eyrie::kinematics::JointBounds;
use eyrie::motion::delivery::deliver::deliver;
use eyrie::motion::delivery::sequence::{ComposeError, Part, SequenceLimits, compose};
use eyrie::optimize::RunControl;
use eyrie::pipeline::{
    Endpoint, JointRateLimits, Motion, PlanError, PlanRequest, PlanResult, Segment, SegmentReport, execute,
};
use nalgebra::{UnitQuaternion, Vector3};

const HOME: [f64; 6] = [0.0, -1.0, 1.2, -0.6, 1.1, 0.0];
const PICK: [f64; 6] = [0.3, -1.2, 1.4, -0.6, 1.1, 0.4];
const PLACE: [f64; 6] = [-0.4, -1.1, 1.3, -0.6, 1.1, -0.3];
/// Height (mm) of the approach and retreat poses above the grasp and place poses.
const LIFT: f64 = 60.0;
/// Blend radius (mm) at the blended goals.
const RADIUS: f64 = 20.0;

/// The tool pose of `q` raised by `dz` (mm), as a position + quaternion endpoint.
fn pose_above(arm: &ArmSpec, q: &[f64], dz: f64) -> Endpoint {
    let (p, r) = fk(arm, q);
    let c = r.coords;
    Endpoint { position: Some([p.x, p.y, p.z + dz]), quaternion: Some([c.x, c.y, c.z, c.w]), ..Endpoint::default() }
}

fn segment(goal: Endpoint, motion: Motion, blend_radius: f64) -> Segment {
    Segment { goal, motion: Some(motion), blend_radius }
}

/// Approach (PTP, blended), grasp (LIN, stop), retreat (LIN, blended), transfer (PTP, blended),
/// place (LIN, stop).
fn pick_and_place(limits: Option<JointRateLimits>) -> PlanRequest {
    let arm = ArmSpec::paper();
    PlanRequest {
        start: Some(Endpoint { joints: Some(HOME.to_vec()), ..Endpoint::default() }),
        segments: Some(vec![
            segment(pose_above(&arm, &PICK, LIFT), Motion::Ptp, RADIUS),
            segment(pose_above(&arm, &PICK, 0.0), Motion::Lin, 0.0),
            segment(pose_above(&arm, &PICK, LIFT), Motion::Lin, RADIUS),
            segment(pose_above(&arm, &PLACE, LIFT), Motion::Ptp, RADIUS),
            segment(pose_above(&arm, &PLACE, 0.0), Motion::Lin, 0.0),
        ]),
        obstacles: Some(Vec::new()),
        limits,
        ..PlanRequest::default()
    }
}

fn plan(request: &PlanRequest) -> PlanResult {
    execute(request, &mut RunControl::none()).expect("planned")
}

/// The goal position and orientation of every segment of `request`.
fn goals(request: &PlanRequest) -> Vec<(Vector3<f64>, UnitQuaternion<f64>)> {
    request
        .segments
        .iter()
        .flatten()
        .map(|s| {
            let [x, y, z, w] = s.goal.quaternion.expect("quaternion");
            (
                Vector3::from(s.goal.position.expect("position")),
                UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(w, x, y, z)),
            )
        })
        .collect()
}

/// Samples at `k·dt`, limits by finite differences (and the reported values), rest at both ends.
fn assert_clock_and_limits(result: &PlanResult, dt: f64, jerk: Option<f64>) {
    let arm = ArmSpec::paper();
    let traj = result.trajectory.as_ref().expect("trajectory");
    let pts = &traj.points.to_points();
    assert_eq!(traj.duration, (pts.len() - 1) as f64 * dt);
    let tol = 1.0 + 1e-9;
    for (k, p) in pts.iter().enumerate() {
        assert_eq!(p.time_from_start, k as f64 * dt, "sample {k} off the grid");
        for j in 0..6 {
            let lim = arm.joint_limits[j];
            assert!(p.positions[j] >= lim.min && p.positions[j] <= lim.max, "sample {k} joint {j} position");
            assert!(p.velocities[j].abs() <= arm.max_velocity[j] * tol, "sample {k} joint {j} velocity");
            assert!(p.accelerations[j].abs() <= arm.max_acceleration[j] * tol, "sample {k} joint {j} acceleration");
        }
    }
    for (k, w) in pts.windows(2).enumerate() {
        for j in 0..6 {
            // Mean velocity and acceleration over a period are within the peak's bound.
            let v = (w[1].positions[j] - w[0].positions[j]) / dt;
            let a = (w[1].velocities[j] - w[0].velocities[j]) / dt;
            assert!(v.abs() <= arm.max_velocity[j] * tol, "periods {k}: joint {j} mean velocity {v}");
            assert!(a.abs() <= arm.max_acceleration[j] * tol, "period {k}: joint {j} mean acceleration {a}");
            if let Some(jmax) = jerk {
                let jk = (w[1].accelerations[j] - w[0].accelerations[j]) / dt;
                assert!(jk.abs() <= jmax * tol, "period {k}: joint {j} jerk {jk} over {jmax}");
            }
        }
    }
    for p in [&pts[0], &pts[pts.len() - 1]] {
        assert!(p.velocities.iter().chain(&p.accelerations).all(|x| *x == 0.0), "not at rest at an end");
    }
    assert_eq!(pts[0].positions, HOME.to_vec());
}

/// Segment times cover the trajectory; stops at rest on the goal pose; blends within the
/// radius and moving; LIN segments on their line outside the blends.
fn assert_segments(request: &PlanRequest, result: &PlanResult) {
    let arm = ArmSpec::paper();
    let traj = result.trajectory.as_ref().expect("trajectory");
    let pts = &traj.points.to_points();
    let dt = request.dt;
    let reports: &[SegmentReport] = result.segments.as_deref().expect("segments");
    let asked = request.segments.as_deref().expect("segments");
    let goals = goals(request);
    assert_eq!(reports.len(), asked.len());
    assert_eq!(reports[0].start_sample, 0);
    assert_eq!(reports[reports.len() - 1].end_sample, pts.len() - 1);
    assert_eq!(reports[reports.len() - 1].end_time, traj.duration);
    for (i, r) in reports.iter().enumerate() {
        assert_eq!(r.index, i);
        assert!(r.start_sample < r.end_sample, "segment {i} is empty");
        assert_eq!(r.start_time, r.start_sample as f64 * dt);
        assert_eq!(r.end_time, r.end_sample as f64 * dt);
        if let Some(next) = reports.get(i + 1) {
            // Consecutive: the next starts where this one ends, or earlier when blended.
            assert!(next.start_sample <= r.end_sample && next.start_sample > r.start_sample, "segment {i}");
            assert_eq!(next.start_sample == r.end_sample, !r.blended, "segment {i}: blended and overlap disagree");
        }
        let (goal_p, goal_r) = goals[i];
        if r.blend_radius == 0.0 {
            assert!(!r.blended);
            let p = &pts[r.end_sample];
            assert!(p.velocities.iter().chain(&p.accelerations).all(|x| *x == 0.0), "segment {i}: no exact stop");
            let (tp, tr) = fk(&arm, &p.positions);
            assert!((tp - goal_p).norm() < 1e-3, "segment {i}: stop {} mm from the goal", (tp - goal_p).norm());
            assert!(tr.angle_to(&goal_r) < 1e-6, "segment {i}: stop {} rad from the goal", tr.angle_to(&goal_r));
        } else {
            assert!(r.blended, "segment {i}: asked to blend, stopped ({:?})", result.warnings);
            let blend_start = reports[i + 1].start_sample;
            assert_eq!(r.blend_start_time, Some(blend_start as f64 * dt));
            let mut nearest = f64::INFINITY;
            for (k, p) in pts.iter().enumerate().take(r.end_sample + 1).skip(blend_start) {
                let d = (fk(&arm, &p.positions).0 - goal_p).norm();
                nearest = nearest.min(d);
                assert!(d <= RADIUS + 1e-9, "segment {i}, sample {k}: tool {d} mm from the blended goal");
            }
            assert!(nearest < RADIUS, "segment {i}: never near its goal ({nearest} mm)");
            // Never stopping there: the joints keep moving through the whole blend.
            for (k, p) in pts.iter().enumerate().take(r.end_sample + 1).skip(blend_start) {
                let speed: f64 = p.velocities.iter().map(|v| v * v).sum::<f64>().sqrt();
                assert!(speed > 1e-6, "segment {i}: the arm stops at sample {k}");
            }
        }
        if asked[i].motion == Some(Motion::Lin) {
            let start = if i > 0 && reports[i - 1].blended { reports[i - 1].end_sample } else { r.start_sample };
            let end = if r.blended { reports[i + 1].start_sample } else { r.end_sample };
            let (p0, r0) = fk(&arm, &pts[r.start_sample].positions);
            let (p0, r0) = if i > 0 { goals[i - 1] } else { (p0, r0) };
            let d = goal_p - p0;
            for (k, sample) in pts.iter().enumerate().take(end + 1).skip(start) {
                let (p, q) = fk(&arm, &sample.positions);
                let t = ((p - p0).dot(&d) / d.norm_squared()).clamp(0.0, 1.0);
                let dev = (p - (p0 + d * t)).norm();
                let ang = r0.slerp(&goal_r, t).angle_to(&q);
                assert!(dev <= 0.1, "segment {i}, sample {k}: {dev} mm off the line");
                assert!(ang <= 1e-4, "segment {i}, sample {k}: {ang} rad off the slerp");
            }
        }
    }
}

#[test]
fn a_blended_pick_and_place_keeps_every_limit_stops_where_asked_and_blends_within_the_radius() {
    let request = pick_and_place(None);
    let result = plan(&request);
    assert_clock_and_limits(&result, request.dt, None);
    assert_segments(&request, &result);
    // The same request gives the same result bit for bit.
    let again = plan(&request);
    assert_eq!(again.trajectory, result.trajectory);
    assert_eq!(again.segments, result.segments);
}

#[test]
fn a_jerk_limited_sequence_blends_with_every_jerk_within_the_limit() {
    let limits = JointRateLimits { max_jerk: Some(vec![40.0; 6]), ..JointRateLimits::default() };
    let request = PlanRequest { dt: 0.004, ..pick_and_place(Some(limits)) };
    let result = plan(&request);
    assert_eq!(result.jerk_limit.as_deref(), Some(&[40.0; 6][..]));
    assert_clock_and_limits(&result, request.dt, Some(40.0));
    assert_segments(&request, &result);
}

#[test]
fn with_zero_radii_the_same_sequence_stops_at_every_goal() {
    let mut stops = pick_and_place(None);
    stops.segments.iter_mut().flatten().for_each(|s| s.blend_radius = 0.0);
    let stopped = plan(&stops);
    assert_clock_and_limits(&stopped, stops.dt, None);
    assert_segments(&stops, &stopped);
    assert!(stopped.segments.as_ref().expect("segments").iter().all(|s| !s.blended));
    let blended = plan(&pick_and_place(None));
    let (a, b) = (blended.trajectory.expect("t").duration, stopped.trajectory.expect("t").duration);
    println!("pick and place: blended {a} s, stopping at every goal {b} s");
}

fn field_of(request: &PlanRequest) -> String {
    match execute(request, &mut RunControl::none()) {
        Err(PlanError::InvalidRequest { field, .. }) => field,
        other => panic!("expected INVALID_REQUEST, got {other:?}"),
    }
}

#[test]
fn bad_sequences_name_their_field() {
    let base = pick_and_place(None);
    let both =
        PlanRequest { goal: Some(Endpoint { joints: Some(PICK.to_vec()), ..Endpoint::default() }), ..base.clone() };
    assert_eq!(field_of(&both), "segments");
    let mut far = base.clone();
    far.segments.as_mut().expect("segments")[2].goal.position = Some([1e9, 0.0, 0.0]);
    assert_eq!(field_of(&far), "segments[2].goal.position[0]");
    let mut bad_joints = base.clone();
    bad_joints.segments.as_mut().expect("segments")[1].goal =
        Endpoint { joints: Some(vec![0.0; 5]), ..Endpoint::default() };
    assert!(field_of(&bad_joints).starts_with("segments[1].goal.joints"), "{}", field_of(&bad_joints));
    let mut radius = base.clone();
    radius.segments.as_mut().expect("segments")[0].blend_radius = f64::NAN;
    assert_eq!(field_of(&radius), "segments[0].blend_radius");
    let mut last = base.clone();
    last.segments.as_mut().expect("segments")[4].blend_radius = 5.0;
    assert_eq!(field_of(&last), "segments[4].blend_radius");
    let many = PlanRequest { segments: Some(vec![base.segments.as_ref().expect("s")[0].clone(); 65]), ..base.clone() };
    assert_eq!(field_of(&many), "segments");
    let point = PlanRequest { mode: Some(eyrie::pipeline::Mode::Point), ..base.clone() };
    assert_eq!(field_of(&point), "mode");
    let budget = PlanRequest { population: 1000, iterations: 5000, ..base.clone() };
    assert_eq!(field_of(&budget), "segments");
    let empty = PlanRequest { segments: Some(Vec::new()), ..base.clone() };
    assert_eq!(field_of(&empty), "segments");
    // A slow, finely sampled sequence would need more samples than allowed: named `dt`.
    let slow = PlanRequest { velocity_scaling: 0.002, acceleration_scaling: 0.002, dt: 0.0005, ..base };
    assert_eq!(field_of(&slow), "dt");
}

/// The error of `request` planned under `control`, with its code, field and `details.segment`.
fn segment_error(request: &PlanRequest, control: &mut RunControl<'_>) -> (ErrorCode, Option<String>, Option<u64>) {
    let Err(e) = execute(request, control) else { panic!("planned; expected an error") };
    let segment = e.details().and_then(|d| d["segment"].as_u64());
    (e.code(), e.field().map(str::to_owned), segment)
}

/// HOME → PICK (joints) → the pose of `goal`, with a 20 mm sphere around the wrist centre of
/// `wrist` (frame 5 of those joints: the same in every IK solution of their pose).
fn two_segments_with_a_sphere(goal: [f64; 6], wrist: [f64; 6]) -> PlanRequest {
    let arm = ArmSpec::paper();
    let (p, _) = fk(&arm, &wrist[..5]);
    let sphere =
        serde_json::from_value(serde_json::json!({ "center": [p.x, p.y, p.z], "radius": 20.0 })).expect("sphere");
    let joints = |q: [f64; 6]| Endpoint { joints: Some(q.to_vec()), ..Endpoint::default() };
    PlanRequest {
        start: Some(joints(HOME)),
        // A pose goal: only its IK solution, found while the segment is planned, collides.
        segments: Some(vec![
            segment(joints(PICK), Motion::Ptp, 0.0),
            segment(pose_above(&arm, &goal, 0.0), Motion::Ptp, 0.0),
        ]),
        obstacles: Some(vec![sphere]),
        ..PlanRequest::default()
    }
}

#[test]
fn an_endpoint_in_collision_names_its_segment() {
    let far = [1.2, -0.9, 1.1, -0.5, 1.0, 0.2];
    let got = segment_error(&two_segments_with_a_sphere(far, far), &mut RunControl::none());
    assert_eq!(got, (ErrorCode::GoalInCollision, Some("segments[1].goal".into()), Some(1)));
    // Around PLACE's wrist, the sphere also holds HOME's: the first segment's start collides.
    let got = segment_error(&two_segments_with_a_sphere(PLACE, PLACE), &mut RunControl::none());
    assert_eq!(got, (ErrorCode::StartInCollision, Some("start".into()), Some(0)));
}

#[test]
fn a_cancelled_sequence_names_the_segment_being_planned() {
    let cancel = AtomicBool::new(true);
    let got = segment_error(&pick_and_place(None), &mut RunControl::new(Some(&cancel), None));
    assert_eq!(got, (ErrorCode::Cancelled, None, Some(0)));
}

#[test]
fn a_sequence_past_its_deadline_times_out() {
    let request = PlanRequest { deadline_ms: Some(1), ..pick_and_place(None) };
    let started = Instant::now();
    let e = execute(&request, &mut RunControl::none()).expect_err("timed out");
    assert_eq!(e.code(), ErrorCode::TimedOut, "{e}");
    let details = e.details().expect("details");
    assert_eq!(details["deadline_ms"], 1, "{details}");
    // Named when it passed while a segment was planned; the composer's own check has none.
    assert!(details.get("segment").is_none_or(|s| s.as_u64().is_some_and(|s| s < 5)), "{details}");
    eprintln!("deadline 1 ms: {e} after {:?}", started.elapsed());
}

#[test]
fn the_composer_stops_once_the_deadline_has_passed() {
    let mut arm = ArmSpec::paper();
    arm.max_jerk = None;
    let model = CollisionModel::new(&arm, &[], 0.0);
    let first =
        deliver(&JointBounds::of_arm(&arm), &model, &[HOME.to_vec(), PICK.to_vec()], 0.5, 0.5, 0.004).expect("first");
    let second =
        deliver(&JointBounds::of_arm(&arm), &model, &[PICK.to_vec(), PLACE.to_vec()], 0.5, 0.5, 0.004).expect("second");
    let parts = [
        Part { trajectory: &first.trajectory, blend_radius: RADIUS },
        Part { trajectory: &second.trajectory, blend_radius: 0.0 },
    ];
    let limits = SequenceLimits { velocity_scaling: 1.0, acceleration_scaling: 1.0, dt: 0.004, jerk: None };
    assert!(compose(&JointBounds::of_arm(&arm), &model, &parts, &limits, None).is_ok(), "composes without a deadline");
    let past = Instant::now();
    assert_eq!(compose(&JointBounds::of_arm(&arm), &model, &parts, &limits, Some(past)), Err(ComposeError::Deadline));
}
