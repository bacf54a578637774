//! Tool geometry of a D-H arm (`tool_shapes`) and self-collision along the path, checked with
//! the test's own model: a standard D-H product written out here, capsules along each link's
//! `d` and `a` offsets, the gripper posed on the flange, and parry distances between them.

use eyrie::collision::certificate::{MotionBound, Scratch, certify_edge};
use eyrie::collision::model::CollisionModel;
use eyrie::geometry::{Obstacle, Pose, ShapeKind, Sphere};
use eyrie::kinematics::{ArmInput, ArmSpec};
use eyrie::optimize::RunControl;
use eyrie::pipeline::{PlanError, PlanRequest, execute};
use eyrie::scenarios;
use parry3d_f64::math::{Matrix, Pose as Iso, Rot3, Vector};
use parry3d_f64::query;
use parry3d_f64::shape::{Ball, Capsule, Cuboid, Shape};

type V = [f64; 3];

/// The test's gripper: a box of `size` (mm) centred `offset` mm along the flange's z axis.
struct Gripper {
    size: V,
    offset: f64,
}

impl Gripper {
    fn obstacle(&self) -> Obstacle {
        Obstacle {
            shape: Some(ShapeKind::Box),
            size: Some(self.size),
            pose: Some(Pose { position: [0.0, 0.0, self.offset], quaternion: [0.0, 0.0, 0.0, 1.0] }),
            ..Obstacle::default()
        }
    }

    fn arm(&self) -> ArmSpec {
        ArmSpec { tool_shapes: vec![self.obstacle()], ..ArmSpec::paper() }
    }

    fn shape(&self) -> Cuboid {
        Cuboid::new(Vector::from_array(self.size) * 0.5)
    }

    /// The box's world pose for the flange pose `flange`.
    fn pose(&self, flange: &Iso) -> Iso {
        *flange * Iso::from_translation(Vector::new(0.0, 0.0, self.offset))
    }
}

/// Standard D-H: the skeleton (base, then per joint the point after `d` and the frame origin)
/// and the flange pose.
fn fk(arm: &ArmSpec, q: &[f64]) -> (Vec<V>, Iso) {
    let mut t = [[1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0]];
    let mut pts = vec![[0.0; 3]];
    for (row, &qi) in arm.dh.iter().zip(q) {
        let z = [t[0][2], t[1][2], t[2][2]];
        let o = [t[0][3], t[1][3], t[2][3]];
        pts.push([o[0] + z[0] * row.d, o[1] + z[1] * row.d, o[2] + z[2] * row.d]);
        let (st, ct) = (qi + row.theta_offset).sin_cos();
        let (sa, ca) = row.alpha.sin_cos();
        let m = [[ct, -st * ca, st * sa, row.a * ct], [st, ct * ca, -ct * sa, row.a * st], [0.0, sa, ca, row.d]];
        let mut n = [[0.0; 4]; 3];
        for i in 0..3 {
            for j in 0..4 {
                n[i][j] = (0..3).map(|k| t[i][k] * m[k][j]).sum::<f64>() + if j == 3 { t[i][3] } else { 0.0 };
            }
        }
        t = n;
        pts.push([t[0][3], t[1][3], t[2][3]]);
    }
    let col = |k: usize| Vector::new(t[0][k], t[1][k], t[2][k]);
    let rot = Rot3::from_mat3(&Matrix::from_cols(col(0), col(1), col(2))).normalize();
    (pts, Iso::from_parts(col(3), rot))
}

/// The link (1-based joint index) that carries skeleton segment `s`: segments `2k`, `2k + 1`
/// (`d` and `a` of row `k + 1`) turn with joint `k + 1`.
fn link_of(s: usize) -> usize {
    s / 2 + 1
}

fn distance(pa: &Iso, a: &dyn Shape, pb: &Iso, b: &dyn Shape) -> f64 {
    query::distance(pa, a, pb, b).expect("supported pair").distance
}

fn capsule(a: V, b: V, r: f64) -> (Iso, Capsule) {
    (Iso::identity(), Capsule::new(Vector::from_array(a), Vector::from_array(b), r))
}

/// Smallest distance (mm, 0 when touching or overlapping) of the arm's capsules of radius `r`
/// and, when given, the gripper to the spheres.
fn obstacle_distance(arm: &ArmSpec, q: &[f64], r: f64, gripper: Option<&Gripper>, spheres: &[Sphere]) -> f64 {
    let (pts, flange) = fk(arm, q);
    let mut min = f64::INFINITY;
    for s in spheres {
        let ball = (Iso::from_translation(Vector::from_array(s.center)), Ball::new(s.radius));
        for w in pts.windows(2) {
            let (p, c) = capsule(w[0], w[1], r);
            min = min.min(distance(&p, &c, &ball.0, &ball.1));
        }
        if let Some(g) = gripper {
            min = min.min(distance(&g.pose(&flange), &g.shape(), &ball.0, &ball.1));
        }
    }
    min
}

