#!/usr/bin/env bash
# Jobs per second through K replicas sharing one Redis (loopback), for the README.
#
#   bash tests/scaleout_throughput.sh [REPLICAS] [JOBS]     # defaults: 3 replicas, 60 jobs
#
# Each replica has one worker; the jobs are short plans (paper/one, 50 × 200), submitted
# round-robin, and the clock runs from the first submission to the last job's end.
set -uo pipefail
cd "$(dirname "$0")/.."
BIN=${EYRIE_BIN:-target/release/eyrie}
REPLICAS=${1:-3}
JOBS=${2:-60}
WORK=$(mktemp -d)
PIDS=()
free_port() { python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'; }
cleanup() {
    for pid in "${PIDS[@]}"; do kill -TERM "$pid" 2>/dev/null; wait "$pid" 2>/dev/null; done
    [[ -f "$WORK/redis.pid" ]] && kill -TERM "$(cat "$WORK/redis.pid")" 2>/dev/null
    rm -rf "$WORK"
}
trap cleanup EXIT
RP=$(free_port)
redis-server --port "$RP" --bind 127.0.0.1 --save '' --appendonly no --daemonize yes --pidfile "$WORK/redis.pid" \
    --logfile "$WORK/redis.log" >/dev/null
sleep 0.5
PORTS=()
for i in $(seq "$REPLICAS"); do
    port=$(free_port)
    PORTS+=("$port")
    "$BIN" serve --bind "127.0.0.1:$port" --store "redis://127.0.0.1:$RP/0" --replica-id "t$i" --workers 1 \
        --heartbeat-ms 1000 --lease-ms 5000 >"$WORK/t$i.log" 2>&1 &
    PIDS+=($!)
done
for port in "${PORTS[@]}"; do
    for _ in $(seq 300); do [[ $(curl -s -o /dev/null -w '%{http_code}' "127.0.0.1:$port/readyz") == 200 ]] && break; sleep 0.1; done
done
start=$(date +%s%3N)
for k in $(seq "$JOBS"); do
    port=${PORTS[$((k % REPLICAS))]}
    curl -s -o /dev/null -H 'Content-Type: application/json' \
        -d "{\"scenario\": \"paper/one\", \"seed\": $k}" "127.0.0.1:$port/v1/jobs"
done
for _ in $(seq 6000); do
    done_count=$(curl -s "127.0.0.1:${PORTS[0]}/v1/jobs?status=succeeded&limit=1" | jq .total)
    [[ "$done_count" -ge "$JOBS" ]] && break
    sleep 0.05
done
end=$(date +%s%3N)
ms=$((end - start))
echo "$REPLICAS replicas, $JOBS jobs: $ms ms, $(python3 -c "print(round($JOBS / ($ms / 1000), 2))") jobs/s"
