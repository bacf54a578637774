#!/usr/bin/env bash
# Smoke test of a running Eyrie with curl and jq: one line per check, then "N passed, M failed".
#
#   bash tests/smoke.sh                        # starts target/release/eyrie on a free loopback port
#   BASE_URL=http://host:8080 bash tests/smoke.sh   # checks a deployed service (e.g. the container)
#
# EYRIE_BIN overrides the binary; EYRIE_API_TOKEN, when set, is sent as a bearer token.
set -uo pipefail

cd "$(dirname "$0")/.."
PASSED=0
FAILED=0
WORK=$(mktemp -d)
SERVER_PID=""

cleanup() {
    if [[ -n "$SERVER_PID" ]]; then
        kill -TERM "$SERVER_PID" 2>/dev/null
        wait "$SERVER_PID" 2>/dev/null
    fi
    rm -rf "$WORK"
}
trap cleanup EXIT

for tool in curl jq; do
    command -v "$tool" >/dev/null || { echo "smoke: $tool is required" >&2; exit 2; }
done

ok() { PASSED=$((PASSED + 1)); printf 'ok    %s\n' "$1"; }
fail() { FAILED=$((FAILED + 1)); printf 'FAIL  %s: %s\n' "$1" "$2"; }

# req METHOD PATH [BODY] [CONTENT_TYPE]: sets STATUS, BODY (file $WORK/body) and CTYPE.
req() {
    local method=$1 path=$2 body=${3-} ctype=${4-application/json}
    local args=(-sS -o "$WORK/body" -D "$WORK/headers" -w '%{http_code}' -X "$method" --max-time 60)
    [[ -n "${EYRIE_API_TOKEN-}" ]] && args+=(-H "Authorization: Bearer $EYRIE_API_TOKEN")
    if [[ -n "$body" ]]; then
        args+=(--data-binary "$body") # "@file" sends a file
        args+=(-H "Content-Type: $ctype")
    fi
    STATUS=$(curl "${args[@]}" "$BASE_URL$path" 2>"$WORK/curl_err") || STATUS="curl-error:$(cat "$WORK/curl_err")"
    BODY=$(cat "$WORK/body" 2>/dev/null)
    CTYPE=$(grep -i '^content-type:' "$WORK/headers" 2>/dev/null | tail -1 | cut -d' ' -f2- | tr -d '\r')
}

# expect NAME STATUS JQ_FILTER: passes when the status matches and the filter is true on BODY.
expect() {
    local name=$1 status=$2 filter=${3-true}
    if [[ "$STATUS" != "$status" ]]; then
        fail "$name" "status $STATUS, expected $status; body: ${BODY:0:300}"
    elif ! jq -e "$filter" >/dev/null 2>&1 <<<"$BODY"; then
        fail "$name" "$filter is not true of: ${BODY:0:300}"
    else
        ok "$name"
    fi
}

# error_case NAME STATUS CODE: the answer is STATUS with {"error": {"code": CODE}}.
error_case() {
    expect "$1 -> $2 $3" "$2" ".error.code == \"$3\" and (.error.message | length > 0)"
}

