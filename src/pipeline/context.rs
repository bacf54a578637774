//! One plan's context, built once by [`super::execute`] and passed to the mode that plans it:
//! the request and its validated form, the robot it plans with, the collision model of its
//! motions (built once, on first use), the optimiser settings of arm mode, the clock and the
//! deadline.

use std::cell::OnceCell;
use std::time::{Duration, Instant};

use super::validated::Validated;
use super::{PlanRequest, PlanSpec};
use crate::collision::model::CollisionModel;
use crate::kinematics::Robot;
use crate::kinematics::resolved::RobotForm;
use crate::math::Real;
use crate::motion::search::arm_plan::ArmSettings;

/// What every stage of one plan reads.
pub struct PlanContext<'a> {
    /// The request as it came.
    pub request: &'a PlanRequest,
    /// Its validated form.
    pub valid: &'a Validated,
    /// The robot every motion is planned with (resolved by validation).
    pub robot: &'a Robot,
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
            robot: &valid.robot,
            model: OnceCell::new(),
            started,
            deadline: request.deadline_ms.map(|ms| started + Duration::from_millis(ms)),
        }
    }

    /// The collision model of every motion, as arm mode checks it: a URDF arm's bodies, else
    /// the D-H capsules and tool shapes; with the arm's self pairs when `self_collision` (the
    /// default).
    pub fn model(&self) -> &CollisionModel {
        self.model.get_or_init(|| motion_model(self.request, self.valid))
    }

    /// The robot and the collision model, for a caller that keeps them past the plan.
    pub fn into_robot_and_model(self) -> (Robot, CollisionModel) {
        let model = match self.model.into_inner() {
            Some(m) => m,
            None => motion_model(self.request, self.valid),
        };
        (self.robot.clone(), model)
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

/// The collision model of `request`'s motions with the validated robot.
fn motion_model(request: &PlanRequest, valid: &Validated) -> CollisionModel {
    let (spheres, solids, clearance) = (&valid.obstacles, valid.solids.clone(), request.clearance);
    match valid.robot.form() {
        RobotForm::Urdf(m) => CollisionModel::from_robot_among(m, spheres, solids, clearance, request.self_collision),
        RobotForm::Dh(arm) => {
            CollisionModel::for_arm(arm, spheres, clearance, request.self_collision).with_solids(solids)
        }
    }
}