/// True when the arm overlaps itself, from the model's definition: the capsules' surfaces lie
/// half a radius inside them, so two capsules of links more than one joint apart collide when
/// their half-radius capsules touch; the gripper (no inset) against the half-radius capsules of
/// every link but the last two.
fn self_collides(arm: &ArmSpec, q: &[f64], r: f64, gripper: Option<&Gripper>) -> bool {
    let (pts, flange) = fk(arm, q);
    let segs: Vec<(usize, V, V)> = pts
        .windows(2)
        .enumerate()
        .filter(|(_, w)| (0..3).map(|k| (w[1][k] - w[0][k]).powi(2)).sum::<f64>() > 1e-12)
        .map(|(s, w)| (link_of(s), w[0], w[1]))
        .collect();
    let n = arm.dof();
    let overlap = |d: f64| d <= 1e-9;
    for (i, a) in segs.iter().enumerate() {
        for b in &segs[i + 1..] {
            if a.0.abs_diff(b.0) > 1 {
                let (pa, ca) = capsule(a.1, a.2, 0.5 * r);
                let (pb, cb) = capsule(b.1, b.2, 0.5 * r);
                if overlap(distance(&pa, &ca, &pb, &cb)) {
                    return true;
                }
            }
        }
        if let Some(g) = gripper
            && a.0 + 1 < n
        {
            let (pa, ca) = capsule(a.1, a.2, 0.5 * r);
            if overlap(distance(&pa, &ca, &g.pose(&flange), &g.shape())) {
                return true;
            }
        }
    }
    false
}

fn dh(arm: ArmSpec) -> Option<ArmInput> {
    Some(ArmInput::Dh(arm))
}

#[test]
fn an_obstacle_on_the_gripper_only_is_a_start_collision_naming_the_tool_shape() {
    let s = scenarios::find("arm/a0").expect("a0");
    let q = s.start.joints.clone().expect("joints");
    let gripper = Gripper { size: [60.0, 60.0, 120.0], offset: 80.0 };
    let (_, flange) = fk(&ArmSpec::paper(), &q);
    let tip = flange * Vector::new(0.0, 0.0, 120.0);
    let ball = Sphere { center: tip.to_array(), radius: 15.0 };
    let mut spheres = s.obstacles.clone();
    spheres.push(ball);
    // The premise, from the test's own model: the bare arm misses the ball, the gripper holds it.
    assert!(obstacle_distance(&ArmSpec::paper(), &q, 30.0, None, &spheres) > 10.0);
    assert_eq!(obstacle_distance(&ArmSpec::paper(), &q, 30.0, Some(&gripper), &[ball]), 0.0);
    let request = |arm: ArmSpec| PlanRequest {
        scenario: Some("arm/a0".into()),
        arm: dh(arm),
        obstacles: Some(spheres.iter().copied().map(Into::into).collect()),
        ..PlanRequest::default()
    };
    match execute(&request(gripper.arm()), &mut RunControl::none()).expect_err("the gripper holds the ball") {
        PlanError::EndpointContact { endpoint: "start", link_name, obstacle, distance, .. } => {
            assert_eq!(link_name, "tool_shapes[0]");
            assert_eq!(obstacle, 1);
            assert!(distance < 0.0);
        }
        other => panic!("expected START_IN_COLLISION on tool_shapes[0], got {other:?}"),
    }
    // The bare arm: no start collision (the plan may go either way around the new ball).
    if let Err(e) = execute(&request(ArmSpec::paper()), &mut RunControl::none()) {
        assert!(!matches!(e, PlanError::EndpointContact { endpoint: "start", .. }), "{e}");
    }
}

