"""Schemathesis hooks for tests/fuzz_openapi.sh: no 5xx except a documented 504 TIMED_OUT."""

import schemathesis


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
