#!/usr/bin/env bash
# The viewer in a real browser: starts the release binary twice on loopback (open, and with a
# token), then drives Debian's chromium with Playwright (tests/viewer/test_view.py). Screenshots
# go to target/viewer-test/. Prints one line per check, then "N passed, M failed".
#
#   bash tests/viewer.sh          # needs target/release/eyrie, /usr/bin/chromium, .venv with playwright
#
# EYRIE_BIN overrides the binary, CHROMIUM the browser, VIEWER_PYTHON the interpreter. Outside CI
# a missing browser or Playwright skips the test with a message; under CI (CI=true) it fails.
set -uo pipefail
cd "$(dirname "$0")/.."

BIN=${EYRIE_BIN:-target/release/eyrie}
PY=${VIEWER_PYTHON:-.venv/bin/python}
export CHROMIUM=${CHROMIUM:-/usr/bin/chromium}
export VIEWER_OUT=${VIEWER_OUT:-target/viewer-test}
WORK=$(mktemp -d)
PIDS=()

cleanup() {
    for pid in "${PIDS[@]}"; do
        kill -TERM "$pid" 2>/dev/null
        wait "$pid" 2>/dev/null
    done
    rm -rf "$WORK"
}
trap cleanup EXIT

missing=""
[[ -x "$CHROMIUM" ]] || missing="$CHROMIUM"
"$PY" -c 'import playwright' 2>/dev/null || missing="${missing:+$missing, }playwright in $PY"
if [[ -n "$missing" ]]; then
    if [[ "${CI:-}" == "true" ]]; then
        echo "viewer: missing $missing (CI must have it: see install_tools in .ci/run)" >&2
        exit 1
    fi
    echo "viewer: skipped, missing $missing"
    exit 0
fi
[[ -x "$BIN" ]] || { echo "viewer: $BIN is not built (cargo build --release)" >&2; exit 2; }

# start NAME [TOKEN]: starts a server on a free loopback port; sets URL.
start() {
    local name=$1 token=${2-} port
    port=$(python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
    URL="http://127.0.0.1:$port"
    if [[ -n "$token" ]]; then
        EYRIE_API_TOKEN="$token" EYRIE_BIND="127.0.0.1:$port" RUST_LOG=warn "$BIN" serve >"$WORK/$name.log" 2>&1 &
    else
        EYRIE_BIND="127.0.0.1:$port" RUST_LOG=warn "$BIN" serve >"$WORK/$name.log" 2>&1 &
    fi
    PIDS+=($!)
    for _ in $(seq 1 100); do
        curl -sf "$URL/healthz" >/dev/null 2>&1 && return 0
        sleep 0.1
    done
    echo "viewer: the $name server did not come up on $URL" >&2
    cat "$WORK/$name.log" >&2
    exit 1
}

start open
export VIEWER_OPEN_URL=$URL
export VIEWER_TOKEN="viewer-test-$RANDOM$RANDOM"
start locked "$VIEWER_TOKEN"
export VIEWER_TOKEN_URL=$URL
mkdir -p "$VIEWER_OUT"
timeout 600 "$PY" tests/viewer/test_view.py
