//! Arms registered at run time (`PUT /v1/arms/{name}`), bounded in number and size: in this
//! process's memory by default (lost on restart, unknown to other replicas), or with
//! `--store redis://...` in Redis, shared by every replica and kept across restarts. Each arm is
//! built once, at registration, off the async runtime: its summary is stored beside it for the
//! listings, and in memory a URDF arm's model stays pinned in the robot cache, so no read builds
//! it again. A replica keeps the last revision it read of each name, so a plan reads only the
//! revision number from Redis while the arm is unchanged. A job captures its arm by value when it
//! is accepted, so replacing an arm never changes a job already accepted.

use std::collections::BTreeMap;
use std::sync::{Arc, Mutex, PoisonError};

use serde::{Deserialize, Serialize};

use super::arm_summary::ArmSummary;
use crate::jobs::redis::arms::{PutOutcome, RedisArms};
use crate::kinematics::ArmInput;
use crate::kinematics::robot::builtin::BUILTIN_ARMS;
use crate::kinematics::robot::cache::Pinned;

/// One registered arm: as sent, and its summary (made at registration).
#[derive(Debug, Clone, Serialize, Deserialize)]
struct Stored {
    arm: ArmInput,
    summary: ArmSummary,
}

/// One arm registered in memory: stored, and for a URDF arm the pin of its model.
#[derive(Debug)]
struct Registered {
    stored: Stored,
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
    /// The shared store (Redis) did not answer.
    #[error("the arm store is unreachable: {0}")]
    Unavailable(String),
}

/// Where the arms live.
#[derive(Debug)]
enum Backend {
    Memory(Mutex<BTreeMap<String, Registered>>),
    Redis { redis: RedisArms, seen: Mutex<BTreeMap<String, (u64, Arc<Stored>)>> },
}

/// The registered arms by name.
#[derive(Debug)]
pub struct ArmStore {
    backend: Backend,
}

impl Default for ArmStore {
    fn default() -> Self {
        Self { backend: Backend::Memory(Mutex::default()) }
    }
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

fn down(e: &redis::RedisError) -> ArmStoreError {
    ArmStoreError::Unavailable(e.to_string())
}

impl ArmStore {
    /// Arms in Redis (`--store redis://...`).
    pub fn redis(redis: RedisArms) -> Self {
        Self { backend: Backend::Redis { redis, seen: Mutex::default() } }
    }

    /// True when the arms live in a shared store.
    pub fn is_shared(&self) -> bool {
        matches!(self.backend, Backend::Redis { .. })
    }

    /// Stores `arm` (already validated and built: its `summary`, and for a URDF arm the `pin`
    /// of its model, kept while it is registered in memory) under `name`; true when it replaced one.
    pub async fn put(
        &self,
        name: &str,
        arm: ArmInput,
        summary: ArmSummary,
        pin: Option<Pinned>,
    ) -> Result<bool, ArmStoreError> {
        check_name(name)?;
        let stored = Stored { arm, summary };
        let json = serde_json::to_string(&stored).map_err(|e| ArmStoreError::Unavailable(e.to_string()))?;
        if json.len() > MAX_ARM_BYTES {
            return Err(ArmStoreError::TooLarge(json.len()));
        }
        match &self.backend {
            Backend::Memory(arms) => {
                let mut arms = arms.lock().unwrap_or_else(PoisonError::into_inner);
                if !arms.contains_key(name) && arms.len() >= MAX_ARMS {
                    return Err(ArmStoreError::Full);
                }
                Ok(arms.insert(name.to_owned(), Registered { stored, _pin: pin }).is_some())
            }
            Backend::Redis { redis, .. } => match redis.put(name, &json, MAX_ARMS).await.map_err(|e| down(&e))? {
                PutOutcome::Added => Ok(false),
                PutOutcome::Replaced => Ok(true),
                PutOutcome::Full => Err(ArmStoreError::Full),
            },
        }
    }

