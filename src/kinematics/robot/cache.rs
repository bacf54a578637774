//! Built URDF robot models kept by content, so that requests carrying the same robot (every
//! MotionBenchMaker problem, a client planning again and again) parse and build it once.
//!
//! An entry is found by a hash of the whole [`UrdfArm`] and then compared field by field, so a
//! hit is always the model of an equal input: building is a pure function of the input, and a
//! cached model is the model a fresh build would give, bit for bit. The cache holds the
//! [`CACHE_ENTRIES`] most recently used robots whose input is at most [`CACHE_MAX_BYTES`], and
//! besides them every pinned robot (an arm registered with `PUT /v1/arms/{name}`: built once at
//! registration, whatever its size, and kept while a [`Pinned`] guard lives).

use std::hash::{DefaultHasher, Hash, Hasher};
use std::sync::{Arc, Mutex};

use super::arm_input::UrdfArm;
use crate::kinematics::{KinematicsError, RobotModel};

/// Robots kept (most recently used first).
pub const CACHE_ENTRIES: usize = 8;
/// Largest input (text bytes: URDF, SRDF, names and base64 meshes) whose model is kept.
pub const CACHE_MAX_BYTES: usize = 4 << 20;

struct Entry {
    hash: u64,
    input: UrdfArm,
    model: Arc<RobotModel>,
}

static CACHE: Mutex<Vec<Entry>> = Mutex::new(Vec::new());

/// Pinned robots, each with the number of guards that hold it.
static PINNED: Mutex<Vec<(Entry, usize)>> = Mutex::new(Vec::new());

/// Keeps a robot's model built while it lives ([`pin`]); dropping it releases the pin.
#[derive(Debug)]
pub struct Pinned {
    hash: u64,
    model: Arc<RobotModel>,
}

impl Pinned {
    /// The pinned robot's model.
    pub fn model(&self) -> &Arc<RobotModel> {
        &self.model
    }
}

impl Drop for Pinned {
    fn drop(&mut self) {
        let mut pinned = PINNED.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
        if let Some(k) = pinned.iter().position(|(e, _)| e.hash == self.hash && Arc::ptr_eq(&e.model, &self.model)) {
            pinned[k].1 -= 1;
            if pinned[k].1 == 0 {
                pinned.swap_remove(k);
            }
        }
    }
}

/// The pinned model of an input equal to `input`, if any.
fn find_pinned(hash: u64, input: &UrdfArm) -> Option<Arc<RobotModel>> {
    let pinned = PINNED.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
    pinned.iter().find(|(e, _)| e.hash == hash && e.input == *input).map(|(e, _)| Arc::clone(&e.model))
}

/// Builds `input` (or takes its cached or pinned model) and pins it: [`build_cached`] finds it
/// while the guard lives, at any size. Call it off the async runtime: a build can take seconds.
pub fn pin(input: &UrdfArm) -> Result<Pinned, KinematicsError> {
    let hash = content_hash(input);
    let model = match find_pinned(hash, input) {
        Some(model) => model,
        None if input_bytes(input) <= CACHE_MAX_BYTES => build_cached(input)?,
        None => Arc::new(input.build()?),
    };
    let mut pinned = PINNED.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
    match pinned.iter_mut().find(|(e, _)| e.hash == hash && e.input == *input) {
        Some((entry, count)) => {
            *count += 1;
            Ok(Pinned { hash, model: Arc::clone(&entry.model) })
        }
        None => {
            pinned.push((Entry { hash, input: input.clone(), model: Arc::clone(&model) }, 1));
            Ok(Pinned { hash, model })
        }
    }
}

/// Text bytes of `input`.
fn input_bytes(input: &UrdfArm) -> usize {
    let meshes: usize = input.meshes.iter().map(|(k, v)| k.len() + v.len()).sum();
    input.urdf.len() + input.srdf.as_ref().map_or(0, String::len) + meshes
}

