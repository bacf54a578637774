//! Building a job's [`Scene`] from the spec it was submitted with and what it produced.

use parry3d_f64::math::{Pose, Vector};
use parry3d_f64::shape::Segment;

use super::bodies::{frame7, scene_robot};
use super::clearance::{locate, obstacle_name, obstacle_shape, points};
use super::joints::{even_indices, series};
use super::{
    BodyShape, ClearanceMark, MAX_SCENE_FRAMES, MAX_TOOL_PATH_POINTS, Scene, SceneFailure, SceneFrame, SceneObstacle,
};
use crate::collision::model::Contact;
use crate::geometry::{Obstacle, ShapeKind};
use crate::jobs::{JobOutput, JobSpec, JobStatus, JobView};
use crate::math::Real;
use crate::pipeline::drawing::PlanGeometry;
use crate::pipeline::validated::Validated;
use crate::pipeline::{Mode, PlanResult, PlanSpec};

/// Why a job has no scene.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum SceneError {
    /// A benchmark job: no single plan to draw.
    #[error("a benchmark job has no scene; only plan jobs do")]
    NotAPlan,
}

/// Every obstacle of `valid` in request order, named as errors name them.
fn obstacles(valid: &Validated) -> Vec<SceneObstacle> {
    let spheres = valid.obstacles.iter().enumerate().map(|(k, s)| (valid.solids.sphere_index(k), Obstacle::from(*s)));
    let solids = valid.solids.all().iter().zip(valid.solids.specs()).map(|(s, spec)| (s.index, spec.clone()));
    let mut all: Vec<SceneObstacle> = spheres
        .chain(solids)
        .map(|(index, obstacle)| SceneObstacle {
            index,
            name: obstacle_name(valid, index),
            hull: convex_hull_of(&obstacle),
            obstacle,
        })
        .collect();
    all.sort_by_key(|o| o.index);
    all
}

/// The hull of a `convex` obstacle's vertices.
fn convex_hull_of(o: &Obstacle) -> Option<BodyShape> {
    if o.shape != Some(ShapeKind::Convex) {
        return None;
    }
    let points: Vec<Vector> = o.vertices.as_ref()?.iter().map(|p| Vector::from_array(*p)).collect();
    let (vertices, triangles) = parry3d_f64::transformation::convex_hull(&points);
    Some(BodyShape::Mesh { vertices: vertices.iter().map(|v| v.to_array()).collect(), triangles })
}

/// `points` thinned to at most `n`, evenly, ends kept.
fn thin(points: &[[Real; 3]], n: usize) -> Vec<[Real; 3]> {
    even_indices(points.len(), n).into_iter().map(|i| points[i]).collect()
}

/// The frame of sample `sample` at time `time` with joints `q` (rad).
fn frame_at(g: &PlanGeometry, sample: usize, time: Real, q: &[Real]) -> SceneFrame {
    let mut scratch = Vec::new();
    SceneFrame {
        sample,
        time,
        joints: q.to_vec(),
        links: g.links.link_frames(q).iter().map(frame7).collect(),
        tool: g.model.tool_point(q, &mut scratch).to_array(),
    }
}

/// A mark for `contact` at `q`, located on the robot's shapes.
fn mark(g: &PlanGeometry, valid: &Validated, q: &[Real], contact: &Contact, clearance: Real) -> Option<ClearanceMark> {
    let at = locate(&g.links, &g.model, valid, q, contact)?;
    Some(ClearanceMark {
        distance: contact.distance(),
        clearance,
        plan_min_clearance: None,
        frame: None,
        time: None,
        pair: at.pair,
        kind: at.kind.to_owned(),
        point: at.point,
        other_point: at.other_point,
    })
}

/// The closest approach over `frames` (arm mode).
fn arm_clearance(g: &PlanGeometry, valid: &Validated, frames: &[SceneFrame], clearance: Real) -> Option<ClearanceMark> {
    let (k, contact) = frames
        .iter()
        .enumerate()
        .filter_map(|(k, f)| g.model.closest_contact(&f.joints).map(|c| (k, c)))
        .min_by(|a, b| a.1.distance().total_cmp(&b.1.distance()))?;
    let frame = &frames[k];
    mark(g, valid, &frame.joints, &contact, clearance).map(|m| ClearanceMark {
        frame: Some(k),
        time: Some(frame.time),
        ..m
    })
}

/// The closest approach of the polyline `path` to any obstacle (point mode).
fn path_clearance(valid: &Validated, path: &[[Real; 3]], clearance: Real) -> Option<ClearanceMark> {
    let mut best: Option<(Real, usize, usize)> = None;
    for (e, w) in path.windows(2).enumerate() {
        let (a, b) = (w[0], w[1]);
        let spheres = valid.obstacles.iter().enumerate().map(|(k, s)| {
            let seg = Segment::new(Vector::from_array(a), Vector::from_array(b));
            let c = Vector::from_array(s.center);
            let d = parry3d_f64::query::PointQuery::distance_to_local_point(&seg, c, true) - s.radius;
            (d, valid.solids.sphere_index(k))
        });
        let solids = valid.solids.all().iter().map(|s| (s.segment_signed_distance(&a, &b), s.index));
        for (d, index) in spheres.chain(solids) {
            if best.is_none_or(|(x, _, _)| d < x) {
                best = Some((d, e, index));
            }
        }
    }
    let (d, e, index) = best?;
    let seg = Segment::new(Vector::from_array(path[e]), Vector::from_array(path[e + 1]));
    let (shape, pose) = obstacle_shape(valid, index)?;
    let (point, other_point) = points(&Pose::IDENTITY, &seg, &pose, shape.as_ref());
    Some(ClearanceMark {
        distance: d - clearance,
        clearance,
        plan_min_clearance: None,
        frame: None,
        time: None,
        pair: ["path".to_owned(), obstacle_name(valid, index)],
        kind: "obstacle".to_owned(),
        point,
        other_point,
    })
}

