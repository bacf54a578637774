#!/usr/bin/env bash
# Scale-out test: a real redis-server on loopback, three Eyrie replicas sharing it.
# Kill -9 mid-job (takeover, attempt 2, same result as a replay), SIGSTOP past the lease (the
# stale replica writes nothing), cancel and Server-Sent Events across replicas, Redis stopped
# and restarted, SIGTERM hand-back. One line per check, then "N passed, M failed".
#
#   bash tests/scaleout.sh          # needs redis-server, curl, jq, python3 and target/release/eyrie
#
# EYRIE_BIN overrides the binary. Everything listens on 127.0.0.1 and is stopped by PID.
set -uo pipefail

cd "$(dirname "$0")/.."
BIN=${EYRIE_BIN:-target/release/eyrie}
PASSED=0
FAILED=0
WORK=$(mktemp -d)
LEASE_MS=1500
HEARTBEAT_MS=300
declare -A PIDS PORTS
REDIS_PORT=""

for tool in redis-server redis-cli curl jq python3; do
    command -v "$tool" >/dev/null || { echo "scaleout: $tool is required" >&2; exit 2; }
done
[[ -x "$BIN" ]] || { echo "scaleout: $BIN not built (cargo build --release)" >&2; exit 2; }

free_port() { python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'; }

stop_pid() { # stop_pid PID: SIGCONT (in case it is frozen), SIGKILL after 5 s of SIGTERM
    local pid=$1
    kill -CONT "$pid" 2>/dev/null
    kill -TERM "$pid" 2>/dev/null || return 0
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || return 0; sleep 0.1; done
    kill -KILL "$pid" 2>/dev/null
}

cleanup() {
    for name in "${!PIDS[@]}"; do stop_pid "${PIDS[$name]}"; done
    [[ -f "$WORK/redis.pid" ]] && stop_pid "$(cat "$WORK/redis.pid")"
    rm -rf "$WORK"
}
trap cleanup EXIT

ok() { PASSED=$((PASSED + 1)); printf 'ok    %s\n' "$1"; }
fail() { FAILED=$((FAILED + 1)); printf 'FAIL  %s: %s\n' "$1" "$2"; }
check() { if [[ "$2" == "true" ]]; then ok "$1"; else fail "$1" "${3:-}"; fi; }

url() { echo "http://127.0.0.1:${PORTS[$1]}"; }
# get NAME PATH: the body; status in $WORK/status
get() { curl -sS -o - -w '' --max-time 10 "$(url "$1")$2" 2>/dev/null; }
status_of() { curl -sS -o /dev/null -w '%{http_code}' --max-time 10 "$(url "$1")$2" 2>/dev/null; }
submit() { # submit NAME BODY: the job id
    curl -sS --max-time 10 -H 'Content-Type: application/json' -d "$2" "$(url "$1")/v1/jobs" | jq -r .id
}
job() { get "$1" "/v1/jobs/$2"; }
field() { job "$1" "$2" | jq -r "$3"; }

start_redis() {
    redis-server --port "$REDIS_PORT" --bind 127.0.0.1 --save '' --appendonly no --daemonize yes \
        --pidfile "$WORK/redis.pid" --logfile "$WORK/redis.log" >/dev/null
    for _ in $(seq 50); do redis-cli -p "$REDIS_PORT" ping 2>/dev/null | grep -q PONG && return 0; sleep 0.1; done
    return 1
}

start_replica() { # start_replica NAME
    local name=$1
    PORTS[$name]=$(free_port)
    "$BIN" serve --bind "127.0.0.1:${PORTS[$name]}" --store "redis://127.0.0.1:$REDIS_PORT/0" \
        --replica-id "$name" --lease-ms "$LEASE_MS" --heartbeat-ms "$HEARTBEAT_MS" --workers 1 \
        --shutdown-grace-secs 1 >"$WORK/$name.log" 2>&1 &
    PIDS[$name]=$!
}

wait_ready() { # wait_ready NAME [SECONDS]
    for _ in $(seq $((${2:-20} * 10))); do
        [[ "$(status_of "$1" /readyz)" == 200 ]] && return 0
        sleep 0.1
    done
    return 1
}

wait_status() { # wait_status NAME ID JQ_FILTER SECONDS: true once the filter holds
    for _ in $(seq $(($4 * 10))); do
        job "$1" "$2" | jq -e "$3" >/dev/null 2>&1 && return 0
        sleep 0.1
    done
    return 1
}

other() { # other NAME...: a live replica not among the names
    for name in "${!PIDS[@]}"; do
        local skip=""
        for not in "$@"; do [[ "$name" == "$not" ]] && skip=1; done
        [[ -z "$skip" ]] && { echo "$name"; return; }
    done
}

# A plan that runs a few seconds on one worker, and one that runs far longer.
MEDIUM='{"scenario": "paper/four", "algorithm": "igeo", "seed": 11, "population": 100, "iterations": 10000, "waypoints": 8}'
LONG='{"scenario": "paper/four", "algorithm": "igeo", "seed": 12, "population": 100, "iterations": 50000, "waypoints": 30}'

REDIS_PORT=$(free_port)
start_redis || { echo "scaleout: redis-server did not start" >&2; exit 2; }
for name in r1 r2 r3; do start_replica "$name"; done
for name in r1 r2 r3; do wait_ready "$name" 30 || { echo "scaleout: $name not ready" >&2; cat "$WORK/$name.log" >&2; exit 2; }; done
ok "redis and three replicas ready"

# --- every replica answers for every job; one shared list
id=$(submit r1 '{"scenario": "paper/one", "iterations": 20, "seed": 3}')
wait_status r2 "$id" '.status == "succeeded"' 30
seen=$(jq -n --argjson a "$(job r2 "$id")" --argjson b "$(job r3 "$id")" \
    '$a.status == "succeeded" and $a.result.path.length > 0 and $a == $b')
check "a job made on r1 is seen on r2 and r3 with its result" "$seen" "$(job r2 "$id" | head -c 300)"
[[ "$(job r2 "$id" | jq -r '.attempt >= 1 and (.replica | length > 0)')" == "true" ]] && ok "a job shows replica and attempt" || fail "a job shows replica and attempt" "$(job r2 "$id" | jq -c '{replica, attempt}')"
lists=$(for n in r1 r2 r3; do get "$n" '/v1/jobs?limit=100' | jq -c '[.total, [.items[].id]]'; done | sort -u | wc -l)
check "GET /v1/jobs is the same list on every replica" "$([[ $lists == 1 ]] && echo true)" "$lists different lists"
check "plots from any replica" "$([[ $(status_of r3 "/v1/jobs/$id/plots/path.svg") == 200 ]] && echo true)"
cancelled_queued=$(curl -sS -X DELETE --max-time 10 "$(url r1)/v1/jobs/$id" -o /dev/null -w '%{http_code}')
check "DELETE of a finished job through any replica is 200" "$([[ $cancelled_queued == 200 ]] && echo true)" "$cancelled_queued"

# --- kill -9 mid-job: takeover after the lease, attempt 2, the same result as a replay
id=$(submit r1 "$MEDIUM")
wait_status r1 "$id" '.status == "running" and .progress.iteration > 0' 30
victim=$(field r1 "$id" .replica)
survivor=$(other "$victim")
killed_at=$(date +%s%3N)
kill -KILL "${PIDS[$victim]}"
wait "${PIDS[$victim]}" 2>/dev/null
unset "PIDS[$victim]"
if wait_status "$survivor" "$id" ".status == \"running\" and .attempt == 2 and .replica != \"$victim\"" 20; then
    taken_at=$(date +%s%3N)
    ok "kill -9 of $victim: the job is taken over ($((taken_at - killed_at)) ms after the kill, lease $LEASE_MS ms)"
else
    fail "kill -9: takeover" "$(job "$survivor" "$id" | jq -c '{status, replica, attempt}')"
fi
wait_status "$survivor" "$id" '.status != "running" and .status != "queued"' 90
job "$survivor" "$id" >"$WORK/first.json"
check "the taken-over job ends once: succeeded, attempt 2" "$(jq '.status == "succeeded" and .attempt == 2' "$WORK/first.json")" \
    "$(jq -c '{status, attempt, error}' "$WORK/first.json")"
replay=$(submit "$survivor" "$MEDIUM")
wait_status "$survivor" "$replay" '.status == "succeeded"' 90
job "$survivor" "$replay" >"$WORK/replay.json"
same=$(jq -n --slurpfile a "$WORK/first.json" --slurpfile b "$WORK/replay.json" \
    '($a[0].result | del(.elapsed_ms)) == ($b[0].result | del(.elapsed_ms)) and ($a[0].result.fitness != null)')
check "its result equals the same request replayed (bit for bit, but elapsed_ms)" "$same"
start_replica r4
wait_ready r4 30 || fail "r4 ready" "$(tail -5 "$WORK/r4.log")"

# --- SIGSTOP past the lease: another replica finishes it; the frozen one writes nothing
id=$(submit "$survivor" "$MEDIUM")
wait_status "$survivor" "$id" '.status == "running" and .progress.iteration > 0' 30
frozen=$(field "$survivor" "$id" .replica)
watcher=$(other "$frozen")
kill -STOP "${PIDS[$frozen]}"
if wait_status "$watcher" "$id" ".status == \"running\" and .attempt == 2 and .replica != \"$frozen\"" 20; then
    ok "SIGSTOP of $frozen past the lease: taken over with attempt 2"
else
    fail "SIGSTOP: takeover" "$(job "$watcher" "$id" | jq -c '{status, replica, attempt}')"
fi
wait_status "$watcher" "$id" '.status == "succeeded"' 90
job "$watcher" "$id" >"$WORK/before.json"
kill -CONT "${PIDS[$frozen]}"
sleep $(((LEASE_MS + 999) / 1000 + 1))
job "$watcher" "$id" >"$WORK/after.json"
check "woken, the stale replica writes nothing (the job is unchanged)" \
    "$(jq -n --slurpfile a "$WORK/before.json" --slurpfile b "$WORK/after.json" '$a[0] == $b[0] and $a[0].status == "succeeded"')" \
    "$(jq -c '{status, replica, attempt}' "$WORK/after.json")"
lost=$(get "$frozen" /metrics | awk '/^eyrie_replica_leases_lost_total/ {print $2}')
check "the stale replica counts a lost lease" "$([[ "${lost:-0}" -ge 1 ]] && echo true)" "leases_lost=$lost"

# --- cancel through another replica, and SSE through another replica
id=$(submit "$watcher" "$LONG")
wait_status "$watcher" "$id" '.status == "running" and .progress.iteration > 0' 30
runner=$(field "$watcher" "$id" .replica)
viewer=$(other "$runner")
curl -sN --max-time 15 "$(url "$viewer")/v1/jobs/$id/events" >"$WORK/sse" 2>/dev/null &
sse=$!
sleep 2
canceller=$(other "$runner" "$viewer")
asked=$(date +%s%3N)
curl -sS -X DELETE --max-time 10 "$(url "$canceller")/v1/jobs/$id" -o /dev/null
if wait_status "$canceller" "$id" '.status == "cancelled"' 10; then
    ok "a cancel sent to $canceller stops the job on $runner ($(($(date +%s%3N) - asked)) ms; heartbeat $HEARTBEAT_MS ms)"
else
    fail "cancel across replicas" "$(job "$canceller" "$id" | jq -c '{status, replica}')"
fi
wait "$sse" 2>/dev/null
progress=$(grep -c '^event: progress' "$WORK/sse")
iters=$(grep '^data:' "$WORK/sse" | sed 's/^data: //' | jq -s '[.[].progress.iteration] | (. == sort) and (length > 1)')
check "SSE through $viewer shows the progress of the job on $runner ($progress events, rising)" \
    "$([[ $progress -ge 2 && $iters == true ]] && echo true)" "$(head -c 300 "$WORK/sse")"
check "the event stream ends with the cancelled event" "$(grep -q '^event: cancelled' "$WORK/sse" && echo true)"

# --- Redis stopped: readyz 503, healthz 200, new jobs 503 + Retry-After; back by themselves
stop_pid "$(cat "$WORK/redis.pid")"
sleep 1
one=$(other)
check "Redis down: /readyz is 503" "$([[ $(status_of "$one" /readyz) == 503 ]] && echo true)"
check "Redis down: /healthz is still 200" "$([[ $(status_of "$one" /healthz) == 200 ]] && echo true)"
code=$(curl -sS -D "$WORK/h" -o "$WORK/b" -w '%{http_code}' --max-time 10 -H 'Content-Type: application/json' \
    -d '{"scenario": "paper/one"}' "$(url "$one")/v1/jobs")
check "Redis down: a new job is 503 OVERLOADED with Retry-After" \
    "$([[ $code == 503 ]] && grep -qi '^retry-after:' "$WORK/h" && jq -e '.error.code == "OVERLOADED"' "$WORK/b" >/dev/null && echo true)" "$code $(cat "$WORK/b")"
start_redis
back=true
for name in "${!PIDS[@]}"; do wait_ready "$name" 20 || back=false; done
check "Redis back: every replica is ready again by itself" "$back"
id=$(submit "$one" '{"scenario": "paper/two", "iterations": 30, "seed": 5}')
check "Redis back: a new job runs to the end" "$(wait_status "$one" "$id" '.status == "succeeded"' 30 && echo true)"

# --- SIGTERM: the running job is handed back at once after the grace period, not after a lease
id=$(submit "$one" "$LONG")
wait_status "$one" "$id" '.status == "running" and .progress.iteration > 0' 30
leaving=$(field "$one" "$id" .replica)
staying=$(other "$leaving")
kill -TERM "${PIDS[$leaving]}"
termed=$(date +%s%3N)
wait "${PIDS[$leaving]}" 2>/dev/null
unset "PIDS[$leaving]"
if wait_status "$staying" "$id" ".status == \"running\" and .replica != \"$leaving\"" 10; then
    ok "SIGTERM of $leaving: its job runs elsewhere $(($(date +%s%3N) - termed)) ms later (grace 1 s)"
else
    fail "SIGTERM hand-back" "$(job "$staying" "$id" | jq -c '{status, replica, attempt}')"
fi
check "the replica that left handed the job back" "$(grep -q 'handed back' "$WORK/$leaving.log" && echo true)"
curl -sS -X DELETE --max-time 10 "$(url "$staying")/v1/jobs/$id" -o /dev/null

echo "$PASSED passed, $FAILED failed"
((FAILED == 0))
