//! Forward kinematics against independent values: the two known poses of the paper's arm, the
//! arm scenarios' recorded tool positions, and a straight 4×4 D-H product written here.

use eyrie::kinematics::robot::fk::{DhChain, flange_frame, joint_frames};
use eyrie::kinematics::{ArmSpec, DhConvention, tool_pose};
use eyrie::scenarios;
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};

type M4 = [[f64; 4]; 4];

fn mul(a: &M4, b: &M4) -> M4 {
    let mut c = [[0.0; 4]; 4];
    for i in 0..4 {
        for j in 0..4 {
            c[i][j] = (0..4).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    c
}

/// Standard D-H, eq. (1): `Rz(θ) Tz(d) Tx(a) Rx(α)` written out as one matrix.
fn standard(theta: f64, d: f64, a: f64, alpha: f64) -> M4 {
    let (st, ct, sa, ca) = (theta.sin(), theta.cos(), alpha.sin(), alpha.cos());
    [[ct, -st * ca, st * sa, a * ct], [st, ct * ca, -ct * sa, a * st], [0.0, sa, ca, d], [0.0, 0.0, 0.0, 1.0]]
}

/// Craig's modified D-H: `Rx(α) Tx(a) Rz(θ) Tz(d)`.
fn modified(theta: f64, d: f64, a: f64, alpha: f64) -> M4 {
    let (st, ct, sa, ca) = (theta.sin(), theta.cos(), alpha.sin(), alpha.cos());
    [[ct, -st, 0.0, a], [st * ca, ct * ca, -sa, -sa * d], [st * sa, ct * sa, ca, ca * d], [0.0, 0.0, 0.0, 1.0]]
}

fn straight_product(arm: &ArmSpec, q: &[f64]) -> M4 {
    let mut t: M4 = [[1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0]];
    for (row, &qi) in arm.dh.iter().zip(q) {
        let link = match arm.convention {
            DhConvention::Standard => standard(qi + row.theta_offset, row.d, row.a, row.alpha),
            DhConvention::Modified => modified(qi + row.theta_offset, row.d, row.a, row.alpha),
        };
        t = mul(&t, &link);
    }
    t
}

#[test]
fn zero_configuration_is_the_known_pose() {
    let f = flange_frame(&ArmSpec::paper(), &[0.0; 6]);
    let want_rows = [[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]];
    for (i, row) in want_rows.iter().enumerate() {
        for (j, &v) in row.iter().enumerate() {
            assert!((f.rotation[(i, j)] - v).abs() < 1e-12);
        }
    }
    assert!((f.origin.x).abs() < 1e-9 && (f.origin.y + 174.0).abs() < 1e-9 && (f.origin.z - 530.0).abs() < 1e-9);
}

#[test]
fn second_known_configuration_is_the_known_position() {
    let p = tool_pose(&ArmSpec::paper(), &[0.1, -0.5, 1.0, 0.3, 1.2, -0.4]).translation.vector;
    let want = [63.833, -124.892, 457.902];
    for k in 0..3 {
        assert!((p[k] - want[k]).abs() < 1e-3, "{p:?}");
    }
}

#[test]
fn arm_scenarios_tool_positions_match_their_joints() {
    let arm = ArmSpec::paper();
    let all: Vec<_> = scenarios::with_prefix("arm/").collect();
    assert!(!all.is_empty());
    for s in all {
        for (ep, tool) in [(&s.start, s.start_tool), (&s.goal, s.goal_tool)] {
            let (Some(q), Some(tool)) = (ep.joints.as_ref(), tool) else { panic!("{} lacks joints or tool", s.name) };
            let p = tool_pose(&arm, q).translation.vector;
            for k in 0..3 {
                assert!((p[k] - tool[k]).abs() < 2e-3, "{}: {p:?} vs {tool:?}", s.name);
            }
        }
    }
}

#[test]
fn random_configurations_match_a_straight_dh_product_in_both_conventions() {
    let mut rng = StdRng::seed_from_u64(11);
    let mut arm = ArmSpec::paper();
    for convention in [DhConvention::Standard, DhConvention::Modified] {
        arm.convention = convention;
        let chain = DhChain::new(&arm);
        for _ in 0..2_000 {
            let q: Vec<f64> = (0..6).map(|_| rng.random_range(-6.3..6.3)).collect();
            let want = straight_product(&arm, &q);
            let frames = joint_frames(&arm, &q);
            for f in [flange_frame(&arm, &q), chain.flange(&q), frames[6]] {
                for (i, row) in want.iter().take(3).enumerate() {
                    assert!((f.origin[i] - row[3]).abs() < 1e-9, "{convention:?} {q:?}");
                    for (j, &v) in row.iter().take(3).enumerate() {
                        assert!((f.rotation[(i, j)] - v).abs() < 1e-12);
                    }
                }
            }
        }
    }
}
