#!/usr/bin/env bash
# Rebuilds assets/viewer/vendor/three.min.js (the parts of three.js that
# assets/viewer/three-entry.js names, bundled and minified by esbuild) and its LICENSE, from the
# npm registry. The build embeds the committed files; neither it nor the server needs npm.
set -euo pipefail
cd "$(dirname "$0")/.."
THREE_VERSION=0.187.0
ESBUILD_VERSION=0.28.2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
(cd "$work" && npm pack --silent "three@$THREE_VERSION" "@esbuild/linux-x64@$ESBUILD_VERSION" >/dev/null)
mkdir -p "$work/node_modules/three" "$work/esbuild"
tar xzf "$work/three-$THREE_VERSION.tgz" -C "$work/node_modules/three" --strip-components=1
tar xzf "$work/esbuild-linux-x64-$ESBUILD_VERSION.tgz" -C "$work/esbuild" --strip-components=1
cp assets/viewer/three-entry.js "$work/entry.js"
"$work/esbuild/bin/esbuild" "$work/entry.js" --bundle --format=esm --minify --legal-comments=eof \
    --log-level=warning --outfile=assets/viewer/vendor/three.min.js
cp "$work/node_modules/three/LICENSE" assets/viewer/vendor/LICENSE
echo "three $THREE_VERSION: $(wc -c <assets/viewer/vendor/three.min.js) bytes"
