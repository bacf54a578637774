//! The error responses of every route, derived from [`ErrorCode`]: a route names the set of codes
//! it can answer with, and the statuses, their one wording and their headers follow from the
//! codes. Used as `responses((status = 200, …), error_responses::Pooled)` in `#[utoipa::path]`.

use std::collections::BTreeMap;

use utoipa::IntoResponses;
use utoipa::openapi::header::HeaderBuilder;
use utoipa::openapi::response::{Response, ResponseBuilder};
use utoipa::openapi::{ContentBuilder, ObjectBuilder, Ref, RefOr, Type};

use crate::error_code::ErrorCode;

/// Every status `code` is answered with, and the one wording of `code` under it.
pub fn statuses(code: ErrorCode) -> &'static [(u16, &'static str)] {
    use ErrorCode::*;
    match code {
        InvalidRequest => &[
            (400, "the body is not JSON (syntax, truncated, a byte-order mark, UTF-16)"),
            (422, "the request breaks the schema, a limit or a rule across fields; `field` names the culprit"),
            (405, "the method is not allowed on this path (`Allow` lists those that are)"),
            (408, "the body did not arrive within the body-read timeout (30 s by default); `field` is `body`"),
            (414, "the request target (path and query) is longer than 8 KiB; `field` is `uri`"),
            (431, "the request line and headers are larger than the server's limit; `field` is `headers`"),
        ],
        StartInCollision => &[(422, "the start lies inside an obstacle (in arm mode: a link does)")],
        GoalInCollision => &[(422, "the goal lies inside an obstacle (in arm mode: a link does)")],
        StartUnreachable => &[(422, "the arm cannot reach the start")],
        GoalUnreachable => &[(422, "the arm cannot reach the goal")],
        NoIkSolution => &[(422, "no joint configuration reaches a pose (the reason's numbers in `details`)")],
        PlanningFailed => &[(422, "no collision-free path within the optimiser's budget")],
        TimedOut => &[(504, "the deadline passed before the answer was ready (the wait for a worker included)")],
        Cancelled => &[(409, "the work was cancelled before it finished (by the caller or by shutdown)")],
        Overloaded => &[
            (429, "every worker is busy and the queue is full; retry after `Retry-After` seconds"),
            (503, "the server is shutting down"),
        ],
        Unauthorized => &[(401, "the bearer token is missing or wrong (when the server has one)")],
        NotFound => &[(404, "no such resource")],
        PayloadTooLarge => &[(413, "the body is larger than the limit")],
        UnsupportedMediaType => &[(415, "the body is not sent as `application/json`")],
        JobFailed => &[(409, "the job failed or was cancelled: it has nothing to export (its `error` says why)")],
        NoTrajectory => &[(409, "the job succeeded without a trajectory (a point-mode plan or a benchmark)")],
        Internal => &[(500, "an unexpected failure; the details are in the server log")],
    }
}

/// The responses of `codes`: one per status, its description the codes' wordings under it.
/// `only` keeps those statuses (empty: all of them but 405, which only a path shared with
/// another route's methods declares).
pub fn responses(codes: &[(ErrorCode, &[u16])]) -> BTreeMap<String, RefOr<Response>> {
    let mut by_status: BTreeMap<u16, Vec<String>> = BTreeMap::new();
    for &(code, only) in codes {
        for &(status, wording) in statuses(code) {
            if (only.is_empty() && status != 405) || only.contains(&status) {
                by_status.entry(status).or_default().push(format!("`{}`: {wording}", code.as_str()));
            }
        }
    }
    by_status
        .into_iter()
        .map(|(status, lines)| {
            let content = ContentBuilder::new().schema(Some(Ref::from_schema_name("ErrorBody"))).build();
            let mut response =
                ResponseBuilder::new().description(lines.join("; ")).content("application/json", content);
            if status == 429 {
                let seconds = HeaderBuilder::new()
                    .schema(Some(ObjectBuilder::new().schema_type(Type::Integer).minimum(Some(0))))
                    .description(Some("Seconds to wait"));
                response = response.header("Retry-After", seconds.build());
            }
            if status == 401 {
                let scheme = HeaderBuilder::new()
                    .schema(Some(ObjectBuilder::new().schema_type(Type::String)))
                    .description(Some("`Bearer`"));
                response = response.header("WWW-Authenticate", scheme.build());
            }
            (status.to_string(), RefOr::T(response.build()))
        })
        .collect()
}

