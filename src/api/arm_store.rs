//! Arms registered at run time (`PUT /v1/arms/{name}`), in memory, bounded in number and size.
//! Each is built once, at registration: its summary is kept for the listings and a URDF arm's
//! model stays pinned in the robot cache, so no read and no plan naming it builds it again.

use std::collections::BTreeMap;
use std::sync::{Mutex, PoisonError};

use super::arms::ArmSummary;
use crate::kinematics::ArmInput;
use crate::kinematics::builtin::BUILTIN_ARMS;
use crate::kinematics::robot_cache::Pinned;

/// One registered arm: as sent, its summary, and for a URDF arm the pin of its model.
#[derive(Debug)]
struct Registered {
    arm: ArmInput,
    summary: ArmSummary,
    _pin: Option<Pinned>,
}

/// Most registered arms.
pub const MAX_ARMS: usize = 64;
/// Largest registered arm, as JSON (bytes).
pub const MAX_ARM_BYTES: usize = 16 << 20;
/// Longest arm name.
pub const MAX_ARM_NAME: usize = 64;

/// Why an arm cannot be stored or found.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum ArmStoreError {
    /// The name is not `[a-z0-9][a-z0-9_-]{0,63}` or is a built-in name.
    #[error("{0}")]
    BadName(String),
    /// The store is full.
    #[error("at most {MAX_ARMS} arms may be registered; delete one first")]
    Full,
    /// The arm is too large.
    #[error("the arm is {0} bytes as JSON, more than the {MAX_ARM_BYTES} allowed")]
    TooLarge(usize),
}

/// The registered arms by name.
#[derive(Debug, Default)]
pub struct ArmStore {
    arms: Mutex<BTreeMap<String, Registered>>,
}

/// Checks a name for registration: lower case only (so `UR5` can never sit beside `ur5`), no
/// dots (so no name is a path segment a client normalises away), a letter or digit first.
pub fn check_name(name: &str) -> Result<(), ArmStoreError> {
    let first_ok = name.chars().next().is_some_and(|c| c.is_ascii_lowercase() || c.is_ascii_digit());
    if !first_ok
        || name.len() > MAX_ARM_NAME
        || !name.chars().all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || matches!(c, '_' | '-'))
    {
        return Err(ArmStoreError::BadName(format!(
            "an arm name is 1 to {MAX_ARM_NAME} of a-z 0-9 _ - (lower case, a letter or digit first)"
        )));
    }
    if BUILTIN_ARMS.contains(&name) || name == "default" {
        return Err(ArmStoreError::BadName(format!("\"{name}\" is a built-in arm and cannot be replaced")));
    }
    Ok(())
}

impl ArmStore {
    /// Stores `arm` (already validated and built: its `summary`, and for a URDF arm the `pin`
    /// of its model) under `name`; true when it replaced one.
    pub fn put(
        &self,
        name: &str,
        arm: ArmInput,
        summary: ArmSummary,
        pin: Option<Pinned>,
    ) -> Result<bool, ArmStoreError> {
        check_name(name)?;
        let size = serde_json::to_vec(&arm).map_or(usize::MAX, |v| v.len());
        if size > MAX_ARM_BYTES {
            return Err(ArmStoreError::TooLarge(size));
        }
        let mut arms = self.arms.lock().unwrap_or_else(PoisonError::into_inner);
        if !arms.contains_key(name) && arms.len() >= MAX_ARMS {
            return Err(ArmStoreError::Full);
        }
        Ok(arms.insert(name.to_owned(), Registered { arm, summary, _pin: pin }).is_some())
    }

    /// The arm registered as `name`.
    pub fn get(&self, name: &str) -> Option<ArmInput> {
        self.arms.lock().unwrap_or_else(PoisonError::into_inner).get(name).map(|r| r.arm.clone())
    }

    /// The arm registered as `name` and its summary (made at registration).
    pub fn view(&self, name: &str) -> Option<(ArmInput, ArmSummary)> {
        self.arms.lock().unwrap_or_else(PoisonError::into_inner).get(name).map(|r| (r.arm.clone(), r.summary.clone()))
    }

    /// Removes `name`; true when it was there.
    pub fn delete(&self, name: &str) -> bool {
        self.arms.lock().unwrap_or_else(PoisonError::into_inner).remove(name).is_some()
    }

    /// The summaries of every registered arm, by name (no arm is copied or built).
    pub fn summaries(&self) -> Vec<ArmSummary> {
        self.arms.lock().unwrap_or_else(PoisonError::into_inner).values().map(|r| r.summary.clone()).collect()
    }

    /// Replaces a registered name in `arm` by the arm it names; built-in names stay.
    pub fn resolve(&self, arm: Option<ArmInput>) -> Option<ArmInput> {
        match arm {
            Some(ArmInput::Name(name)) if !BUILTIN_ARMS.contains(&name.as_str()) => {
                Some(self.get(&name).unwrap_or(ArmInput::Name(name)))
            }
            other => other,
        }
    }
}