    /// The arm registered as `name`.
    pub async fn get(&self, name: &str) -> Result<Option<ArmInput>, ArmStoreError> {
        Ok(self.view(name).await?.map(|(arm, _)| arm))
    }

    /// The arm registered as `name` and its summary (made at registration).
    pub async fn view(&self, name: &str) -> Result<Option<(ArmInput, ArmSummary)>, ArmStoreError> {
        match &self.backend {
            Backend::Memory(arms) => Ok(arms
                .lock()
                .unwrap_or_else(PoisonError::into_inner)
                .get(name)
                .map(|r| (r.stored.arm.clone(), r.stored.summary.clone()))),
            Backend::Redis { redis, seen } => {
                let Some(rev) = redis.revision(name).await.map_err(|e| down(&e))? else { return Ok(None) };
                let cached = seen.lock().unwrap_or_else(PoisonError::into_inner).get(name).cloned();
                if let Some((r, stored)) = cached
                    && r == rev
                {
                    return Ok(Some((stored.arm.clone(), stored.summary.clone())));
                }
                let Some((rev, json)) = redis.get(name).await.map_err(|e| down(&e))? else { return Ok(None) };
                let stored: Stored = serde_json::from_str(&json).map_err(|e| {
                    ArmStoreError::Unavailable(format!("arm \"{name}\" in the store is unreadable: {e}"))
                })?;
                let out = (stored.arm.clone(), stored.summary.clone());
                let mut seen = seen.lock().unwrap_or_else(PoisonError::into_inner);
                seen.insert(name.to_owned(), (rev, Arc::new(stored)));
                Ok(Some(out))
            }
        }
    }

    /// Removes `name`; true when it was there.
    pub async fn delete(&self, name: &str) -> Result<bool, ArmStoreError> {
        match &self.backend {
            Backend::Memory(arms) => Ok(arms.lock().unwrap_or_else(PoisonError::into_inner).remove(name).is_some()),
            Backend::Redis { redis, seen } => {
                seen.lock().unwrap_or_else(PoisonError::into_inner).remove(name);
                redis.delete(name).await.map_err(|e| down(&e))
            }
        }
    }

    /// The summaries of every registered arm, by name (no arm is built).
    pub async fn summaries(&self) -> Result<Vec<ArmSummary>, ArmStoreError> {
        match &self.backend {
            Backend::Memory(arms) => Ok(arms
                .lock()
                .unwrap_or_else(PoisonError::into_inner)
                .values()
                .map(|r| r.stored.summary.clone())
                .collect()),
            Backend::Redis { redis, .. } => {
                let mut names = redis.names().await.map_err(|e| down(&e))?;
                names.sort();
                let mut out = Vec::with_capacity(names.len());
                for name in names {
                    if let Some((_, summary)) = self.view(&name).await? {
                        out.push(summary);
                    }
                }
                Ok(out)
            }
        }
    }

    /// Replaces a registered name in `arm` by the arm it names; built-in and unknown names stay.
    pub async fn resolve(&self, arm: Option<ArmInput>) -> Result<Option<ArmInput>, ArmStoreError> {
        match arm {
            Some(ArmInput::Name(name)) if !BUILTIN_ARMS.contains(&name.as_str()) && check_name(&name).is_ok() => {
                Ok(Some(self.get(&name).await?.unwrap_or(ArmInput::Name(name))))
            }
            other => Ok(other),
        }
    }
}

impl From<ArmStoreError> for super::errors::api_error::ApiError {
    fn from(e: ArmStoreError) -> Self {
        use crate::error_code::ErrorCode;
        use crate::jobs::ErrorDetail;
        match e {
            ArmStoreError::BadName(m) => Self::invalid("name", m),
            ArmStoreError::Unavailable(detail) => {
                tracing::warn!(detail, "arm store unavailable");
                Self::with_status(
                    axum::http::StatusCode::SERVICE_UNAVAILABLE,
                    ErrorDetail::new(ErrorCode::Overloaded, "the arm store is unreachable; retry later"),
                )
            }
            other => Self::invalid("arm", other.to_string()),
        }
    }
}