/// Declares a set of error codes as a type usable in `responses(...)`. `Code @ [422]` keeps
/// only some statuses of a code.
macro_rules! error_set {
    ($(#[$doc:meta])* $name:ident: $($code:ident $(@ [$($status:literal),+])?),+ $(,)?) => {
        $(#[$doc])*
        pub struct $name;
        impl IntoResponses for $name {
            fn responses() -> BTreeMap<String, RefOr<Response>> {
                responses(&[$((ErrorCode::$code, &[$($($status),+)?])),+])
            }
        }
    };
}

error_set!(
    /// A read that needs the token only.
    Read: Unauthorized
);
error_set!(
    /// A read of one resource by name or id.
    ReadOne: Unauthorized, NotFound
);
error_set!(
    /// A read of one resource by id, computed on the worker pool.
    PooledRead: Unauthorized, NotFound, Overloaded, TimedOut
);
error_set!(
    /// A page or an asset of the viewer: static, no token.
    Page: NotFound
);
error_set!(
    /// An export of a finished job's trajectory.
    Export: Unauthorized, NotFound, JobFailed, NoTrajectory
);
error_set!(
    /// A read with query parameters.
    Query: Unauthorized, InvalidRequest @ [422]
);
error_set!(
    /// Removing a registered arm (`/v1/arms/default` is a path of its own, so 405 there).
    Remove: Unauthorized, NotFound, InvalidRequest @ [405, 422]
);
error_set!(
    /// A JSON body, answered without the worker pool.
    Body: InvalidRequest, Unauthorized, PayloadTooLarge, UnsupportedMediaType
);
error_set!(
    /// A JSON body queued as a job (its endpoints checked first).
    Queued: InvalidRequest, Unauthorized, PayloadTooLarge, UnsupportedMediaType, Overloaded
);
error_set!(
    /// A plan request queued as a job: its endpoints are checked before queueing.
    QueuedPlan: InvalidRequest, Unauthorized, PayloadTooLarge, UnsupportedMediaType, Overloaded,
        StartInCollision, GoalInCollision, StartUnreachable, GoalUnreachable, NoIkSolution
);
error_set!(
    /// Registering an arm: a JSON body answered on the worker pool (405 on `/v1/arms/default`).
    Register: InvalidRequest @ [400, 405, 408, 422], Unauthorized, PayloadTooLarge, UnsupportedMediaType, Overloaded,
        TimedOut
);
error_set!(
    /// A JSON body answered on the worker pool, within the default deadline.
    Pooled: InvalidRequest, Unauthorized, PayloadTooLarge, UnsupportedMediaType, Overloaded, TimedOut
);
error_set!(
    /// Inverse kinematics on the worker pool.
    PooledIk: InvalidRequest, Unauthorized, PayloadTooLarge, UnsupportedMediaType, Overloaded, TimedOut,
        NoIkSolution
);
error_set!(
    /// A synchronous plan: every planner outcome.
    Plan: InvalidRequest, Unauthorized, PayloadTooLarge, UnsupportedMediaType, Overloaded, TimedOut,
        Cancelled, StartInCollision, GoalInCollision, StartUnreachable, GoalUnreachable, NoIkSolution,
        PlanningFailed, Internal
);

#[cfg(test)]
mod tests {
    use super::*;
    use crate::api::errors::api_error::status_of;

    #[test]
    fn every_code_is_answered_with_its_usual_status() {
        let all = [
            ErrorCode::InvalidRequest,
            ErrorCode::StartInCollision,
            ErrorCode::GoalInCollision,
            ErrorCode::StartUnreachable,
            ErrorCode::GoalUnreachable,
            ErrorCode::NoIkSolution,
            ErrorCode::PlanningFailed,
            ErrorCode::TimedOut,
            ErrorCode::Cancelled,
            ErrorCode::Overloaded,
            ErrorCode::Unauthorized,
            ErrorCode::NotFound,
            ErrorCode::PayloadTooLarge,
            ErrorCode::UnsupportedMediaType,
            ErrorCode::JobFailed,
            ErrorCode::NoTrajectory,
            ErrorCode::Internal,
        ];
        for code in all {
            let usual = status_of(code).as_u16();
            assert!(statuses(code).iter().any(|&(s, _)| s == usual), "{code:?} lacks {usual}");
        }
    }

    #[test]
    fn one_wording_per_status_and_the_headers() {
        let plan = Plan::responses();
        let keys: Vec<&str> = plan.keys().map(String::as_str).collect();
        assert_eq!(keys, ["400", "401", "408", "409", "413", "414", "415", "422", "429", "431", "500", "503", "504"]);
        let RefOr::T(overloaded) = &plan["429"] else { panic!("inline") };
        assert!(overloaded.headers.contains_key("Retry-After"));
        let RefOr::T(fk) = &Pooled::responses()["504"] else { panic!("inline") };
        let RefOr::T(plan_504) = &plan["504"] else { panic!("inline") };
        assert_eq!(fk.description, plan_504.description);
        assert!(!Query::responses().contains_key("400"));
    }
}
