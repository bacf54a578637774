//! A trajectory's samples stored flat: one time and one row of `3·dof` values per sample
//! (positions, velocities, accelerations), written as the JSON array of
//! [`TrajectoryPoint`]s without a vector per sample.

use serde::ser::SerializeSeq;
use serde::{Deserialize, Deserializer, Serialize, Serializer};

use super::point::TrajectoryPoint;
use crate::math::Real;

/// One sample, borrowed from [`Samples`]; serialises exactly as a [`TrajectoryPoint`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename = "TrajectoryPoint")]
pub struct Sample<'a> {
    /// Time since the start (s).
    pub time_from_start: Real,
    /// Joint angles (rad).
    pub positions: &'a [Real],
    /// Joint velocities (rad/s).
    pub velocities: &'a [Real],
    /// Joint accelerations (rad/s²).
    pub accelerations: &'a [Real],
}

impl Sample<'_> {
    /// The sample as an owned point.
    pub fn to_point(&self) -> TrajectoryPoint {
        TrajectoryPoint {
            time_from_start: self.time_from_start,
            positions: self.positions.to_vec(),
            velocities: self.velocities.to_vec(),
            accelerations: self.accelerations.to_vec(),
        }
    }
}

/// One sample of [`Samples`], to write in place.
#[derive(Debug, PartialEq)]
pub struct SampleMut<'a> {
    /// Time since the start (s).
    pub time_from_start: &'a mut Real,
    /// Joint angles (rad).
    pub positions: &'a mut [Real],
    /// Joint velocities (rad/s).
    pub velocities: &'a mut [Real],
    /// Joint accelerations (rad/s²).
    pub accelerations: &'a mut [Real],
}

impl SampleMut<'_> {
    /// Copies `sample`'s values in (its first `dof` entries of each vector; missing ones stay).
    pub fn copy_from(&mut self, sample: Sample<'_>) {
        *self.time_from_start = sample.time_from_start;
        let pairs = [
            (&mut *self.positions, sample.positions),
            (&mut *self.velocities, sample.velocities),
            (&mut *self.accelerations, sample.accelerations),
        ];
        for (to, from) in pairs {
            to.iter_mut().zip(from).for_each(|(t, f)| *t = *f);
        }
    }

    /// Copies `point`'s values in (each vector's first `dof` entries; missing ones stay).
    pub fn set(&mut self, point: &TrajectoryPoint) {
        *self.time_from_start = point.time_from_start;
        let pairs = [
            (&mut *self.positions, &point.positions),
            (&mut *self.velocities, &point.velocities),
            (&mut *self.accelerations, &point.accelerations),
        ];
        for (to, from) in pairs {
            to.iter_mut().zip(from).for_each(|(t, f)| *t = *f);
        }
    }
}

/// Why points do not form [`Samples`].
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("point {index} has {found} values in one of its vectors; the first point has {dof} joints")]
pub struct SamplesError {
    /// The offending point.
    pub index: usize,
    /// Its vector's length.
    pub found: usize,
    /// The first point's joint count.
    pub dof: usize,
}

/// Samples of a joint trajectory: per sample a time (s) and a row of positions (rad),
/// velocities (rad/s) and accelerations (rad/s²), `dof` each, in one flat array.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Samples {
    dof: usize,
    times: Vec<Real>,
    rows: Vec<Real>,
}

impl Samples {
    /// No samples yet, room for `capacity` of `dof` joints.
    pub fn with_capacity(dof: usize, capacity: usize) -> Self {
        Self { dof, times: Vec::with_capacity(capacity), rows: Vec::with_capacity(capacity * 3 * dof) }
    }

    /// The samples of `points`, which must all have the first one's joint count.
    pub fn from_points(points: &[TrajectoryPoint]) -> Result<Self, SamplesError> {
        let dof = points.first().map_or(0, |p| p.positions.len());
        let mut samples = Self::with_capacity(dof, points.len());
        for (index, p) in points.iter().enumerate() {
            let lengths = [p.positions.len(), p.velocities.len(), p.accelerations.len()];
            if let Some(&found) = lengths.iter().find(|&&n| n != dof) {
                return Err(SamplesError { index, found, dof });
            }
            samples.push(p);
        }
        Ok(samples)
    }

    /// Joints per sample.
    pub fn dof(&self) -> usize {
        self.dof
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.times.len()
    }

    /// True without samples.
    pub fn is_empty(&self) -> bool {
        self.times.is_empty()
    }

    /// Removes every sample (the joint count stays).
    pub fn clear(&mut self) {
        self.times.clear();
        self.rows.clear();
    }

