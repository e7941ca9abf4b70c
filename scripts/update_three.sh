#!/usr/bin/env bash
# Refresh the vendored three.js of the 3D viewer (src/t2a/view/vendor/) from npm.
#
#   scripts/update_three.sh [THREE_VERSION]      (default: the version in vendor/VERSION)
#
# Installs three and esbuild from npm into a temporary folder (never the repo's
# node_modules), bundles the names scripts/three_entry.js exports into one
# minified classic script that defines window.T2A_THREE, and copies three's
# LICENSE beside it. Needs node and npm. Check the viewer afterwards:
#   python -m pytest -q -n 0 -p no:cacheprovider tests/test_viewer.py
set -euo pipefail

ESBUILD_VERSION=0.28.2
root="$(cd "$(dirname "$0")/.." && pwd)"
vendor="$root/src/t2a/view/vendor"
version="${1:-$(cat "$vendor/VERSION")}"
if ! [[ "$version" =~ ^[0-9]+\.[0-9]+\.[0-9]+$ ]]; then
    echo "three version must look like 0.187.0, got '$version'" >&2
    exit 2
fi
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cd "$work"
npm init -y >/dev/null
npm install --no-audit --no-fund --silent "three@$version" "esbuild@$ESBUILD_VERSION"
cp "$root/scripts/three_entry.js" entry.js
revision="${version#0.}"
revision="${revision%%.*}"
node_modules/.bin/esbuild entry.js --bundle --minify --format=iife --global-name=T2A_THREE \
    --target=es2020 --legal-comments=none \
    --banner:js="/* three.js r$revision (npm three@$version), MIT licence: see three-LICENSE */" \
    --outfile="$vendor/three.bundle.min.js"
if grep -qi "</script" "$vendor/three.bundle.min.js"; then
    echo "the bundle holds '</script'; it cannot be inlined into HTML as is" >&2
    exit 1
fi
cp node_modules/three/LICENSE "$vendor/three-LICENSE"
echo "$version" > "$vendor/VERSION"
echo "vendored three@$version: $(wc -c < "$vendor/three.bundle.min.js") bytes"
