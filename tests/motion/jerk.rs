//! Jerk-limited timing on the controller's clock, checked independently: sample times exactly
//! `k·dt`, every limit by finite differences of the positions (first, second and third
//! differences bound velocity, acceleration and jerk: each is an average of the derivative
//! against a positive unit-mass B-spline kernel), rest at both ends, and the duration of
//! straight joint moves against Ruckig's time-optimal phase-synchronised motion (ruckig from
//! PyPI, run as a Python subprocess).
//!
//! Ruckig is required when `EYRIE_REQUIRE_RUCKIG` is set (`.ci/run` sets it); otherwise the
//! comparison is skipped with a note when no Python with `ruckig` is found. The Python is
//! `EYRIE_PYTHON`, else `.venv/bin/python`. The table of the README:
//! `cargo test --release --test motion jerk:: -- --nocapture`.

use std::io::Write;
use std::path::PathBuf;
use std::process::{Command, Stdio};

use eyrie::motion::Trajectory;
use eyrie::motion::timing::scurve::SCurve;
use eyrie::motion::timing::time_path_jerk;
use eyrie::optimize::RunControl;
use eyrie::pipeline::{JointRateLimits, PlanError, PlanRequest, execute};
use eyrie::scenarios;

/// SplitMix64, so the cases are the same on every run without the production RNG.
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next()
    }
}

/// The limits a trajectory is checked against (rad/s, rad/s², rad/s³).
struct Limits<'a> {
    v: &'a [f64],
    a: &'a [f64],
    j: &'a [f64],
}

/// Sample times, limits by finite differences and by the reported values, rest at both ends and
/// the endpoints (see the module doc).
fn assert_controller_ready(name: &str, traj: &Trajectory, dt: f64, lim: &Limits, start: &[f64], goal: &[f64]) {
    let p = &traj.points.to_points();
    assert!(p.len() >= 2, "{name}: {} samples", p.len());
    let tol = |x: f64| x * (1.0 + 1e-9) + 1e-9;
    for (k, pt) in p.iter().enumerate() {
        assert_eq!(pt.time_from_start, k as f64 * dt, "{name}: sample {k} off the grid");
        for j in 0..lim.v.len() {
            assert!(pt.velocities[j].abs() <= tol(lim.v[j]), "{name} sample {k} joint {j}: v");
            assert!(pt.accelerations[j].abs() <= tol(lim.a[j]), "{name} sample {k} joint {j}: a");
        }
    }
    assert_eq!(traj.duration, p.last().map_or(0.0, |x| x.time_from_start), "{name}: duration");
    let pos = |k: usize, j: usize| p[k].positions[j];
    for k in 0..p.len() - 1 {
        for j in 0..lim.v.len() {
            let d1 = (pos(k + 1, j) - pos(k, j)) / dt;
            assert!(d1.abs() <= tol(lim.v[j]), "{name} step {k} joint {j}: Δq/dt = {d1}");
            let jerk = (p[k + 1].accelerations[j] - p[k].accelerations[j]) / dt;
            assert!(jerk.abs() <= tol(lim.j[j]), "{name} step {k} joint {j}: Δa/dt = {jerk}");
            if k + 2 < p.len() {
                let d2 = (pos(k + 2, j) - 2.0 * pos(k + 1, j) + pos(k, j)) / (dt * dt);
                assert!(d2.abs() <= tol(lim.a[j]) + 1e-6, "{name} around {k} joint {j}: Δ²q/dt² = {d2}");
            }
            if k + 3 < p.len() {
                let d3 = (pos(k + 3, j) - 3.0 * pos(k + 2, j) + 3.0 * pos(k + 1, j) - pos(k, j)) / dt.powi(3);
                // Round-off in positions (~1e-15 rad) over dt³ is the only slack.
                let slack = 1e-13 / dt.powi(3);
                assert!(d3.abs() <= tol(lim.j[j]) + slack, "{name} around {k} joint {j}: Δ³q/dt³ = {d3}");
            }
        }
    }
    let (first, last) = (&p[0], &p[p.len() - 1]);
    let off = |x: &[f64], y: &[f64]| x.iter().zip(y).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
    assert!(off(&first.positions, start) <= 1e-9 && off(&last.positions, goal) <= 1e-9, "{name}: endpoints");
    for pt in [first, last] {
        let rest = pt.velocities.iter().chain(&pt.accelerations).all(|x| *x == 0.0);
        assert!(rest, "{name}: not at rest at t = {}", pt.time_from_start);
    }
}

/// A Python with `ruckig`, or `None` (a panic when `EYRIE_REQUIRE_RUCKIG` is set).
fn python() -> Option<PathBuf> {
    let venv = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(".venv/bin/python");
    let candidates = std::env::var_os("EYRIE_PYTHON").map(PathBuf::from).into_iter().chain([venv]);
    for p in candidates {
        let ok = Command::new(&p).args(["-c", "import ruckig"]).stderr(Stdio::null()).status();
        if ok.is_ok_and(|s| s.success()) {
            return Some(p);
        }
    }
    assert!(std::env::var_os("EYRIE_REQUIRE_RUCKIG").is_none(), "EYRIE_REQUIRE_RUCKIG is set but no Python has ruckig");
    None
}

