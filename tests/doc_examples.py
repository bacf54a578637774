#!/usr/bin/env python3
"""Runs every shell example of README.md and docs/*.md against a fresh release server.

Conventions (see docs/operations.md, "Documentation examples"):
- A ```sh (or ```bash) block is an example. Its info string `sh no-run` marks one that is not
  run (cargo, docker, long benchmarks); the runner counts it as skipped.
- Examples are written against `localhost:8080`; the runner starts `$EYRIE_BIN serve` on a free
  loopback port and rewrites that address. `eyrie` in a block is the binary under test.
- Each runnable block needs at least one check comment:
  `# expect: <jq filter>`  the last JSON value the block prints must make the filter true;
  `# expect-text: <regex>` the block's output must match the regular expression.
- A block runs with `bash -euo pipefail` from the repository root, so a failing command, an
  undefined variable or non-JSON piped into jq fails it.
- No example, run or not, may name a path outside the repository, and every repository path a
  document names (in backticks, or as a relative link) must exist.

Environment: EYRIE_BIN (default target/release/eyrie), DOC_EXAMPLES_TIMEOUT (s per block,
default 120), CI=true turns a missing tool into a failure instead of a skip.
"""

import glob
import json
import os
import re
import shutil
import signal
import socket
import subprocess
import sys
import time
import urllib.request
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SHELLS = {"sh", "bash", "shell"}
OUTSIDE = re.compile(r"\.\./|(^|[\s'\"])notes/|/work/")
BLOCK_TIMEOUT = float(os.environ.get("DOC_EXAMPLES_TIMEOUT", "120"))


def documents():
    """README.md, then docs/*.md in name order."""
    return [ROOT / "README.md"] + sorted((ROOT / "docs").glob("*.md"))


def blocks(path):
    """Yields (first line number, info words, text) of every fenced block of `path`."""
    lines = path.read_text(encoding="utf-8").split("\n")
    i = 0
    while i < len(lines):
        m = re.match(r"^```(\S*)(.*)$", lines[i])
        if not m:
            i += 1
            continue
        info = [m.group(1)] + m.group(2).split()
        start = i + 1
        i += 1
        body = []
        while i < len(lines) and not lines[i].startswith("```"):
            body.append(lines[i])
            i += 1
        i += 1
        yield start, info, "\n".join(body)


REPO_PATH = re.compile(r"`((?:src|tests|scripts|docs|benchmarks|benches|docker|openapi|scenarios|\.ci)/[^`\s]*)`")
LINK = re.compile(r"\]\(([^)#\s]+)")


def missing_paths(doc):
    """Repository paths named in `doc` (in backticks, or as relative links) that do not exist."""
    text = doc.read_text(encoding="utf-8")
    missing = []
    for m in REPO_PATH.finditer(text):
        if not glob.glob(str(ROOT / m.group(1).rstrip("/"))):
            missing.append(m.group(1))
    for m in LINK.finditer(text):
        target = m.group(1)
        if re.match(r"^[a-z]+:", target):
            continue
        if not (doc.parent / target).exists():
            missing.append(target)
    return missing


def last_json(text):
    """The last JSON value printed, or None (`jq .` may spread one over several lines)."""
    lines = text.rstrip("\n").split("\n")
    for k in range(len(lines) - 1, -1, -1):
        try:
            return json.loads("\n".join(lines[k:]))
        except ValueError:
            continue
    return None


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def start_server(binary, port):
    # A fresh server with the defaults: no token, store or limits inherited from the caller.
    env = {k: v for k, v in os.environ.items() if not k.startswith("EYRIE_")}
    proc = subprocess.Popen(
        [binary, "serve", "--bind", f"127.0.0.1:{port}"],
        env=env,
        stdout=subprocess.DEVNULL,
        stderr=open(os.environ.get("DOC_EXAMPLES_LOG", os.devnull), "w"),
    )
    deadline = time.monotonic() + 30
    while time.monotonic() < deadline:
        if proc.poll() is not None:
            sys.exit(f"doc examples: the server exited with {proc.returncode}")
        try:
            with urllib.request.urlopen(f"http://127.0.0.1:{port}/readyz", timeout=1) as r:
                if r.status == 200:
                    return proc
        except OSError:
            time.sleep(0.1)
    proc.kill()
    sys.exit("doc examples: the server did not become ready within 30 s")