/// A hash of every field of `input` (floats by their bits).
fn content_hash(input: &UrdfArm) -> u64 {
    let mut h = DefaultHasher::new();
    input.urdf.hash(&mut h);
    input.srdf.hash(&mut h);
    input.group.hash(&mut h);
    input.tip_link.hash(&mut h);
    input.meshes.hash(&mut h);
    for limits in [&input.max_acceleration, &input.max_jerk] {
        limits.as_ref().map(|v| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>()).hash(&mut h);
    }
    h.finish()
}

/// The model of `input`: from the cache when an equal input was built lately, else built
/// (and kept when it is small enough). Errors are not kept.
pub fn build_cached(input: &UrdfArm) -> Result<Arc<RobotModel>, KinematicsError> {
    let hash = content_hash(input);
    if let Some(model) = find_pinned(hash, input) {
        return Ok(model);
    }
    if input_bytes(input) > CACHE_MAX_BYTES {
        return input.build().map(Arc::new);
    }
    {
        let mut cache = CACHE.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
        if let Some(k) = cache.iter().position(|e| e.hash == hash && e.input == *input) {
            let entry = cache.remove(k);
            let model = Arc::clone(&entry.model);
            cache.insert(0, entry);
            return Ok(model);
        }
    }
    // Built outside the lock: a slow build never holds up other requests.
    let model = Arc::new(input.build()?);
    let mut cache = CACHE.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
    if !cache.iter().any(|e| e.hash == hash && e.input == *input) {
        cache.insert(0, Entry { hash, input: input.clone(), model: Arc::clone(&model) });
        cache.truncate(CACHE_ENTRIES);
    }
    Ok(model)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn arm(urdf: &str) -> UrdfArm {
        UrdfArm {
            urdf: urdf.to_owned(),
            srdf: None,
            group: None,
            tip_link: None,
            meshes: Default::default(),
            max_acceleration: None,
            max_jerk: None,
        }
    }

    const TWO_LINKS: &str = r#"<robot name="r">
        <link name="a"/><link name="b"><collision><geometry><sphere radius="0.05"/></geometry></collision></link>
        <joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>
          <limit lower="-1" upper="1" velocity="1" effort="1"/></joint></robot>"#;

    #[test]
    fn an_equal_input_gets_the_same_model_and_a_different_one_its_own() {
        let first = build_cached(&arm(TWO_LINKS)).unwrap();
        let again = build_cached(&arm(TWO_LINKS)).unwrap();
        assert!(Arc::ptr_eq(&first, &again));
        let mut slower = arm(TWO_LINKS);
        slower.max_acceleration = Some(vec![2.0]);
        let other = build_cached(&slower).unwrap();
        assert!(!Arc::ptr_eq(&first, &other));
        assert_eq!(other.max_acceleration, vec![2.0]);
    }

    #[test]
    fn a_pinned_robot_is_found_at_any_size_until_its_last_guard_goes() {
        let mut big = arm(TWO_LINKS);
        // Over the cache's size bound, so only the pin can keep it.
        big.meshes.insert("unused.stl".to_owned(), "AAAA".repeat(CACHE_MAX_BYTES / 4 + 1));
        let first = pin(&big).unwrap();
        let second = pin(&big).unwrap();
        assert!(Arc::ptr_eq(first.model(), second.model()));
        assert!(Arc::ptr_eq(&build_cached(&big).unwrap(), first.model()));
        let model = Arc::clone(first.model());
        drop(first);
        assert!(Arc::ptr_eq(&build_cached(&big).unwrap(), &model), "one guard still holds it");
        drop(second);
        assert!(!Arc::ptr_eq(&build_cached(&big).unwrap(), &model), "built afresh once unpinned");
    }

    #[test]
    fn errors_are_not_kept() {
        assert!(build_cached(&arm("<robot")).is_err());
        assert!(build_cached(&arm("<robot")).is_err());
    }
}
