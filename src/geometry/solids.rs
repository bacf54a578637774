//! The non-sphere obstacles of a request, with a bounding-volume hierarchy (parry's `Bvh`)
//! over their boxes once there are many, and the request index of every sphere.

use std::sync::Arc;

use parry3d_f64::bounding_volume::Aabb;
use parry3d_f64::math::Vector;
use parry3d_f64::partitioning::{Bvh, BvhBuildStrategy};

use super::obstacle::Built;
use super::segment_sphere::P3;
use super::{GeometryError, Obstacle, Solid, Sphere};
use crate::math::Real;

/// From this many solids on, queries go through the BVH instead of a linear scan.
pub const BVH_THRESHOLD: usize = 16;

#[derive(Debug, Default)]
struct Inner {
    solids: Vec<Solid>,
    bvh: Option<Bvh>,
    sphere_index: Vec<usize>,
    specs: Vec<Obstacle>,
    ids: Vec<Option<String>>,
}

/// The solids of a request (cheap to clone), plus where each sphere sat in its obstacle list.
#[derive(Debug, Clone, Default)]
pub struct Solids(Arc<Inner>);

impl PartialEq for Solids {
    fn eq(&self, other: &Self) -> bool {
        self.0.specs == other.0.specs && self.0.sphere_index == other.0.sphere_index
    }
}

/// A request's obstacles split into spheres (the paper's fast path) and other solids.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Split {
    /// The spheres, in request order.
    pub spheres: Vec<Sphere>,
    /// Every other shape.
    pub solids: Solids,
}

impl Split {
    /// Validates and builds `obstacles`, each with the request field it came from; index `i`
    /// in this list is the obstacle's index in errors and reports.
    pub fn build(obstacles: &[(String, Obstacle)], max: Real) -> Result<Self, GeometryError> {
        let mut spheres = Vec::new();
        let mut sphere_index = Vec::new();
        let mut solids = Vec::new();
        let mut specs = Vec::new();
        let ids = obstacles.iter().map(|(_, o)| o.id.clone()).collect();
        for (i, (field, o)) in obstacles.iter().enumerate() {
            match o.build(field, i, max)? {
                Built::Sphere(s) => {
                    spheres.push(s);
                    sphere_index.push(i);
                }
                Built::Solid(s) => {
                    solids.push(*s);
                    specs.push(o.clone());
                }
            }
        }
        Ok(Self { spheres, solids: Solids::from_parts(solids, sphere_index, specs, ids) })
    }
}

impl Solids {
    /// Solids built from their specs (`specs[k]` made `solids[k]`), with the BVH when there
    /// are [`BVH_THRESHOLD`] or more; `sphere_index` and `ids` as in [`Split::build`].
    pub(crate) fn from_parts(
        solids: Vec<Solid>,
        sphere_index: Vec<usize>,
        specs: Vec<Obstacle>,
        ids: Vec<Option<String>>,
    ) -> Self {
        let bvh = (solids.len() >= BVH_THRESHOLD)
            .then(|| Bvh::from_iter(BvhBuildStrategy::Binned, solids.iter().enumerate().map(|(i, s)| (i, s.aabb()))));
        Solids(Arc::new(Inner { solids, bvh, sphere_index, specs, ids }))
    }

    /// Request index of every sphere of the split, in order.
    pub(crate) fn sphere_indices(&self) -> &[usize] {
        &self.0.sphere_index
    }

    /// Every obstacle's `id` (request order).
    pub(crate) fn ids(&self) -> &[Option<String>] {
        &self.0.ids
    }

    /// True when queries go through the BVH.
    pub fn has_bvh(&self) -> bool {
        self.0.bvh.is_some()
    }

    /// No solids at all.
    pub fn is_empty(&self) -> bool {
        self.0.solids.is_empty()
    }

    /// The solids, in request order.
    pub fn all(&self) -> &[Solid] {
        &self.0.solids
    }

    /// The obstacles the solids were built from, in request order.
    pub fn specs(&self) -> &[Obstacle] {
        &self.0.specs
    }

    /// The `id` of obstacle `index` (request order), when it has one.
    pub fn id(&self, index: usize) -> Option<&str> {
        self.0.ids.get(index).and_then(|i| i.as_deref())
    }

    /// Request index of sphere `i` of the split (the identity when every obstacle is a sphere).
    pub fn sphere_index(&self, i: usize) -> usize {
        self.0.sphere_index.get(i).copied().unwrap_or(i)
    }

    /// Calls `f` with every solid whose box comes within `reach` (mm) of segment `a`–`b`'s box,
    /// in a fixed order (request order without a BVH, the BVH's order with one).
    pub fn near_segment(&self, a: &P3, b: &P3, reach: Real, mut f: impl FnMut(&Solid)) {
        let inner = &*self.0;
        match &inner.bvh {
            None => inner.solids.iter().for_each(f),
            Some(bvh) => {
                let r = Vector::splat(reach.max(0.0));
                let lo = Vector::new(a[0].min(b[0]), a[1].min(b[1]), a[2].min(b[2])) - r;
                let hi = Vector::new(a[0].max(b[0]), a[1].max(b[1]), a[2].max(b[2])) + r;
                let query = Aabb::new(lo, hi);
                for leaf in bvh.intersect_aabb(&query) {
                    f(&inner.solids[leaf as usize]);
                }
            }
        }
    }
}
