#!/usr/bin/env bash
# Regenerates every figure of the README under docs/ with the CLI verbs:
#   docs/path.svg, docs/convergence.svg   `eyrie plan --plots` on paper/four (IGEO, seed 1)
#   docs/joints.svg, docs/arm-path.svg    `eyrie plan --plots` on arm/a3 (arm mode, seed 1): the
#                                         paper's point-mode goal is out of the arm's reach, so
#                                         paper/four has no trajectory to draw
#   docs/bench-convergence.svg            `eyrie bench --plots` on paper/four, six algorithms,
#                                         10 runs each
# These are the files GET /v1/jobs/{id}/plots/*.svg serves for the same requests.
# Usage: bash scripts/figures.sh   (EYRIE_BIN=path uses that binary instead of building)
set -euo pipefail
cd "$(dirname "$0")/.."
if [[ -z "${EYRIE_BIN:-}" ]]; then
    cargo build --release --bin eyrie
fi
BIN=${EYRIE_BIN:-target/release/eyrie}
mkdir -p docs
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT

# plan NAME REQUEST: plans REQUEST, writes its figures to $TMP/NAME, prints a summary.
plan() {
    echo "$2" | "$BIN" plan --request - --plots "$TMP/$1" | jq -c --arg name "$1" '{plan: $name, mode, fitness,
        length: .path.length, collision_free: .path.collision_free,
        trajectory_s: .trajectory.duration, warnings: [.warnings[].code]}'
}

plan four '{"scenario": "paper/four", "algorithm": "igeo", "seed": 1}'
mv "$TMP/four/path.svg" docs/path.svg
mv "$TMP/four/convergence.svg" docs/convergence.svg

plan arm '{"scenario": "arm/a3", "algorithm": "igeo", "seed": 1}'
mv "$TMP/arm/joints.svg" docs/joints.svg
mv "$TMP/arm/path.svg" docs/arm-path.svg

"$BIN" bench --scenarios paper/four --runs 10 --plots "$TMP/bench" >"$TMP/table.md"
mv "$TMP/bench/convergence.svg" docs/bench-convergence.svg
cat "$TMP/table.md"
ls -l docs/*.svg
