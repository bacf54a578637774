//! A mesh robot's covering balls as a robot of its own, for sphere-speed checks.
//!
//! Every body of a mesh robot has balls ([`RobotBodies::collision_balls`]): a ball body is its
//! own ball, a convex hull (box, cylinder) is covered by the balls of
//! [`crate::geometry::ball_cover`], which contain it. [`Covering::of`] lays those balls out as
//! ball bodies on the same chain, links and checked link pairs, so the sphere hot loop
//! ([`crate::collision::fast`]) measures them. Since a body lies inside the union of its balls,
//! the smallest clearance of its balls is a lower bound of its own clearance, and the smallest
//! distance between the balls of two bodies a lower bound of their distance: a configuration
//! whose balls are free is free, and [`Covering::lower_bounds`] gives every body and pair a
//! lower bound that the exact check replaces only where it comes near.

use std::collections::HashMap;

use parry3d_f64::shape::SharedShape;

use crate::collision::bodies::{Body, RobotBodies};
use crate::kinematics::Frame;
use crate::math::Real;

/// A robot's balls as ball bodies, and which exact body and pair each stands for.
#[derive(Debug, Clone)]
pub struct Covering {
    /// The balls, as a robot of ball bodies (the same chain, links and checked link pairs).
    pub balls: RobotBodies,
    /// Per ball body, the body it is or covers (index into the robot's bodies).
    pub source: Vec<usize>,
    /// Per checked ball pair, the robot's pair it stands for (index into its pairs).
    pub pair_source: Vec<usize>,
}

impl Covering {
    /// The covering of `bodies`, `None` when the robot has no covering balls (no hull) or has
    /// world objects among its bodies.
    pub fn of(bodies: &RobotBodies) -> Option<Self> {
        // World objects among the bodies (attached objects) keep the exact path.
        if bodies.covers.is_empty() || bodies.world_from < bodies.bodies.len() {
            return None;
        }
        let mut ball_bodies = Vec::with_capacity(bodies.covers.len());
        let mut source = Vec::with_capacity(bodies.covers.len());
        for c in &bodies.covers {
            let of = bodies.bodies.get(c.body)?;
            source.push(c.body);
            ball_bodies.push(Body {
                link: of.link,
                frame: c.frame,
                local: Frame { rotation: crate::math::Mat3::identity(), origin: c.center },
                shape: SharedShape::ball(c.radius),
                ball: Some(c.radius),
                center: c.center,
                radius: c.radius,
                self_inset: of.self_inset,
            });
        }
        let balls = RobotBodies::from_parts(
            bodies.chain.clone(),
            bodies.link_names.clone(),
            ball_bodies,
            &bodies.link_pairs(),
            &[],
            bodies.travel.clone(),
        );
        let index: HashMap<(usize, usize), usize> = bodies.pairs.iter().enumerate().map(|(k, &p)| (p, k)).collect();
        let pair_source = balls
            .pairs
            .iter()
            .map(|&(i, j)| {
                let (a, b) = (source[i], source[j]);
                index.get(&(a, b)).or_else(|| index.get(&(b, a))).copied()
            })
            .collect::<Option<Vec<_>>>()?;
        Some(Self { balls, source, pair_source })
    }

    /// Per body and per pair of the robot, the smallest of its balls' clearances `ball_body`
    /// and of its ball pairs' distances `ball_pair` (mm): lower bounds of its own.
    pub fn lower_bounds(
        &self,
        ball_body: &[Real],
        ball_pair: &[Real],
        bodies: usize,
        pairs: usize,
        body_out: &mut Vec<Real>,
        pair_out: &mut Vec<Real>,
    ) {
        body_out.clear();
        body_out.resize(bodies, Real::INFINITY);
        for (&d, &b) in ball_body.iter().zip(&self.source) {
            if let Some(o) = body_out.get_mut(b) {
                *o = o.min(d);
            }
        }
        pair_out.clear();
        pair_out.resize(pairs, Real::INFINITY);
        for (&d, &k) in ball_pair.iter().zip(&self.pair_source) {
            if let Some(o) = pair_out.get_mut(k) {
                *o = o.min(d);
            }
        }
    }
}
