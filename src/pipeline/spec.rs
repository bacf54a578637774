//! The validated, serialisable plan spec: a request validated once, with what validation
//! resolved (scenario, arm, endpoints, spheres). The pipeline takes it as its only input, and a
//! job stores it, so any replica rebuilds the job's work from data.

use serde::{Deserialize, Serialize};

use super::validate::validate;
use super::validated::Validated;
use super::{PlanError, PlanRequest};

/// A plan request after validation. Only [`PlanSpec::new`] makes one from a request, so a spec
/// in hand was validated; deserialising one (from the job store) does not validate again.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PlanSpec {
    request: PlanRequest,
    resolved: Validated,
}

impl PlanSpec {
    /// Validates `request` once and keeps it with what validation resolved.
    pub fn new(request: PlanRequest) -> Result<Self, PlanError> {
        let resolved = validate(&request)?;
        Ok(Self { request, resolved })
    }

    /// The request as validated (its scalar settings: algorithm, budget, seed, timing).
    pub fn request(&self) -> &PlanRequest {
        &self.request
    }

    /// Sets the request's deadline (ms, counted from when the spec is planned); validation
    /// does not depend on it.
    pub fn set_deadline_ms(&mut self, ms: u64) {
        self.request.deadline_ms = Some(ms);
    }

    /// What validation resolved: mode, arm, endpoints and their tool points, spheres, bounds.
    pub fn resolved(&self) -> &Validated {
        &self.resolved
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_spec_survives_json_unchanged_and_a_bad_request_makes_none() {
        let request = PlanRequest { scenario: Some("paper/four".to_owned()), seed: 7, ..PlanRequest::default() };
        let spec = PlanSpec::new(request).expect("valid");
        let text = serde_json::to_string(&spec).expect("encodes");
        let back: PlanSpec = serde_json::from_str(&text).expect("decodes");
        assert_eq!(back, spec);
        assert_eq!(back.resolved().obstacles.len(), 4);
        let bad = PlanRequest { scenario: Some("paper/four".to_owned()), waypoints: 0, ..PlanRequest::default() };
        assert_eq!(PlanSpec::new(bad).expect_err("invalid").field(), Some("waypoints"));
    }
}