    /// Sample `k`, if there is one.
    pub fn get(&self, k: usize) -> Option<Sample<'_>> {
        Some(self.sample(k, *self.times.get(k)?))
    }

    /// Sample `k` at time `t` (s); empty vectors past the end.
    fn sample(&self, k: usize, t: Real) -> Sample<'_> {
        let n = self.dof;
        let row = self.rows.get(3 * n * k..3 * n * (k + 1)).unwrap_or_default();
        let (positions, rest) = row.split_at_checked(n).unwrap_or_default();
        let (velocities, accelerations) = rest.split_at_checked(n).unwrap_or_default();
        Sample { time_from_start: t, positions, velocities, accelerations }
    }

    /// Sample `k` to write in place, if there is one.
    pub fn get_mut(&mut self, k: usize) -> Option<SampleMut<'_>> {
        let n = self.dof;
        let row = self.rows.get_mut(3 * n * k..3 * n * (k + 1))?;
        let (positions, rest) = row.split_at_mut(n);
        let (velocities, accelerations) = rest.split_at_mut(n);
        Some(SampleMut { time_from_start: self.times.get_mut(k)?, positions, velocities, accelerations })
    }

    /// The first sample.
    pub fn first(&self) -> Option<Sample<'_>> {
        self.get(0)
    }

    /// The last sample.
    pub fn last(&self) -> Option<Sample<'_>> {
        self.get(self.len().checked_sub(1)?)
    }

    /// Every sample as an owned point, in time order.
    pub fn to_points(&self) -> Vec<TrajectoryPoint> {
        self.iter().map(|s| s.to_point()).collect()
    }

    /// Every sample in time order.
    pub fn iter(&self) -> Iter<'_> {
        Iter { samples: self, next: 0, end: self.len() }
    }

    /// The samples at indices `kept` (in that order; indices past the end are skipped).
    pub fn select(&self, kept: &[usize]) -> Self {
        let mut out = Self::with_capacity(self.dof, kept.len());
        for sample in kept.iter().filter_map(|&k| self.get(k)) {
            out.push_sample(sample);
        }
        out
    }

    /// Appends a sample at time `t` (s), zero, and returns it to fill in.
    pub fn push_zero(&mut self, t: Real) -> SampleMut<'_> {
        let k = self.len();
        self.times.push(t);
        self.rows.resize(self.rows.len() + 3 * self.dof, 0.0);
        let n = self.dof;
        let row = &mut self.rows[3 * n * k..];
        let (positions, rest) = row.split_at_mut(n);
        let (velocities, accelerations) = rest.split_at_mut(n);
        SampleMut { time_from_start: &mut self.times[k], positions, velocities, accelerations }
    }

    /// Appends `point` (each vector's first `dof` entries; missing ones are zero).
    pub fn push(&mut self, point: &TrajectoryPoint) {
        self.push_zero(point.time_from_start).set(point);
    }

    /// Appends a copy of `sample` (each vector's first `dof` entries; missing ones are zero).
    pub fn push_sample(&mut self, sample: Sample<'_>) {
        self.push_zero(sample.time_from_start).copy_from(sample);
    }
}

/// The samples of [`Samples`] in time order.
#[derive(Debug, Clone)]
pub struct Iter<'a> {
    samples: &'a Samples,
    next: usize,
    end: usize,
}

impl<'a> Iterator for Iter<'a> {
    type Item = Sample<'a>;

    fn next(&mut self) -> Option<Sample<'a>> {
        let k = self.next;
        let t = *self.samples.times.get(k).filter(|_| k < self.end)?;
        self.next += 1;
        Some(self.samples.sample(k, t))
    }

    fn size_hint(&self) -> (usize, Option<usize>) {
        let n = self.end.saturating_sub(self.next);
        (n, Some(n))
    }
}

impl DoubleEndedIterator for Iter<'_> {
    fn next_back(&mut self) -> Option<Self::Item> {
        let k = self.end.checked_sub(1).filter(|&k| k >= self.next)?;
        let t = *self.samples.times.get(k)?;
        self.end = k;
        Some(self.samples.sample(k, t))
    }
}

impl ExactSizeIterator for Iter<'_> {}

impl<'a> IntoIterator for &'a Samples {
    type Item = Sample<'a>;
    type IntoIter = Iter<'a>;

    fn into_iter(self) -> Iter<'a> {
        self.iter()
    }
}

impl Serialize for Samples {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut seq = serializer.serialize_seq(Some(self.len()))?;
        for sample in self.iter() {
            seq.serialize_element(&sample)?;
        }
        seq.end()
    }
}

impl<'de> Deserialize<'de> for Samples {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let points = Vec::<TrajectoryPoint>::deserialize(deserializer)?;
        Self::from_points(&points).map_err(serde::de::Error::custom)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn point(t: Real, q: Real) -> TrajectoryPoint {
        TrajectoryPoint {
            time_from_start: t,
            positions: vec![q, -q],
            velocities: vec![2.0 * q, 0.5],
            accelerations: vec![0.1, 0.3 * q],
        }
    }

    #[test]
    fn samples_read_back_the_points_they_were_made_of() {
        let points: Vec<_> = (0..5).map(|k| point(k as Real * 0.01, 0.1 + k as Real / 3.0)).collect();
        let samples = Samples::from_points(&points).expect("one joint count");
        assert_eq!(samples.len(), 5);
        let back: Vec<TrajectoryPoint> = samples.iter().map(|s| s.to_point()).collect();
        assert_eq!(back, points);
        assert_eq!(samples.last().map(|s| s.to_point()), points.last().cloned());
        assert!(samples.get(5).is_none());
    }

    #[test]
    fn samples_write_the_json_of_the_points() {
        let points: Vec<_> = (0..4).map(|k| point(k as Real * 0.01, 1.0 / (k as Real + 3.0))).collect();
        let samples = Samples::from_points(&points).expect("one joint count");
        let flat = serde_json::to_string(&samples).expect("json");
        assert_eq!(flat, serde_json::to_string(&points).expect("json"));
        assert_eq!(serde_json::from_str::<Samples>(&flat).expect("parsed"), samples);
    }

    #[test]
    fn points_of_two_joint_counts_are_refused() {
        let mut points = vec![point(0.0, 1.0), point(0.01, 2.0)];
        points[1].velocities.push(0.0);
        assert_eq!(Samples::from_points(&points), Err(SamplesError { index: 1, found: 3, dof: 2 }));
    }
}
