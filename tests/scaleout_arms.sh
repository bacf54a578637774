#!/usr/bin/env bash
# Registered arms shared and kept: a real redis-server on loopback, two Eyrie replicas on it.
# A URDF arm registered on one replica plans a job on the other; a job accepted before the arm
# is replaced keeps the arm it was accepted with; after both replicas restart the arm is still
# there and plans; a delete on one is seen on the other. One line per check, then
# "N passed, M failed".
#
#   bash tests/scaleout_arms.sh     # needs redis-server, redis-cli, curl, jq, python3 and target/release/eyrie
#
# EYRIE_BIN overrides the binary. Everything listens on 127.0.0.1 and is stopped by PID.
set -uo pipefail

cd "$(dirname "$0")/.."
BIN=${EYRIE_BIN:-target/release/eyrie}
PASSED=0
FAILED=0
WORK=$(mktemp -d)
declare -A PIDS PORTS

for tool in redis-server redis-cli curl jq python3; do
    command -v "$tool" >/dev/null || { echo "scaleout_arms: $tool is required" >&2; exit 2; }
done
[[ -x "$BIN" ]] || { echo "scaleout_arms: $BIN not built (cargo build --release)" >&2; exit 2; }

free_port() { python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'; }

stop_pid() { # stop_pid PID: SIGKILL after 5 s of SIGTERM
    local pid=$1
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
status_of() { curl -sS -o /dev/null -w '%{http_code}' --max-time 10 "$(url "$1")$2" 2>/dev/null; }
put_arm() { # put_arm NAME ARM FILE: the status; the body in $WORK/put.json
    curl -sS -o "$WORK/put.json" -w '%{http_code}' --max-time 30 -X PUT -H 'Content-Type: application/json' \
        --data-binary "@$3" "$(url "$1")/v1/arms/$2"
}
submit() { # submit NAME BODY: the job id
    curl -sS --max-time 10 -H 'Content-Type: application/json' -d "$2" "$(url "$1")/v1/jobs" | jq -r .id
}
job() { curl -sS --max-time 10 "$(url "$1")/v1/jobs/$2"; }
wait_done() { # wait_done NAME ID SECONDS: true once the job finished
    for _ in $(seq $(($3 * 10))); do
        job "$1" "$2" | jq -e '.status == "succeeded" or .status == "failed"' >/dev/null 2>&1 && return 0
        sleep 0.1
    done
    return 1
}

REDIS_PORT=$(free_port)
redis-server --port "$REDIS_PORT" --bind 127.0.0.1 --save '' --appendonly no --daemonize yes \
    --pidfile "$WORK/redis.pid" --logfile "$WORK/redis.log" >/dev/null
for _ in $(seq 50); do redis-cli -p "$REDIS_PORT" ping 2>/dev/null | grep -q PONG && break; sleep 0.1; done

start_replica() { # start_replica NAME
    local name=$1
    PORTS[$name]=$(free_port)
    "$BIN" serve --bind "127.0.0.1:${PORTS[$name]}" --store "redis://127.0.0.1:$REDIS_PORT/0" \
        --replica-id "$name" --workers 1 --shutdown-grace-secs 1 >>"$WORK/$name.log" 2>&1 &
    PIDS[$name]=$!
}
wait_ready() { # wait_ready NAME
    for _ in $(seq 300); do
        [[ "$(status_of "$1" /readyz)" == 200 ]] && return 0
        sleep 0.1
    done
    echo "scaleout_arms: $1 not ready" >&2
    tail -5 "$WORK/$1.log" >&2
    return 1
}
restart_both() {
    for name in a b; do stop_pid "${PIDS[$name]}"; wait "${PIDS[$name]}" 2>/dev/null; unset "PIDS[$name]"; done
    for name in a b; do start_replica "$name"; done
    for name in a b; do wait_ready "$name" || exit 2; done
}

for name in a b; do start_replica "$name"; done
for name in a b; do wait_ready "$name" || exit 2; done
ok "redis and two replicas ready"

MBM=benchmarks/mbm-ur5
jq -n --rawfile urdf "$MBM/ur5_spherized.urdf" --rawfile srdf "$MBM/ur5.srdf" \
    '{urdf: $urdf, srdf: $srdf, group: "manipulator"}' >"$WORK/ur5.json"
jq -n '{urdf: "<robot name=\"two\"><link name=\"a\"/><link name=\"b\"><collision><geometry><sphere radius=\"0.05\"/></geometry></collision></link><joint name=\"j\" type=\"revolute\"><parent link=\"a\"/><child link=\"b\"/><axis xyz=\"0 0 1\"/><limit lower=\"-1\" upper=\"1\" velocity=\"1\" effort=\"1\"/></joint></robot>"}' >"$WORK/one.json"
PLAN='{"arm": "cell", "mode": "arm", "seed": 5, "start": {"joints": [0, -1.0, 1.6, -0.6, 1.57, 0]}, "goal": {"joints": [1.2, -1.3, 1.3, -0.5, 1.57, 0]}}'

status=$(put_arm a cell "$WORK/ur5.json")
check "PUT /v1/arms/cell (URDF) on replica a: 201" "$([[ $status == 201 ]] && echo true)" "$status $(head -c 300 "$WORK/put.json")"
listed=$(curl -sS --max-time 10 "$(url b)/v1/arms" | jq '[.arms[].name] | index("cell") != null')
check "replica b lists it" "$listed"
id=$(submit b "$PLAN")
wait_done b "$id" 60
done_b=$(job b "$id" | jq '.status == "succeeded" and (.result.trajectory.points[0].positions | length) == 6')
check "a job naming it, made on replica b, succeeds with 6 joints" "$done_b" "$(job b "$id" | jq -c '{status, error}')"

# A job captures its arm when accepted: replacing the arm at once does not change it.
id=$(submit b "$PLAN")
status=$(put_arm a cell "$WORK/one.json")
check "the arm is replaced on a (200)" "$([[ $status == 200 ]] && echo true)" "$status"
wait_done a "$id" 60
kept=$(job a "$id" | jq '.status == "succeeded" and (.result.trajectory.points[-1].positions | length) == 6')
check "the job accepted before the replacement plans with the arm it was accepted with" "$kept" "$(job a "$id" | jq -c '{status, error}')"
dof=$(curl -sS --max-time 10 "$(url b)/v1/arms/cell" | jq .summary.dof)
check "replica b sees the replacement at once (1 joint)" "$([[ $dof == 1 ]] && echo true)" "$dof"
status=$(put_arm b cell "$WORK/ur5.json")
check "and b puts the UR5 back (200)" "$([[ $status == 200 ]] && echo true)" "$status"

restart_both
ok "both replicas restarted"
for name in a b; do
    dof=$(curl -sS --max-time 10 "$(url "$name")/v1/arms/cell" | jq .summary.dof)
    check "after the restart replica $name still has the arm (6 joints)" "$([[ $dof == 6 ]] && echo true)" "$dof"
done
id=$(submit a "$PLAN")
wait_done a "$id" 60
check "a job naming it after the restart succeeds" "$(job a "$id" | jq '.status == "succeeded"')" "$(job a "$id" | jq -c '{status, error}')"

deleted=$(curl -sS -o /dev/null -w '%{http_code}' --max-time 10 -X DELETE "$(url b)/v1/arms/cell")
gone=$(status_of a /v1/arms/cell)
check "DELETE on b (204) is seen on a (404)" "$([[ $deleted == 204 && $gone == 404 ]] && echo true)" "$deleted $gone"

echo "$PASSED passed, $FAILED failed"
((FAILED == 0))
