//! [`Solids`] as data: the obstacle specs it was built from, so a validated plan spec can travel
//! through a job store and be rebuilt (the same shapes, indices and BVH) on any replica.

use serde::{Deserialize, Deserializer, Serialize, Serializer};

use super::obstacle::Built;
use super::solids::Solids;
use super::{GeometryError, Obstacle};
use crate::limits::MAX_COORDINATE_MM;

/// The wire form: every solid's spec with its index in the request's obstacle list, where each
/// sphere sat, and every obstacle's id.
#[derive(Serialize, Deserialize)]
struct SolidsData {
    specs: Vec<Obstacle>,
    solid_index: Vec<usize>,
    sphere_index: Vec<usize>,
    ids: Vec<Option<String>>,
}

impl Serialize for Solids {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let data = SolidsData {
            specs: self.specs().to_vec(),
            solid_index: self.all().iter().map(|s| s.index).collect(),
            sphere_index: self.sphere_indices().to_vec(),
            ids: self.ids().to_vec(),
        };
        data.serialize(serializer)
    }
}

impl<'de> Deserialize<'de> for Solids {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let data = SolidsData::deserialize(deserializer)?;
        if data.specs.len() != data.solid_index.len() {
            return Err(serde::de::Error::custom("solids: one index per spec expected"));
        }
        let rebuild = |(spec, &index): (&Obstacle, &usize)| match spec.build(
            &format!("obstacles[{index}]"),
            index,
            MAX_COORDINATE_MM,
        )? {
            Built::Solid(solid) => Ok(*solid),
            Built::Sphere(_) => Err(GeometryError::invalid(format!("obstacles[{index}]"), "a sphere among the solids")),
        };
        let solids = data.specs.iter().zip(&data.solid_index).map(rebuild).collect::<Result<Vec<_>, _>>();
        let solids = solids.map_err(serde::de::Error::custom)?;
        Ok(Solids::from_parts(solids, data.sphere_index, data.specs, data.ids))
    }
}
