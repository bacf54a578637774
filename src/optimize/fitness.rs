//! The point problem's figures: length (eq. 26), exact collision (eq. 27), the paper's fitness
//! (eq. 28), clearance, and the graded objective with its analytic gradient.

use super::Objective;
use super::problem::PointProblem;
use crate::geometry::segment_sphere::{P3, closest, distance_gradient};
use crate::math::Real;

/// Collision loss coefficient of eq. (27) for a colliding path.
pub const COLLISION_COEFFICIENT: Real = 100.0;
/// Weight of the graded penalty: objective mm per mm of penetration depth. Above the largest
/// Lagrange multiplier of a tangency (about 4 for a polyline), so the graded objective's local
/// minima are collision-free (an exact penalty).
pub const PENALTY_WEIGHT: Real = 10.0;
#[inline]
fn norm(v: &P3) -> Real {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}

impl PointProblem {
    /// Path point `i` for decision vector `x`: 0 is the start, n + 1 the goal.
    #[inline]
    fn point(&self, x: &[Real], i: usize) -> P3 {
        if i == 0 {
            self.start
        } else if i > self.waypoints {
            self.goal
        } else {
            let j = 3 * (i - 1);
            [x[j], x[j + 1], x[j + 2]]
        }
    }

    /// Polyline length (mm), eq. (26).
    pub fn length(&self, x: &[Real]) -> Real {
        (0..=self.waypoints)
            .map(|i| {
                let (a, b) = (self.point(x, i), self.point(x, i + 1));
                norm(&[b[0] - a[0], b[1] - a[1], b[2] - a[2]])
            })
            .sum()
    }

    /// Smallest distance of any segment to any sphere, less its radius and the clearance (mm);
    /// negative means a collision, `+∞` without spheres. Exact per segment, over every sphere
    /// (a reported figure, not the optimisers' hot loop, so it skips the BVH).
    pub fn min_clearance(&self, x: &[Real]) -> Real {
        let mut best = Real::INFINITY;
        for i in 0..=self.waypoints {
            let (a, b) = (self.point(x, i), self.point(x, i + 1));
            for ball in self.balls.all() {
                best = best.min(closest(&a, &b, &ball.center).distance() - ball.hit_radius);
            }
            if !self.solids.is_empty() {
                best = best.min(self.solids_clearance(&a, &b));
            }
        }
        best
    }

    /// True when no segment is closer to a sphere centre than radius + clearance, eq. (27),
    /// comparing squared distances (exact per segment, no square roots).
    pub fn collision_free(&self, x: &[Real]) -> bool {
        (0..=self.waypoints).all(|i| {
            let (a, b) = (self.point(x, i), self.point(x, i + 1));
            let mut clear = true;
            self.balls.near_segment(&a, &b, |ball| {
                clear &= closest(&a, &b, &ball.center).distance_squared >= ball.hit_radius * ball.hit_radius;
            });
            clear && (self.solids.is_empty() || !self.solids_hit(&a, &b))
        })
    }

    /// The paper's fitness (mm), eq. (28): `L + collision · L` with `collision` 0 or 100.
    pub fn paper_fitness(&self, x: &[Real]) -> Real {
        let mut length = 0.0;
        let mut hit = false;
        for i in 0..=self.waypoints {
            let (a, b) = (self.point(x, i), self.point(x, i + 1));
            length += norm(&[b[0] - a[0], b[1] - a[1], b[2] - a[2]]);
            self.balls.near_segment(&a, &b, |ball| {
                hit |= closest(&a, &b, &ball.center).distance_squared < ball.hit_radius * ball.hit_radius;
            });
            if !self.solids.is_empty() && !hit {
                hit = self.solids_hit(&a, &b);
            }
        }
        if hit { length + COLLISION_COEFFICIENT * length } else { length }
    }

    /// The graded objective (mm): length plus [`PENALTY_WEIGHT`] × a Huber function of each
    /// segment's depth inside each sphere grown by the margin. Continuous and C¹; equal to the
    /// length for paths at least the margin away from every sphere.
    pub fn graded(&self, x: &[Real]) -> Real {
        let mut length = 0.0;
        let mut penalty = 0.0;
        for i in 0..=self.waypoints {
            let (a, b) = (self.point(x, i), self.point(x, i + 1));
            length += norm(&[b[0] - a[0], b[1] - a[1], b[2] - a[2]]);
            self.balls.near_segment(&a, &b, |ball| {
                let q = closest(&a, &b, &ball.center);
                if q.distance_squared < ball.keep_radius * ball.keep_radius {
                    penalty += ball.penalty(ball.keep_radius - q.distance()).0;
                }
            });
            if !self.solids.is_empty() {
                penalty += self.solids_penalty(&a, &b, None);
            }
        }
        length + PENALTY_WEIGHT * penalty
    }