/// `(phase, time, off_line)` per case from tests/ruckig_reference.py.
fn ruckig(python: &PathBuf, cases: &serde_json::Value) -> Vec<(f64, f64, f64)> {
    let script = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/ruckig_reference.py");
    let mut child =
        Command::new(python).arg(script).stdin(Stdio::piped()).stdout(Stdio::piped()).spawn().expect("start python");
    child.stdin.take().expect("stdin").write_all(cases.to_string().as_bytes()).expect("write cases");
    let out = child.wait_with_output().expect("ruckig output");
    assert!(out.status.success(), "ruckig_reference.py failed");
    String::from_utf8(out.stdout)
        .expect("utf-8")
        .lines()
        .map(|l| {
            let v: serde_json::Value = serde_json::from_str(l).expect("json line");
            let f = |k: &str| v[k].as_f64().expect("number");
            (f("phase"), f("time"), f("off_line"))
        })
        .collect()
}

#[test]
fn straight_moves_take_at_most_two_percent_longer_than_ruckig_phase_synchronised() {
    let Some(python) = python() else {
        eprintln!("skipped: no Python with ruckig (set EYRIE_PYTHON, or install it into .venv)");
        return;
    };
    let mut rng = Rng(12);
    let dt = 0.002; // UR e-Series servoj period
    let mut cases = Vec::new();
    for case in 0..40 {
        let start: Vec<f64> = (0..6).map(|_| rng.range(-2.0, 2.0)).collect();
        let goal: Vec<f64> = start.iter().map(|s| s + rng.range(-2.5, 2.5)).collect();
        // Half with the same limits on every joint, half with per-joint limits.
        let (v, a, j): (Vec<f64>, Vec<f64>, Vec<f64>) = if case % 2 == 0 {
            let (v, a, j) = (rng.range(0.5, 3.2), rng.range(1.0, 15.0), rng.range(5.0, 200.0));
            (vec![v; 6], vec![a; 6], vec![j; 6])
        } else {
            (
                (0..6).map(|_| rng.range(0.5, 3.2)).collect(),
                (0..6).map(|_| rng.range(1.0, 15.0)).collect(),
                (0..6).map(|_| rng.range(5.0, 200.0)).collect(),
            )
        };
        cases.push((start, goal, v, a, j));
    }
    let json: Vec<_> = cases
        .iter()
        .map(|(s, g, v, a, j)| serde_json::json!({"start": s, "goal": g, "v": v, "a": a, "j": j}))
        .collect();
    let reference = ruckig(&python, &serde_json::Value::Array(json));
    assert_eq!(reference.len(), cases.len());
    eprintln!("| case | limits | Eyrie (s, dt = 2 ms) | Ruckig Phase (s) | ratio | Phase is a straight line |");
    eprintln!("| --- | --- | --- | --- | --- | --- |");
    let mut straight = 0;
    let mut worst: f64 = 0.0;
    for (k, ((start, goal, v, a, j), (phase, time, off_line))) in cases.iter().zip(&reference).enumerate() {
        let path = [start.clone(), goal.clone()];
        let timed = time_path_jerk(&path, v, a, j, 1.0, 1.0, dt, 100_000).expect("timed");
        let (traj, used) = timed.sampled((1..=6).map(|i| format!("j{i}")).collect(), dt, 100_000);
        assert_eq!(used, dt);
        assert_controller_ready(&format!("case {k}"), &traj, dt, &Limits { v, a, j }, start, goal);
        // Ruckig's time synchronisation relaxes the straight line: a lower bound on any timing.
        assert!(traj.duration >= time * (1.0 - 1e-9), "case {k}: {} below Ruckig Time {time}", traj.duration);
        let is_line = *off_line < 1e-6;
        let ratio = traj.duration / phase;
        if is_line {
            straight += 1;
            // Phase synchronisation on a straight line is the time-optimal straight motion: never
            // beaten (our unrounded optimum equals it), and matched within 2 %.
            assert!(timed.duration() >= phase * (1.0 - 1e-9), "case {k}: {} beats Ruckig {phase}", timed.duration());
            // Before rounding to whole periods: the S-curve's own duration is Ruckig's.
            let bound = |l: &[f64]| {
                l.iter().zip(start.iter().zip(goal)).map(|(l, (s, g))| l / (g - s).abs()).fold(f64::INFINITY, f64::min)
            };
            let optimum = SCurve::rest_to_rest(1.0, bound(v), bound(a), bound(j)).duration();
            assert!((optimum / phase - 1.0).abs() < 1e-6, "case {k}: S-curve {optimum} vs Ruckig Phase {phase}");
            assert!(ratio <= 1.02, "case {k}: {} vs Ruckig Phase {phase}", traj.duration);
            worst = worst.max(ratio);
        }
        let kind = if k % 2 == 0 { "uniform" } else { "per joint" };
        eprintln!("| {k} | {kind} | {:.4} | {phase:.4} | {ratio:.4} | {is_line} |", traj.duration);
    }
    eprintln!("straight (phase-synchronised) cases: {straight} of {}; worst ratio {worst:.4}", cases.len());
    assert!(straight >= cases.len() / 2, "only {straight} Ruckig Phase results are straight lines");
}

