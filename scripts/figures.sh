#!/usr/bin/env bash
# Regenerates the README's figures under docs/ for the paper's four-sphere scenario:
#   docs/path.svg and docs/convergence.svg (and docs/joints.svg when the plan has a
#   trajectory) from one IGEO plan job, fetched from /v1/jobs/{id}/plots/*.svg of a service
#   this script starts on a free loopback port; docs/bench-convergence.svg from
#   `eyrie bench --plots` over all six algorithms, 10 runs each.
# Usage: bash scripts/figures.sh   (EYRIE_BIN overrides target/release/eyrie)
set -euo pipefail
cd "$(dirname "$0")/.."
BIN=${EYRIE_BIN:-target/release/eyrie}
[[ -x "$BIN" ]] || cargo build --release --bin eyrie
mkdir -p docs
TMP=$(mktemp -d)
PORT=$(python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
EYRIE_BIND="127.0.0.1:$PORT" RUST_LOG=warn "$BIN" serve >"$TMP/server.log" 2>&1 &
SERVER=$!
trap 'kill -TERM $SERVER 2>/dev/null; rm -rf "$TMP"' EXIT
URL="http://127.0.0.1:$PORT"
until curl -fsS "$URL/healthz" >/dev/null 2>&1; do sleep 0.2; done

JOB=$(curl -fsS "$URL/v1/jobs" -H 'Content-Type: application/json' \
    -d '{"scenario": "paper/four", "algorithm": "igeo", "seed": 1}' | jq -r .id)
until [[ "$(curl -fsS "$URL/v1/jobs/$JOB" | jq -r .status)" =~ ^(succeeded|failed|cancelled)$ ]]; do sleep 0.2; done
curl -fsS "$URL/v1/jobs/$JOB" | jq '.result | {fitness, length: .path.length, collision_free: .path.collision_free, warnings: [.warnings[].code]}'
for figure in path convergence joints; do
    if curl -fsS "$URL/v1/jobs/$JOB/plots/$figure.svg" -o "$TMP/$figure.svg" 2>/dev/null; then
        mv "$TMP/$figure.svg" "docs/$figure.svg"
    else
        echo "no $figure.svg for this plan: $(curl -sS "$URL/v1/jobs/$JOB/plots/$figure.svg" | jq -r .error.message)"
        rm -f "docs/$figure.svg"
    fi
done

"$BIN" bench --scenarios paper/four --runs 10 --plots "$TMP/bench" >"$TMP/table.md"
mv "$TMP/bench/convergence.svg" docs/bench-convergence.svg
cat "$TMP/table.md"
ls -l docs/*.svg