    /// [`PointProblem::graded`] and its analytic gradient with respect to `x`, written to `grad`.
    pub fn graded_with_gradient(&self, x: &[Real], grad: &mut [Real]) -> Real {
        grad.fill(0.0);
        let n = self.waypoints;
        let mut add = |i: usize, g: &P3, s: Real| {
            if (1..=n).contains(&i) {
                let j = 3 * (i - 1);
                for k in 0..3 {
                    grad[j + k] += s * g[k];
                }
            }
        };
        let mut length = 0.0;
        let mut penalty = 0.0;
        for i in 0..=n {
            let (a, b) = (self.point(x, i), self.point(x, i + 1));
            let ab = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
            let l = norm(&ab);
            length += l;
            if l > 0.0 {
                let u = ab.map(|v| v / l);
                add(i, &u, -1.0);
                add(i + 1, &u, 1.0);
            }
            self.balls.near_segment(&a, &b, |ball| {
                let q = closest(&a, &b, &ball.center);
                if q.distance_squared < ball.keep_radius * ball.keep_radius {
                    let (p, dp) = ball.penalty(ball.keep_radius - q.distance());
                    penalty += p;
                    let (ga, gb) = distance_gradient(&q);
                    add(i, &ga, -PENALTY_WEIGHT * dp);
                    add(i + 1, &gb, -PENALTY_WEIGHT * dp);
                }
            });
            if !self.solids.is_empty() {
                let (mut ga, mut gb) = ([0.0; 3], [0.0; 3]);
                penalty += self.solids_penalty(&a, &b, Some((&mut ga, &mut gb)));
                add(i, &ga, PENALTY_WEIGHT);
                add(i + 1, &gb, PENALTY_WEIGHT);
            }
        }
        length + PENALTY_WEIGHT * penalty
    }
}

impl Objective for PointProblem {
    fn dim(&self) -> usize {
        3 * self.waypoints
    }

    fn lower(&self) -> &[Real] {
        &self.lower
    }

    fn upper(&self) -> &[Real] {
        &self.upper
    }

    fn value(&self, x: &[Real]) -> Real {
        self.graded(x)
    }

    fn value_and_gradient(&self, x: &[Real], grad: &mut [Real]) -> Real {
        self.graded_with_gradient(x, grad)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Sphere;
    use crate::optimize::ball::MARGIN_RELATIVE;

    fn one_sphere() -> PointProblem {
        let sphere = Sphere { center: [0.0, 0.0, 0.0], radius: 100.0 };
        PointProblem::new([-300.0, 0.0, 0.0], [300.0, 0.0, 0.0], vec![sphere], 0.0, 1)
    }

    #[test]
    fn paper_fitness_is_101_lengths_when_a_segment_tunnels() {
        let p = one_sphere();
        // Waypoint (0, 150, 0): each segment passes the centre at 300 * 150 / 335.41 = 134.16 mm.
        let clear = [0.0, 150.0, 0.0];
        let half = (300.0f64 * 300.0 + 150.0 * 150.0).sqrt();
        assert!((p.length(&clear) - 2.0 * half).abs() < 1e-9);
        assert_eq!(p.paper_fitness(&clear), p.length(&clear));
        assert!((p.min_clearance(&clear) - (300.0 * 150.0 / half - 100.0)).abs() < 1e-9);
        // Waypoint (0, 105, 0) lies outside, as do the endpoints, yet each segment passes the
        // centre at 300 * 105 / 317.84 = 99.1 mm: a collision no point sample would catch.
        let tunnel = [0.0, 105.0, 0.0];
        assert!(!p.collision_free(&tunnel));
        assert!((p.paper_fitness(&tunnel) - 101.0 * p.length(&tunnel)).abs() < 1e-9 * p.paper_fitness(&tunnel));
    }

    #[test]
    fn graded_equals_length_outside_the_margin_and_grows_inside() {
        let p = one_sphere();
        assert_eq!(p.graded(&[0.0, 150.0, 0.0]), p.length(&[0.0, 150.0, 0.0]));
        // Straight through the centre: depth 100 + margin on each of the two segments.
        let x = [0.0, 0.0, 0.0];
        let margin = MARGIN_RELATIVE * 100.0;
        let expected = 600.0 + PENALTY_WEIGHT * 2.0 * (100.0 + margin - 0.5 * margin);
        assert!((p.graded(&x) - expected).abs() < 1e-9);
    }

    #[test]
    fn analytic_gradient_matches_central_differences() {
        let spheres = vec![
            Sphere { center: [0.0, 20.0, 0.0], radius: 100.0 },
            Sphere { center: [150.0, -30.0, 40.0], radius: 60.0 },
        ];
        let p = PointProblem::new([-300.0, 0.0, 0.0], [300.0, 10.0, 0.0], spheres, 5.0, 3);
        let x = [-150.0, 60.0, 10.0, 0.0, 90.0, -20.0, 160.0, 30.0, 50.0];
        let mut g = [0.0; 9];
        let v = p.graded_with_gradient(&x, &mut g);
        assert_eq!(v, p.graded(&x));
        for k in 0..9 {
            let (mut up, mut down) = (x, x);
            up[k] += 1e-6;
            down[k] -= 1e-6;
            let fd = (p.graded(&up) - p.graded(&down)) / 2e-6;
            assert!((fd - g[k]).abs() < 1e-4 * (1.0 + fd.abs()), "x[{k}]: {fd} vs {}", g[k]);
        }
    }
}
