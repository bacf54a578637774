//! Numerical IK on TRAC-IK's protocol, with the closed form switched off: 10,000 random reachable
//! poses of the paper's arm (FK of random configurations), 1e-5 tolerance (mm and rad, tighter
//! than TRAC-IK's metres), a 5 ms timeout, a mid-range seed. TRAC-IK reports 99.55% on a UR5.
//!
//! The 5 ms wall clock is only meaningful for optimised code, so the full protocol runs in
//! release builds (`cargo test --release`, the project's test command). A debug build (our crate
//! at opt-level 0, about 100× slower) runs 1,000 poses with the wall clock widened to 250 ms, to
//! check correctness rather than speed.

use std::time::Duration;

use eyrie::kinematics::ik::joint_wrap::mid_range;
use eyrie::kinematics::ik::numeric::NumericOptions;
use eyrie::kinematics::ik::pose_error::pose_distance;
use eyrie::kinematics::ik::{IkMethod, solve_with};
use eyrie::kinematics::robot::fk::flange_frame;
use eyrie::kinematics::{ArmSpec, tool_pose};
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};

#[test]
fn trac_ik_protocol_success_rate() {
    let arm = ArmSpec::paper();
    let seed = mid_range(&arm.joint_limits);
    let options = NumericOptions {
        position_tolerance: 1e-5,
        rotation_tolerance: 1e-5,
        timeout: Duration::from_millis(if cfg!(debug_assertions) { 250 } else { 5 }),
        ..NumericOptions::default()
    };
    let mut rng = StdRng::seed_from_u64(2024);
    let poses = if cfg!(debug_assertions) { 1_000 } else { 10_000 };
    let mut solved = 0;
    for i in 0..poses {
        let q: Vec<f64> = arm.joint_limits.iter().map(|l| rng.random_range(l.min..l.max)).collect();
        let target = tool_pose(&arm, &q);
        let options = NumericOptions { rng_seed: i, ..options };
        let r = solve_with(&arm, &target, Some(&seed), IkMethod::Numeric, &options).expect("valid request");
        assert_eq!(r.method, IkMethod::Numeric);
        if let Some(s) = r.best() {
            let (dp, dr) = pose_distance(&flange_frame(&arm, &s.joints), &flange_frame(&arm, &q));
            assert!(dp <= 1e-5 && dr <= 1e-5, "claimed solution off by {dp} mm, {dr} rad");
            assert!(s.joints.iter().zip(&arm.joint_limits).all(|(v, l)| *v >= l.min && *v <= l.max));
            solved += 1;
        }
    }
    let rate = solved as f64 / poses as f64;
    println!("TRAC-IK protocol: {solved}/{poses} = {:.2}%", 100.0 * rate);
    assert!(rate >= 0.995, "success rate {:.2}%", 100.0 * rate);
}
