//! Arms registered at run time (`PUT /v1/arms/{name}`), in memory, bounded in number and size.

use std::collections::BTreeMap;
use std::sync::{Mutex, PoisonError};

use crate::kinematics::ArmInput;
use crate::kinematics::robot::builtin::BUILTIN_ARMS;

/// Most registered arms.
pub const MAX_ARMS: usize = 64;
/// Largest registered arm, as JSON (bytes).
pub const MAX_ARM_BYTES: usize = 16 << 20;
/// Longest arm name.
pub const MAX_ARM_NAME: usize = 64;

/// Why an arm cannot be stored or found.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum ArmStoreError {
    /// The name is not `[A-Za-z0-9_.-]{1,64}` or is a built-in name.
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
    arms: Mutex<BTreeMap<String, ArmInput>>,
}

/// Checks a name for registration.
pub fn check_name(name: &str) -> Result<(), ArmStoreError> {
    if name.is_empty()
        || name.len() > MAX_ARM_NAME
        || !name.chars().all(|c| c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | '.'))
    {
        return Err(ArmStoreError::BadName(format!("an arm name is 1 to {MAX_ARM_NAME} of A-Z a-z 0-9 _ - .")));
    }
    if BUILTIN_ARMS.contains(&name) || name == "default" {
        return Err(ArmStoreError::BadName(format!("\"{name}\" is a built-in arm and cannot be replaced")));
    }
    Ok(())
}

impl ArmStore {
    /// Stores `arm` (already validated) under `name`; true when it replaced one.
    pub fn put(&self, name: &str, arm: ArmInput) -> Result<bool, ArmStoreError> {
        check_name(name)?;
        let size = serde_json::to_vec(&arm).map_or(usize::MAX, |v| v.len());
        if size > MAX_ARM_BYTES {
            return Err(ArmStoreError::TooLarge(size));
        }
        let mut arms = self.arms.lock().unwrap_or_else(PoisonError::into_inner);
        if !arms.contains_key(name) && arms.len() >= MAX_ARMS {
            return Err(ArmStoreError::Full);
        }
        Ok(arms.insert(name.to_owned(), arm).is_some())
    }

    /// The arm registered as `name`.
    pub fn get(&self, name: &str) -> Option<ArmInput> {
        self.arms.lock().unwrap_or_else(PoisonError::into_inner).get(name).cloned()
    }

    /// Removes `name`; true when it was there.
    pub fn delete(&self, name: &str) -> bool {
        self.arms.lock().unwrap_or_else(PoisonError::into_inner).remove(name).is_some()
    }

    /// Every registered arm, by name.
    pub fn all(&self) -> Vec<(String, ArmInput)> {
        self.arms.lock().unwrap_or_else(PoisonError::into_inner).iter().map(|(k, v)| (k.clone(), v.clone())).collect()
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