/// The failure of a failed job: its error, and the endpoint it names with the pair.
fn failure(job: &JobView, g: Option<&PlanGeometry>, valid: &Validated, clearance: Real) -> Option<SceneFailure> {
    if job.status != JobStatus::Failed {
        return None;
    }
    let error = job.error.clone()?;
    let endpoint = error.field.as_deref().filter(|f| *f == "start" || *f == "goal").map(str::to_owned);
    let pair = error.details.as_ref().and_then(|d| d.get("pair")).and_then(|p| {
        let p = p.as_array()?;
        Some([p.first()?.as_str()?.to_owned(), p.get(1)?.as_str()?.to_owned()])
    });
    let q = g.zip(endpoint.as_deref()).and_then(|(g, e)| if e == "start" { g.start.clone() } else { g.goal.clone() });
    let (frame, contact) = match (g, q) {
        (Some(g), Some(q)) => {
            let frame = frame_at(g, 0, 0.0, &q);
            let contact = g.model.closest_contact(&q).and_then(|c| mark(g, valid, &q, &c, clearance));
            (Some(frame), contact)
        }
        _ => (None, None),
    };
    Some(SceneFailure { error, endpoint, pair, frame, contact })
}

/// The result's own minimum clearance over the motion (mm): the trajectory's when there is
/// one, else the path's.
fn plan_min_clearance(r: &PlanResult) -> Option<Real> {
    r.trajectory.as_ref().and_then(|t| t.min_clearance).or(r.path.min_clearance)
}

/// The result of a plan job, once it has one.
fn plan_result(job: &JobView) -> Option<&PlanResult> {
    match &job.result {
        Some(JobOutput::Plan(r)) => Some(r),
        _ => None,
    }
}

/// The scene of plan job `job`, submitted as `spec`.
pub fn scene_of(job: &JobView, spec: &JobSpec) -> Result<Scene, SceneError> {
    let JobSpec::Plan(spec) = spec else { return Err(SceneError::NotAPlan) };
    Ok(plan_scene(job, spec))
}

fn plan_scene(job: &JobView, spec: &PlanSpec) -> Scene {
    let (request, valid) = (spec.request(), spec.resolved());
    let result = plan_result(job);
    let geometry = (valid.mode == Mode::Arm).then(|| PlanGeometry::of(spec));
    let g = geometry.as_ref();
    let trajectory = result.and_then(|r| r.trajectory.as_ref());
    let samples = trajectory.map_or(0, |t| t.points.len());
    let picked = even_indices(samples, MAX_SCENE_FRAMES);
    let mut frames: Vec<SceneFrame> = match (g, trajectory) {
        (Some(g), Some(t)) => picked
            .iter()
            .filter_map(|&i| Some((i, t.points.get(i)?)))
            .map(|(i, p)| frame_at(g, i, p.time_from_start, p.positions))
            .collect(),
        _ => Vec::new(),
    };
    if frames.is_empty()
        && job.status != JobStatus::Failed
        && let Some(g) = g
        && let Some(q) = &g.start
    {
        frames.push(frame_at(g, 0, 0.0, q));
    }
    let path = result.map(|r| r.path.points.clone()).unwrap_or_default();
    let tool_path = match result.and_then(|r| r.tool_path.as_deref()) {
        Some(p) => thin(p, MAX_TOOL_PATH_POINTS),
        None => thin(&path, MAX_TOOL_PATH_POINTS),
    };
    let clearance = match (g, result) {
        (Some(g), Some(_)) => arm_clearance(g, valid, &frames, request.clearance),
        (None, Some(_)) => path_clearance(valid, &path, request.clearance),
        _ => None,
    }
    .map(|m| ClearanceMark { plan_min_clearance: result.and_then(plan_min_clearance), ..m });
    let joints = match (g, trajectory) {
        (Some(g), Some(t)) => Some(series(
            t,
            &picked,
            g.robot.bounds(),
            (request.velocity_scaling, request.acceleration_scaling),
            result.and_then(|r| r.jerk_limit.as_deref()),
        )),
        _ => None,
    };
    Scene {
        job: job.id.to_string(),
        status: job.status,
        mode: valid.mode,
        obstacles: obstacles(valid),
        robot: g.map(|g| scene_robot(&g.links)),
        frames,
        trajectory_samples: samples,
        tool_path,
        path,
        start_point: valid.start_point,
        goal_point: valid.goal_point,
        joints,
        convergence: result.map(|r| r.convergence.clone()).unwrap_or_default(),
        clearance,
        failure: failure(job, g, valid, request.clearance),
    }
}