def check(text, out):
    """Failures of the block's check comments against its output (empty when all hold)."""
    failures = []
    expects = re.findall(r"^# expect: (.+)$", text, re.M)
    texts = re.findall(r"^# expect-text: (.+)$", text, re.M)
    if not expects and not texts:
        return ["no `# expect:` or `# expect-text:` comment (mark it `sh no-run` if it is not run)"]
    for pattern in texts:
        if not re.search(pattern, out, re.M):
            failures.append(f"output does not match {pattern!r}")
    if expects:
        value = last_json(out)
        if value is None:
            return failures + ["the block printed no JSON value"]
        for flt in expects:
            r = subprocess.run(
                ["jq", "-e", flt],
                input=json.dumps(value),
                capture_output=True,
                text=True,
            )
            if r.returncode != 0:
                failures.append(f"`{flt}` does not hold ({r.stderr.strip() or r.stdout.strip()})")
    return failures


def main():
    missing = [t for t in ("bash", "curl", "jq") if shutil.which(t) is None]
    if missing:
        msg = f"doc examples: {', '.join(missing)} not installed"
        if os.environ.get("CI") == "true":
            sys.exit(msg)
        print(msg + "; skipped")
        return
    binary = os.environ.get("EYRIE_BIN", str(ROOT / "target/release/eyrie"))
    binary = str(Path(binary).resolve())
    if not os.access(binary, os.X_OK):
        sys.exit(f"doc examples: no binary at {binary} (build it: cargo build --release)")

    examples, skipped, problems = [], 0, []
    for doc in documents():
        rel = doc.relative_to(ROOT)
        for path in missing_paths(doc):
            problems.append(f"{rel}: names {path}, which is not in the repository")
        for line, info, text in blocks(doc):
            if info[0] not in SHELLS:
                continue
            for k, row in enumerate(text.split("\n")):
                if OUTSIDE.search(row):
                    problems.append(f"{rel}:{line + 1 + k}: points outside the repository: {row.strip()}")
            if "no-run" in info[1:]:
                skipped += 1
            else:
                examples.append((rel, line, text))

    port = free_port()
    server = start_server(binary, port)
    ran = 0
    try:
        for rel, line, text in examples:
            script = "set -euo pipefail\neyrie() { \"$EYRIE_BIN\" \"$@\"; }\n" + re.sub(
                r"(localhost|127\.0\.0\.1):8080", f"127.0.0.1:{port}", text
            )
            env = dict(os.environ, EYRIE_BIN=binary)
            started = time.monotonic()
            try:
                r = subprocess.run(
                    ["bash", "-c", script],
                    cwd=ROOT,
                    env=env,
                    capture_output=True,
                    text=True,
                    timeout=BLOCK_TIMEOUT,
                )
                failures = [f"exit status {r.returncode}"] if r.returncode else check(text, r.stdout)
                out, err = r.stdout, r.stderr
            except subprocess.TimeoutExpired:
                failures, out, err = [f"no end within {BLOCK_TIMEOUT:.0f} s"], "", ""
            ran += 1
            took = time.monotonic() - started
            if failures:
                problems.append(
                    f"{rel}:{line}: " + "; ".join(failures)
                    + f"\n--- stdout\n{out[-2000:]}\n--- stderr\n{err[-2000:]}"
                )
                print(f"FAIL {rel}:{line} ({took:.1f} s)")
            else:
                print(f"ok   {rel}:{line} ({took:.1f} s)")
    finally:
        server.send_signal(signal.SIGTERM)
        try:
            server.wait(timeout=40)
        except subprocess.TimeoutExpired:
            server.kill()
            server.wait()

    for p in problems:
        print(p)
    print(f"doc examples: {ran} ran, {skipped} skipped (no-run), {len(problems)} problems")
    sys.exit(1 if problems else 0)


if __name__ == "__main__":
    main()
