"""Schemathesis hooks for tests/fuzz_openapi.sh.

- no 5xx except a documented 504 TIMED_OUT;
- schema-valid requests are accepted (schemathesis' positive_data_acceptance) except where a
  rule the schema cannot state refuses them: the README's list "Rules the schema cannot state",
  mirrored in CROSS_FIELD_RULES below. Each such refusal is counted in $FUZZ_REFUSALS_LOG.
"""

import json
import os
import re

import schemathesis

# A well-formed request the planner cannot satisfy is answered 422 with its own code.
DOMAIN_CODES = {
    "START_IN_COLLISION",
    "GOAL_IN_COLLISION",
    "START_UNREACHABLE",
    "GOAL_UNREACHABLE",
    "NO_IK_SOLUTION",
    "PLANNING_FAILED",
}

# (rule, field pattern, message pattern) of the INVALID_REQUEST refusals that JSON Schema cannot
# express; the README lists the same rules.
CROSS_FIELD_RULES = [
    ("one value per joint of the arm", r"", r"one (entry|value) per joint|per joint \(\d+\)|joints?, got \d+|must have \d+ (entries|values)"),
    ("joint values within the arm's joint limits", r"joints|seed|configurations", r"outside|joint limit|within \["),
    ("unit quaternion, orthonormal rotation", r"quaternion|rotation", r"unit|normalised|non-zero|orthonormal|determinant|reflection|rotation matrix"),
    ("min below max (bounds, joint limits)", r"bounds|joint_limits", r"must be below|below max"),
    ("products within the budget (population x iterations, scaled joint limits, trajectory samples)",
     r"iterations|population|scaling|dt|max_velocity|max_acceleration|runs|samples", r"exceeds|budget|below the minimum|samples"),
    ("obstacle geometry (a solid convex hull, a closed mesh, indices within the vertices)",
     r"obstacles|planning_scene", r"span|flat|closed|manifold|vertex|vertices|triangle|hull|degenerate"),
    ("a named arm must exist (registered at run time)", r"arm", r"no (registered )?arm|unknown arm|not a known arm"),
    ("a built-in arm cannot be removed (the path parameter's `not` says so; the stateful phase reuses names it saw)",
     r"^name$", r"built-in arm"),
    ("URDF/SRDF text must describe a robot", r"arm|urdf|srdf", r"urdf|srdf|robot|xml|<"),
    ("deadline within this server's maximum (the document gives the default maximum)", r"deadline_ms", r"server's maximum"),
    ("an endpoint is one of a named pose, a position or joints", r"^(start|goal)", r"give one of"),
    ("ids and names are printable text (no control characters)", r"(^|\.)(id|name)$|\.id$", r"printable"),
    ("the archive query parameters go with an archive body (the Content-Type decides)", r"^query$", r"go with an archive body"),
    ("distinct joint names", r"joint_names", r"already the name"),
    ("a named pose is one of the SRDF's group states of a URDF arm", r"(^|\.)named$", r"named pose"),
    ("a sequence: `goal` or `segments`, in arm mode, its last segment stops (blend_radius 0), the budget covers every PTP segment",
     r"^(segments|mode)$|^segments\[\d+\]\.blend_radius$", r"not both|last segment|arm mode|exceeds the budget"),
]

OK_STATUSES = {401, 403, 404, 409, 429}


def _record(rule, case, field, message):
    path = os.environ.get("FUZZ_REFUSALS_LOG")
    if not path:
        return
    with open(path, "a", encoding="utf-8") as f:
        f.write(json.dumps({"rule": rule, "operation": f"{case.method} {case.path}", "field": field,
                            "message": message[:200]}) + "\n")


@schemathesis.check
def no_unexpected_server_error(ctx, response, case):
    """A 5xx is a bug unless it is the deadline passing (504 TIMED_OUT)."""
    if response.status_code < 500:
        return None
    code = None
    try:
        code = response.json().get("error", {}).get("code")
    except Exception:  # noqa: BLE001 - a non-JSON 5xx is itself the failure
        pass
    if response.status_code == 504 and code == "TIMED_OUT":
        return None
    raise AssertionError(f"server error {response.status_code} ({code}) for {case.method} {case.path}")


@schemathesis.check
def schema_valid_request_accepted(ctx, response, case):
    """positive_data_acceptance, less the documented rules the schema cannot state."""
    meta = case.meta
    if meta is None or not meta.generation.mode.is_positive:
        return None
    status = response.status_code
    if status < 400 or status >= 500 or status in OK_STATUSES:
        return None
    try:
        error = response.json().get("error", {})
    except Exception:  # noqa: BLE001 - a non-JSON refusal is itself the failure
        error = {}
    code, field, message = error.get("code"), error.get("field") or "", error.get("message") or ""
    if status == 422 and code in DOMAIN_CODES:
        _record(f"the planner's own answer ({code})", case, field, message)
        return None
    if status == 422 and code == "INVALID_REQUEST":
        for rule, field_pattern, pattern in CROSS_FIELD_RULES:
            if re.search(field_pattern, field) and re.search(pattern, message, re.IGNORECASE):
                _record(rule, case, field, message)
                return None
    raise AssertionError(
        f"schema-valid request refused: {status} {code} field={field!r}: {message[:300]}"
    )