fn jerk_request(scenario: &str, jerk: f64) -> PlanRequest {
    PlanRequest {
        scenario: Some(scenario.to_owned()),
        limits: Some(JointRateLimits { max_jerk: Some(vec![jerk; 6]), ..Default::default() }),
        dt: 0.008,
        ..PlanRequest::default()
    }
}

#[test]
fn arm_scenarios_with_a_jerk_limit_are_controller_ready() {
    let arm = eyrie::kinematics::ArmSpec::paper();
    for s in scenarios::with_prefix("arm/").take(3) {
        let request = jerk_request(&s.name, 40.0);
        let result = execute(&request, &mut RunControl::none()).unwrap_or_else(|e| panic!("{}: {e}", s.name));
        let traj = result.trajectory.as_ref().expect("trajectory");
        let joints = result.path.joints.as_ref().expect("joints");
        let lim = Limits { v: &arm.max_velocity, a: &arm.max_acceleration, j: &[40.0; 6] };
        assert_controller_ready(&s.name, traj, 0.008, &lim, &joints[0], &joints[joints.len() - 1]);
        // Never slower than stopping at every corner; when that is the timing, every corner of
        // the certified path is an exact stop on the grid (tests/motion/jerk_blend.rs checks
        // the motions that pass their corners).
        let stopping =
            time_path_jerk(joints, &arm.max_velocity, &arm.max_acceleration, &[40.0; 6], 1.0, 1.0, 0.008, 100_000)
                .expect("timed")
                .sampled(arm.joint_names(), 0.008, 100_000)
                .0
                .duration;
        assert!(traj.duration <= stopping, "{}: {} s, stopping takes {stopping} s", s.name, traj.duration);
        eprintln!("{}: {} waypoints, {:.3} s (stopping at each: {stopping:.3} s)", s.name, joints.len(), traj.duration);
        if traj.duration < stopping {
            continue;
        }
        for q in &joints[1..joints.len() - 1] {
            let at = traj.points.iter().find(|p| p.positions.iter().zip(q).all(|(a, b)| (a - b).abs() < 1e-12));
            let at = at.unwrap_or_else(|| panic!("{}: no sample at the corner {q:?}", s.name));
            assert!(at.velocities.iter().chain(at.accelerations).all(|x| x.abs() < 1e-9), "{}: moving", s.name);
        }
    }
}

#[test]
fn without_a_jerk_limit_the_samples_are_on_the_grid_too() {
    let s = scenarios::with_prefix("arm/").next().expect("an arm scenario");
    let request = PlanRequest { scenario: Some(s.name.clone()), dt: 0.008, ..PlanRequest::default() };
    let result = execute(&request, &mut RunControl::none()).expect("planned");
    let traj = result.trajectory.as_ref().expect("trajectory");
    for (k, p) in traj.points.iter().enumerate() {
        assert_eq!(p.time_from_start, k as f64 * 0.008, "sample {k}");
    }
    let last = &traj.points.last().expect("points").to_point();
    assert!(last.velocities.iter().chain(&last.accelerations).all(|x| *x == 0.0));
}

#[test]
fn bad_limits_name_the_field() {
    let field = |limits: JointRateLimits| {
        let name = &scenarios::with_prefix("arm/").next().expect("an arm scenario").name;
        let request = PlanRequest { limits: Some(limits), ..jerk_request(name, 1.0) };
        match execute(&request, &mut RunControl::none()) {
            Err(PlanError::InvalidRequest { field, .. }) => field,
            other => panic!("expected INVALID_REQUEST, got {other:?}"),
        }
    };
    let jerk = |j: Vec<f64>| JointRateLimits { max_jerk: Some(j), ..Default::default() };
    assert_eq!(field(jerk(vec![1.0, 1.0, 0.0, 1.0, 1.0, 1.0])), "limits.max_jerk[2]");
    assert_eq!(field(jerk(vec![1.0; 5])), "limits.max_jerk");
    assert_eq!(field(jerk(vec![1.0, f64::NAN, 1.0, 1.0, 1.0, 1.0])), "limits.max_jerk[1]");
    let v = JointRateLimits { max_velocity: Some(vec![1.0, 1.0, 1.0, 1.0, 1.0, 2e6]), ..Default::default() };
    assert_eq!(field(v), "limits.max_velocity[5]");
}