start_server() {
    local bin=${EYRIE_BIN:-target/release/eyrie}
    if [[ ! -x "$bin" ]]; then
        echo "smoke: building $bin" >&2
        cargo build --release --bin eyrie >&2 || exit 2
    fi
    local port
    port=$(python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
    BASE_URL="http://127.0.0.1:$port"
    EYRIE_BIND="127.0.0.1:$port" RUST_LOG=warn "$bin" serve >"$WORK/server.log" 2>&1 &
    SERVER_PID=$!
    for _ in $(seq 1 150); do
        curl -fsS "$BASE_URL/healthz" >/dev/null 2>&1 && return 0
        kill -0 "$SERVER_PID" 2>/dev/null || break
        sleep 0.2
    done
    echo "smoke: the server did not come up on $BASE_URL" >&2
    cat "$WORK/server.log" >&2
    exit 2
}

if [[ -z "${BASE_URL-}" ]]; then
    start_server
fi
BASE_URL=${BASE_URL%/}
echo "smoke: checking $BASE_URL"

# --- health and readiness -------------------------------------------------------------------
req GET /healthz
expect "GET /healthz is ok" 200 '.status == "ok"'
req GET /readyz
expect "GET /readyz is ready" 200 '.status == "ready" and .workers >= 1'

# --- a plan on each paper scenario ----------------------------------------------------------
req GET /v1/scenarios
expect "GET /v1/scenarios lists the paper scenarios" 200 '[.scenarios[] | select(.name | startswith("paper/"))] | length >= 4'
mapfile -t PAPER < <(jq -r '.scenarios[] | select(.name | startswith("paper/")) | "\(.name) \(.shortest_length)"' <<<"$BODY")
for entry in "${PAPER[@]}"; do
    read -r name shortest <<<"$entry"
    req POST /v1/plan "{\"scenario\": \"$name\", \"seed\": 1}"
    # A collision-free path between the paper's endpoints is at least the straight line, 821.58
    # mm, and at least the scenario's shortest known length (less 0.5 % for a better optimum).
    expect "POST /v1/plan $name: collision-free, length >= shortest $shortest mm" 200 \
        ".path.collision_free == true and .path.length >= 821.58 and .path.length >= $shortest * 0.995 and (.convergence | length) > 0"
done

# --- a job's whole life: create, poll, events, cancel ---------------------------------------
req POST /v1/jobs '{"scenario": "paper/four", "population": 50, "iterations": 100000, "seed": 3}'
expect "POST /v1/jobs (a long job) -> 202 with links" 202 '(.id | length) == 36 and .links.events != null'
JOB=$(jq -r '.id // empty' <<<"$BODY")
req GET "/v1/jobs/$JOB"
expect "GET /v1/jobs/{id} polls it" 200 "(.status == \"queued\" or .status == \"running\") and .id == \"$JOB\""
curl -sS -N --max-time 0.7 -H 'Accept: text/event-stream' \
    ${EYRIE_API_TOKEN:+-H "Authorization: Bearer $EYRIE_API_TOKEN"} \
    "$BASE_URL/v1/jobs/$JOB/events" >"$WORK/events" 2>/dev/null
if grep -q '^data:' "$WORK/events"; then
    ok "GET /v1/jobs/{id}/events streams Server-Sent Events"
else
    fail "GET /v1/jobs/{id}/events streams Server-Sent Events" "no data: line in $(head -c 300 "$WORK/events")"
fi
req DELETE "/v1/jobs/$JOB"
expect "DELETE /v1/jobs/{id} -> 202" 202 '.status == "cancelled" or .status == "running"'
for _ in $(seq 1 50); do
    req GET "/v1/jobs/$JOB"
    [[ "$(jq -r .status <<<"$BODY")" == "cancelled" ]] && break
    sleep 0.2
done
expect "the cancelled job ends cancelled with code CANCELLED" 200 '.status == "cancelled" and .error.code == "CANCELLED"'

req POST /v1/jobs '{"scenario": "paper/four", "seed": 1}'
JOB=$(jq -r '.id // empty' <<<"$BODY")
for _ in $(seq 1 150); do
    req GET "/v1/jobs/$JOB"
    case "$(jq -r .status <<<"$BODY")" in succeeded | failed | cancelled) break ;; esac
    sleep 0.2
done
expect "a short job runs to succeeded with a result" 200 '.status == "succeeded" and .result.path.collision_free == true'
for figure in convergence path; do
    req GET "/v1/jobs/$JOB/plots/$figure.svg"
    if [[ "$STATUS" == 200 && "$CTYPE" == image/svg+xml* && "$BODY" == *"<svg"* ]]; then
        ok "GET /v1/jobs/{id}/plots/$figure.svg is SVG"
    else
        fail "GET /v1/jobs/{id}/plots/$figure.svg is SVG" "status $STATUS, type $CTYPE"
    fi
done
req GET "/v1/jobs/$JOB/plots/joints.svg"
if [[ "$STATUS" == 200 && "$CTYPE" == image/svg+xml* ]]; then
    ok "GET /v1/jobs/{id}/plots/joints.svg is SVG (the plan has a trajectory)"
else
    expect "GET /v1/jobs/{id}/plots/joints.svg without a trajectory -> 404 NOT_FOUND" 404 \
        '.error.code == "NOT_FOUND" and .error.details.reason == "NO_TRAJECTORY"'
fi

req POST /v1/benchmarks '{"scenarios": ["paper/one"], "algorithms": ["igeo", "de"], "runs": 2, "population": 10, "iterations": 20}'
BENCH=$(jq -r '.id // empty' <<<"$BODY")
for _ in $(seq 1 150); do
    req GET "/v1/jobs/$BENCH"
    case "$(jq -r .status <<<"$BODY")" in succeeded | failed | cancelled) break ;; esac
    sleep 0.2
