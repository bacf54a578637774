//! One plan's context, built once by [`super::execute`] and passed to the mode that plans it:
//! the request and its validated form, the arm it plans with, the collision model of its
//! motions (built once, on first use), the optimiser settings of arm mode, the clock and the
//! deadline.

use std::cell::OnceCell;
use std::time::{Duration, Instant};

use super::validated::Validated;
use super::{PlanRequest, PlanSpec};
use crate::collision::model::CollisionModel;
use crate::kinematics::ArmSpec;
use crate::math::Real;
use crate::motion::endpoint::Kinematics;
use crate::motion::search::arm_plan::ArmSettings;

/// What every stage of one plan reads.
pub struct PlanContext<'a> {
    /// The request as it came.
    pub request: &'a PlanRequest,
    /// Its validated form.
    pub valid: &'a Validated,
    /// The arm every motion is planned with ([`arm_for`]).
    pub arm: ArmSpec,
    /// The collision model of every motion, built on first use.
    model: OnceCell<CollisionModel>,
    /// When planning started.
    pub started: Instant,
    /// When it must be done (`deadline_ms` after `started`).
    pub deadline: Option<Instant>,
}

impl<'a> PlanContext<'a> {
    /// The context of `spec`, planned from `started`.
    pub fn new(spec: &'a PlanSpec, started: Instant) -> Self {
        let (request, valid) = (spec.request(), spec.resolved());
        Self {
            request,
            valid,
            arm: arm_for(request, valid),
            model: OnceCell::new(),
            started,
            deadline: request.deadline_ms.map(|ms| started + Duration::from_millis(ms)),
        }
    }

    /// The collision model of every motion, as arm mode checks it: a URDF arm's bodies, else
    /// the D-H capsules and tool shapes; with the arm's self pairs when `self_collision` (the
    /// default).
    pub fn model(&self) -> &CollisionModel {
        self.model.get_or_init(|| motion_model(self.request, self.valid, &self.arm))
    }

    /// The arm and the collision model, for a caller that keeps them past the plan.
    pub fn into_arm_and_model(self) -> (ArmSpec, CollisionModel) {
        let model = match self.model.into_inner() {
            Some(m) => m,
            None => motion_model(self.request, self.valid, &self.arm),
        };
        (self.arm, model)
    }

    /// The kinematics of the arm: its URDF chain, else the D-H arm.
    pub fn kinematics(&self) -> Kinematics<'_> {
        match self.valid.robot.as_ref() {
            Some(r) => Kinematics::Robot(r),
            None => Kinematics::Dh(&self.arm),
        }
    }

    /// How arm mode searches: the request's optimiser, budget, seed, deadline and `refine`.
    pub fn arm_settings(&self) -> ArmSettings {
        let r = self.request;
        ArmSettings {
            algorithm: r.algorithm,
            population: r.population,
            iterations: r.iterations,
            waypoints: r.waypoints,
            seed: r.seed,
            deadline: self.deadline.zip(r.deadline_ms),
            refine: r.refine,
        }
    }

    /// True once the deadline has passed.
    pub fn deadline_passed(&self) -> bool {
        self.deadline.is_some_and(|d| Instant::now() >= d)
    }

    /// Time since planning started (ms).
    pub fn elapsed_ms(&self) -> Real {
        self.started.elapsed().as_secs_f64() * 1e3
    }
}

/// The arm `request` plans with: the validated arm, with the scenario's link radius when the
/// request gives no arm.
fn arm_for(request: &PlanRequest, valid: &Validated) -> ArmSpec {
    let mut arm = valid.arm.clone();
    // A built-in arm scenario fixes its capsule radius unless the request brings its own arm.
    if request.arm.is_none()
        && let Some(r) = request.scenario.as_deref().and_then(crate::scenarios::find).and_then(|s| s.link_radius)
    {
        arm.link_radius = r;
    }
    arm
}

/// The collision model of `request`'s motions with `arm`.
fn motion_model(request: &PlanRequest, valid: &Validated, arm: &ArmSpec) -> CollisionModel {
    let (spheres, solids, clearance) = (&valid.obstacles, valid.solids.clone(), request.clearance);
    match valid.robot.as_ref() {
        Some(r) => CollisionModel::from_robot_among(r.model(), spheres, solids, clearance, request.self_collision),
        None => CollisionModel::for_arm(arm, spheres, clearance, request.self_collision).with_solids(solids),
    }
}