#[test]
fn a_plan_with_a_gripper_is_collision_free_under_a_dense_independent_check() {
    let gripper = Gripper { size: [50.0, 50.0, 80.0], offset: 45.0 };
    let arm = gripper.arm();
    for name in ["arm/a0", "arm/a2"] {
        let s = scenarios::find(name).expect("scenario");
        let request = PlanRequest { scenario: Some(name.into()), arm: dh(arm.clone()), ..PlanRequest::default() };
        let result = execute(&request, &mut RunControl::none()).unwrap_or_else(|e| panic!("{name}: {e}"));
        let traj = result.trajectory.as_ref().expect("a trajectory");
        let radius = s.link_radius.expect("arm scenarios give the link radius");
        let mut worst = f64::INFINITY;
        let mut checked = 0;
        for w in traj.points.to_points().windows(2) {
            let (a, b) = (&w[0].positions, &w[1].positions);
            // The gripper's far corner moves at most about 1 mm per sub-step.
            let far = |q: &[f64]| {
                let (_, f) = fk(&arm, q);
                f * Vector::new(25.0, 25.0, 85.0)
            };
            let n = ((far(a).distance(far(b))).ceil() as usize).max(1);
            for i in 0..=n {
                let t = i as f64 / n as f64;
                let q: Vec<f64> = a.iter().zip(b).map(|(x, y)| x + t * (y - x)).collect();
                worst = worst.min(obstacle_distance(&arm, &q, radius, Some(&gripper), &s.obstacles));
                assert!(!self_collides(&arm, &q, radius, Some(&gripper)), "{name}: self-collision at {q:?}");
                checked += 1;
            }
        }
        assert!(checked > 100, "{name}: {checked} checks");
        assert!(worst > 0.0, "{name}: the arm or its gripper touches a sphere ({worst} mm)");
        assert!(result.path.collision_free, "{name}");
    }
}

/// A small deterministic generator (64-bit LCG), uniform in [0, 1).
struct Lcg(u64);

impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

#[test]
fn the_certificate_never_certifies_an_edge_dense_sampling_finds_in_self_collision() {
    let gripper = Gripper { size: [60.0, 60.0, 100.0], offset: 55.0 };
    let arm = gripper.arm();
    let r = arm.link_radius;
    let model = CollisionModel::for_arm(&arm, &[], 0.0, true);
    let bound = MotionBound::for_model(&model);
    let mut rng = Lcg(10);
    let mut scratch = Scratch::default();
    let (mut hits, mut certified) = (0, 0);
    for _ in 0..400 {
        let qa: Vec<f64> = (0..6).map(|_| (rng.next() - 0.5) * 2.0 * std::f64::consts::PI).collect();
        let qb: Vec<f64> = qa.iter().map(|a| a + (rng.next() - 0.5) * 3.0).collect();
        if self_collides(&arm, &qa, r, Some(&gripper)) || self_collides(&arm, &qb, r, Some(&gripper)) {
            continue;
        }
        let dense = (0..=400).any(|i| {
            let t = i as f64 / 400.0;
            let q: Vec<f64> = qa.iter().zip(&qb).map(|(a, b)| a + t * (b - a)).collect();
            self_collides(&arm, &q, r, Some(&gripper))
        });
        let check = certify_edge(&model, &bound, &qa, &qb, &mut scratch);
        if dense {
            hits += 1;
            assert!(!check.is_free(), "certified {qa:?} -> {qb:?}, which dense sampling finds in self-collision");
        } else if check.is_free() {
            certified += 1;
        }
    }
    // Both kinds occur, so the assertion above was put to the test.
    assert!(hits >= 10 && certified >= 10, "{hits} colliding edges, {certified} certified edges");
}

#[test]
fn self_collision_off_certifies_what_only_self_collision_blocks() {
    let arm = ArmSpec::paper();
    let on = CollisionModel::for_arm(&arm, &[], 0.0, true);
    let off = CollisionModel::for_arm(&arm, &[], 0.0, false);
    let mut rng = Lcg(3);
    let mut scratch = Scratch::default();
    let mut found = 0;
    for _ in 0..300 {
        let qa: Vec<f64> = (0..6).map(|_| (rng.next() - 0.5) * 2.0 * std::f64::consts::PI).collect();
        let qb: Vec<f64> = qa.iter().map(|a| a + (rng.next() - 0.5) * 3.0).collect();
        if self_collides(&arm, &qa, 30.0, None) || self_collides(&arm, &qb, 30.0, None) {
            continue;
        }
        let dense = (0..=200).any(|i| {
            let t = i as f64 / 200.0;
            let q: Vec<f64> = qa.iter().zip(&qb).map(|(a, b)| a + t * (b - a)).collect();
            self_collides(&arm, &q, 30.0, None)
        });
        if dense {
            found += 1;
            assert!(!certify_edge(&on, &MotionBound::for_model(&on), &qa, &qb, &mut scratch).is_free());
            assert!(certify_edge(&off, &MotionBound::for_model(&off), &qa, &qb, &mut scratch).is_free());
        }
    }
    assert!(found >= 5, "{found} edges in self-collision");
}