done
req GET "/v1/jobs/$BENCH/plots/convergence.svg"
if [[ "$STATUS" == 200 && "$CTYPE" == image/svg+xml* && "$BODY" == *"IGEO (mean of 2 runs)"* ]]; then
    ok "a benchmark job serves convergence.svg with every algorithm"
else
    fail "a benchmark job serves convergence.svg with every algorithm" "status $STATUS, type $CTYPE: ${BODY:0:200}"
fi

# --- kinematics -----------------------------------------------------------------------------
# Known values of the paper's arm (standard D-H reading of Table 1), flange frame.
req POST /v1/kinematics/fk '{"joints": [0, 0, 0, 0, 0, 0]}'
expect "FK at q = 0 is (0, -174, 530) mm" 200 \
    '(.pose.position[0] | fabs) < 1e-6 and ((.pose.position[1] + 174) | fabs) < 1e-6 and ((.pose.position[2] - 530) | fabs) < 1e-6'
req POST /v1/kinematics/fk '{"joints": [0.1, -0.5, 1.0, 0.3, 1.2, -0.4]}'
expect "FK at q = (0.1, -0.5, 1.0, 0.3, 1.2, -0.4) is (63.833, -124.892, 457.902) mm" 200 \
    '((.pose.position[0] - 63.833) | fabs) < 1e-3 and ((.pose.position[1] + 124.892) | fabs) < 1e-3 and ((.pose.position[2] - 457.902) | fabs) < 1e-3'
POSE=$(jq -c "{pose: {position: .pose.position, quaternion: .pose.quaternion}}" <<<"$BODY")
req POST /v1/kinematics/ik "$POSE"
expect "IK of that pose returns solutions" 200 '(.solutions | length) >= 1'
FIRST=$(jq -c '.solutions[0].joints // .solutions[0]' <<<"$BODY")
req POST /v1/kinematics/fk "{\"joints\": $FIRST}"
expect "FK of the first IK solution is the pose again (1e-3 mm)" 200 \
    '((.pose.position[0] - 63.833) | fabs) < 1e-3 and ((.pose.position[1] + 124.892) | fabs) < 1e-3 and ((.pose.position[2] - 457.902) | fabs) < 1e-3'

# --- OpenAPI --------------------------------------------------------------------------------
req GET /openapi.json
expect "GET /openapi.json is OpenAPI 3 with the plan, job and plot paths" 200 \
    '(.openapi | startswith("3.")) and .paths["/v1/plan"] != null and .paths["/v1/jobs/{id}"] != null and .paths["/v1/jobs/{id}/plots/{figure}"] != null'

# --- errors, each with its code ---------------------------------------------------------------
req POST /v1/plan '{"scenario": "paper/four",'
error_case "bad JSON" 400 INVALID_REQUEST
req POST /v1/plan '{"scenario": "paper/four", "clearance": 1e999}'
if [[ "$STATUS" == 400 || "$STATUS" == 422 ]]; then
    error_case "non-finite number (1e999)" "$STATUS" INVALID_REQUEST
else
    fail "non-finite number (1e999) -> 400/422 INVALID_REQUEST" "status $STATUS; body: ${BODY:0:300}"
fi
head -c 2000000 /dev/zero | tr '\0' ' ' >"$WORK/big.json"
req POST /v1/plan "@$WORK/big.json"
error_case "oversize body (2 MB)" 413 PAYLOAD_TOO_LARGE
req POST /v1/plan '{"scenario": "paper/nowhere"}'
expect "unknown scenario -> 422 INVALID_REQUEST naming the field" 422 \
    '.error.code == "INVALID_REQUEST" and .error.field == "scenario"'
req POST /v1/plan '{"scenario": "paper/one", "mode": "arm"}'
error_case "unreachable goal (the paper's, in arm mode)" 422 GOAL_UNREACHABLE
req POST /v1/plan '{"scenario": "paper/one"}' text/plain
error_case "wrong content type (text/plain)" 415 UNSUPPORTED_MEDIA_TYPE
req GET /v1/jobs/00000000-0000-4000-8000-000000000000
error_case "unknown job" 404 NOT_FOUND

echo "$PASSED passed, $FAILED failed"
[[ "$FAILED" == 0 ]]
